#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/report/label_placement.h"
#include "tools/report/scene_svg_writer.h"
#include "tools/report/text_format.h"

namespace smacfit::scene_svg_detail {

std::string SceneWriter::pts(const std::vector<Pt>& metres) const {
  std::string out;
  out.reserve(metres.size() * 16);
  for (std::size_t i = 0; i < metres.size(); ++i) {
    const Pt p = u(metres[i]);
    if (i > 0) out += ' ';
    out += num(p.x);
    out += ',';
    out += num(p.y);
  }
  return out;
}

std::vector<Pt> SceneWriter::rectangle(const VehicleInfo& v, const Pose& pose) const {
  const double front = v.cg_to_front;
  const double rear = v.cg_to_front - v.length;
  const double half = 0.5 * v.width;
  return {pose.earth({front, -half}), pose.earth({front, half}), pose.earth({rear, half}),
          pose.earth({rear, -half})};
}

// A chevron inside the outline pointing forward, so that a drawn outline shows its heading.
std::vector<Pt> SceneWriter::heading_mark(const VehicleInfo& v, const Pose& pose) const {
  const double tip = 0.8 * v.cg_to_front;
  const double base = 0.35 * v.cg_to_front;
  const double half = 0.22 * v.width;
  return {pose.earth({tip, 0}), pose.earth({base, half}), pose.earth({base, -half})};
}

// The extent of everything drawn (user units), +-infinity when nothing is; with no vehicle,
// evidence or road geometry, that of the zones.
SceneWriter::Extent SceneWriter::content_extent() const {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = min_x, max_x = -min_x, max_y = -min_x;
  auto add = [&](const Pt& metres) {
    const Pt p = u(metres);
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  };
  for (const VehicleInfo& vehicle : s_.vehicles) {
    for (const VehicleInfo* v : bodies(vehicle)) {
      for (std::size_t i = 0; i < v->x.size(); ++i) add({v->x[i], v->y[i]});
      for (const auto& [name, state] : v->states) {
        for (const Pt& p : state.points) add(p);
      }
    }
  }
  for (const Evidence::Rest& r : s_.evidence.rest) {
    for (const Pt& p : rectangle(measured_body(r), r.pose)) add(p);
  }
  for (const Evidence::Rest& r : s_.evidence.positions) add({r.pose.x, r.pose.y});
  for (const Evidence::Mark& m : s_.evidence.marks) {
    for (const Pt& p : m.points) add(p);
  }
  for (const Alternative& a : s_.alternatives) {
    for (const auto& [vehicle, state] : a.rests) {
      for (const Pt& p : state.points) add(p);
    }
    for (const auto& [vehicle, state] : a.trailer_rests) {
      for (const Pt& p : state.points) add(p);
    }
  }
  // The road geometry is part of the drawing's extent: the scene is shown with its road.
  for (const std::vector<SiteShape>* shapes : {&s_.site_lines, &s_.site_polygons}) {
    for (const SiteShape& shape : *shapes) {
      for (const Pt& p : shape.points) add(p);
    }
  }
  if (!std::isfinite(min_x)) {
    for (const Zone& z : s_.zones) {
      for (const Pt& p : z.polygon) add(p);
    }
  }
  return {min_x, min_y, max_x, max_y};
}

// The legend's entries, in two columns: the vehicles, then a glyph per kind of thing drawn.
void SceneWriter::legend_entries() {
  legend_.clear();
  bool articulated = false;
  for (const VehicleInfo& v : s_.vehicles) {
    std::string text = v.id + (v.fixed ? " (fixed object)" : "");
    if (!v.trailer.empty()) {
      articulated = true;
      text += " with trailer";
    }
    if (!v.description.empty()) text += ": " + v.description;
    legend_.push_back({"swatch", v.colour, text});
  }
  bool moving = false;
  for (const VehicleInfo& v : s_.vehicles) moving = moving || (!v.fixed && !v.states.empty());
  if (moving) {
    legend_.push_back({"outline-1", "#333",
                       s_.any_contact ? "simulated outline at first contact"
                                      : "simulated outline at start (t = 0)"});
    if (s_.any_contact)
      legend_.push_back({"outline-2", "#333", "simulated outline at the primary separation"});
    legend_.push_back({"outline-3", "#333", "simulated outline at rest (end of run)"});
  }
  if (articulated) {
    legend_.push_back({"hitch", "#333", "trailer hitch (drawn with each trailer outline)"});
  }
  if (!s_.evidence.rest.empty()) {
    legend_.push_back({"dashed", "#333", "measured rest position (evidence)"});
  }
  if (s_.any_contact) {
    legend_.push_back({"hatch", "#a93226", "crush: undeformed outline minus deformed"});
  }
  if (!s_.t.empty()) {
    legend_.push_back(
        {"cg-path", "#333", "simulated CG path, dots every " + num(tick_interval_) + " s"});
    legend_.push_back({"wheel-path", "#333", "simulated wheel paths"});
  }
  if (!s_.evidence.marks.empty()) legend_.push_back({"mark", "#333", "measured tire marks"});
  if (!s_.evidence.positions.empty()) {
    legend_.push_back({"cross", "#333", "measured positions passed through"});
  }
  if (!s_.alternatives.empty()) {
    legend_.push_back({"alternative", "#333", "alternative solutions: rest outlines (faint)"});
  }
  if (!s_.site_lines.empty()) {
    legend_.push_back({"site-line", "#6c7a89", "road geometry: edges, lane lines, kerbs (site)"});
  }
  if (!s_.site_polygons.empty()) {
    legend_.push_back({"site-polygon", "#6c7a89", "road geometry: areas (site)"});
  }
  for (std::size_t z = 0; z < s_.zones.size(); ++z) {
    legend_.push_back(
        {"zone", kZoneFills[z % kZoneFills.size()],
         "friction zone " + s_.zones[z].name + ": \xce\xbc " + num(s_.zones[z].friction)});
  }
  legend_.push_back({"zone", "#ffffff", "road elsewhere: \xce\xbc " + num(s_.default_friction)});
}

void SceneWriter::layout() {
  auto [min_x, min_y, max_x, max_y] = content_extent();
  if (!std::isfinite(min_x)) {
    min_x = min_y = -10 * s_.k;
    max_x = max_y = 10 * s_.k;
  }
  // Room around the content, and a minimum extent so that a short run is not blown up.
  const double minimum = 8.0 * s_.k;
  for (double* lo : {&min_x, &min_y}) {
    double* hi = lo == &min_x ? &max_x : &max_y;
    if (*hi - *lo < minimum) {
      const double mid = 0.5 * (*hi + *lo);
      *lo = mid - 0.5 * minimum;
      *hi = mid + 0.5 * minimum;
    }
  }
  const double pad = std::max(0.06 * std::max(max_x - min_x, max_y - min_y), 1.0 * s_.k);
  x0_ = min_x - pad;
  y0_ = min_y - pad;
  w_ = max_x - min_x + 2 * pad;
  h_ = max_y - min_y + 2 * pad;
  scale_ = std::min(1000.0 / w_, 640.0 / h_);

  grid_step_ = nice_step(std::max(w_, h_) / 10.0);
  // The scale bar: a round length of about a quarter of the plot width.
  bar_length_ = nice_step(w_ / 5.0);

  double duration = 0;
  if (!s_.t.empty()) duration = s_.t.back() - s_.t.front();
  tick_interval_ = nice_step(std::max(duration, 0.01) / 20.0);

  const double left = 64.0 / scale_;
  const double right = 24.0 / scale_;
  const double top = 78.0 / scale_;
  view_x_ = x0_ - left;
  view_y_ = y0_ - top;
  view_w_ = std::max(w_ + left + right, 820.0 / scale_);

  legend_entries();
  legend_slots();
  const double bottom = (60.0 + 20.0 * legend_rows_ + 52.0) / scale_;
  view_h_ = h_ + top + bottom;
}

namespace {

// `text` as it is if it fits, else cut at a word (a character where it has no space) with
// "..." so that it fits; a UTF-8 character is never split.
template <typename Fits>
std::string shortened(const std::string& text, const Fits& fits) {
  if (fits(text)) return text;
  std::string kept = text;
  while (!kept.empty() && !fits(kept + "...")) {
    const std::size_t space = kept.find_last_of(' ');
    std::size_t end = space == std::string::npos || space == 0 ? kept.size() - 1 : space;
    while (end > 0 && (static_cast<unsigned char>(kept[end]) & 0xC0) == 0x80) --end;
    kept.resize(end);
  }
  return kept + "...";
}

}  // namespace

void SceneWriter::legend_slots() {
  // Pixels: the legend's frame is 8 px inside the drawing, a column's text 38 px after its start.
  constexpr double kFontPx = 11;
  const double column_px = (view_w_ * scale_ - 32) / 2;
  const double text_px = column_px - 38 - 6;
  const double full_px = 2 * column_px - 38 - 6;
  const auto width_px = [&](const std::string& text) {
    return text_width_em(text, false) * kFontPx;
  };
  int row = 0, column = 0;
  for (LegendEntry& e : legend_) {
    if (e.glyph == "swatch" && width_px(e.text) > text_px) {
      if (column == 1) ++row;
      e.text = shortened(e.text, [&](const std::string& t) { return width_px(t) <= full_px; });
      e.row = row++;
      e.column = 0;
      column = 0;
      continue;
    }
    e.row = row;
    e.column = column;
    column = 1 - column;
    if (column == 0) ++row;
  }
  legend_rows_ = row + (column == 1 ? 1 : 0);
}

}  // namespace smacfit::scene_svg_detail
