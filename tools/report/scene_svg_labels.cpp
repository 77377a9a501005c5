#include <algorithm>
#include <cmath>

#include "tools/report/label_placement.h"
#include "tools/report/scene_svg_writer.h"
#include "tools/report/text_format.h"

namespace smacfit::scene_svg_detail {

namespace {

// Whether p lies inside the polygon (crossings of a ray to +x).
bool inside_polygon(const Pt& p, const std::vector<Pt>& polygon) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Pt& a = polygon[i];
    const Pt& b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      in = !in;
    }
  }
  return in;
}

bool box_inside_polygon(const LabelBox& box, const std::vector<Pt>& polygon) {
  return inside_polygon({box.left, box.top}, polygon) &&
         inside_polygon({box.right, box.top}, polygon) &&
         inside_polygon({box.left, box.bottom}, polygon) &&
         inside_polygon({box.right, box.bottom}, polygon);
}

// Points of a polygon to centre its label on: its centroid, then a 12 x 12 grid over its box,
// the inside ones nearest the centroid first.
std::vector<Pt> polygon_places(const std::vector<Pt>& polygon) {
  const Pt c = centroid(polygon);
  double x0 = c.x, x1 = c.x, y0 = c.y, y1 = c.y;
  for (const Pt& p : polygon) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  std::vector<Pt> places;
  constexpr int kSteps = 12;
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      const Pt p{x0 + (x1 - x0) * i / kSteps, y0 + (y1 - y0) * j / kSteps};
      if (inside_polygon(p, polygon)) places.push_back(p);
    }
  }
  std::stable_sort(places.begin(), places.end(), [&c](const Pt& a, const Pt& b) {
    return std::hypot(a.x - c.x, a.y - c.y) < std::hypot(b.x - c.x, b.y - c.y);
  });
  places.insert(places.begin(), c);
  return places;
}

// Points of a line to put its label above: its middle point, then points every tenth of its
// length, from the middle outwards.
std::vector<Pt> line_places(const std::vector<Pt>& line) {
  std::vector<double> along = {0};
  for (std::size_t i = 1; i < line.size(); ++i) {
    along.push_back(along.back() +
                    std::hypot(line[i].x - line[i - 1].x, line[i].y - line[i - 1].y));
  }
  const auto at = [&](double s) {
    std::size_t i = 1;
    while (i + 1 < line.size() && along[i] < s) ++i;
    const double span = along[i] - along[i - 1];
    const double f = span > 0 ? std::clamp((s - along[i - 1]) / span, 0.0, 1.0) : 0.0;
    return Pt{line[i - 1].x + f * (line[i].x - line[i - 1].x),
              line[i - 1].y + f * (line[i].y - line[i - 1].y)};
  };
  std::vector<Pt> places = {line[line.size() / 2]};
  for (int k = 0; k <= 5; ++k) {
    for (const int sign : {-1, 1}) {
      places.push_back(at(along.back() * (0.5 + sign * 0.1 * k)));
    }
  }
  return places;
}

}  // namespace

void SceneWriter::label(int priority, const Pt& target, const Pt& at, const std::string& text,
                        double size_px, const std::string& colour, const char* anchor,
                        const char* weight) const {
  labels_.push_back({priority, target, at, text, size_px, colour, anchor, weight, {}, {}});
}

void SceneWriter::drawn(const std::vector<Pt>& user_points) const {
  if (user_points.empty()) return;
  LabelBox box{user_points[0].x, user_points[0].y, user_points[0].x, user_points[0].y};
  for (const Pt& p : user_points) {
    box = {std::min(box.left, p.x), std::min(box.top, p.y), std::max(box.right, p.x),
           std::max(box.bottom, p.y)};
  }
  drawn_.push_back(box);
}

// A polygon's label centred on a point inside it (baseline through the point), a line's 5 px
// above a point of it.
void SceneWriter::site_label(const SiteShape& shape, bool polygon) const {
  std::vector<Pt> points;
  for (const Pt& p : shape.points) points.push_back(u(p));
  PendingLabel l{6, {}, {}, shape.name, 10, "#4d5656", "middle", "normal", {}, {}};
  if (polygon) {
    l.candidates = polygon_places(points);
    l.within = points;
  } else {
    for (const Pt& p : line_places(points)) l.candidates.push_back({p.x, p.y - 5 / scale_});
  }
  l.target = polygon ? l.candidates.front() : line_places(points).front();
  l.at = l.candidates.front();
  labels_.push_back(l);
}

// Every queued label, the vehicles' first, each clear of the labels placed before it and of the
// axes glyph, inside the plot where it fits; one moved far from what it names gets a leader. A
// road feature's label takes the first of its places clear of the vehicles and marks as well.
void SceneWriter::labels(std::ostream& out) const {
  std::vector<PendingLabel> order = labels_;
  std::stable_sort(order.begin(), order.end(), [](const PendingLabel& a, const PendingLabel& b) {
    return a.priority < b.priority;
  });
  LabelPlacer placer({x0_, y0_, x0_ + w_, y0_ + h_});
  // The axes glyph's frame (axes_glyph): 96 x 84 px, 6 px inside the plot's top-left corner.
  placer.add_obstacle({x0_ + 6 / scale_, y0_ + 6 / scale_, x0_ + 102 / scale_, y0_ + 90 / scale_});
  bool drawing_is_obstacle = false;
  out << "<g class=\"labels\">\n";
  for (PendingLabel l : order) {
    const double size = l.size_px / scale_;
    const bool bold = l.weight == "bold";
    if (!l.candidates.empty()) {
      if (!drawing_is_obstacle) {
        for (const LabelBox& box : drawn_) placer.add_obstacle(box);
        drawing_is_obstacle = true;
      }
      const auto free = std::find_if(l.candidates.begin(), l.candidates.end(), [&](const Pt& p) {
        return placer.is_free({p.x, p.y, p.x, p.y, l.text, size, l.anchor, bold}) &&
               (l.within.empty() ||
                box_inside_polygon(text_box(p.x, p.y, l.text, size, l.anchor, bold), l.within));
      });
      if (free != l.candidates.end()) l.target = l.at = *free;
    }
    const PlacedLabel p =
        placer.place({l.target.x, l.target.y, l.at.x, l.at.y, l.text, size, l.anchor, bold});
    if (p.moved_far) {
      out << "<line class=\"leader\" x1=\"" << num(l.target.x) << "\" y1=\"" << num(l.target.y)
          << "\" x2=\"" << num(p.leader_x) << "\" y2=\"" << num(p.leader_y) << "\" stroke=\""
          << l.colour << "\" stroke-width=\"" << px(0.8) << "\" stroke-opacity=\"0.8\"/>\n";
    }
    out << "<text class=\"label\" x=\"" << num(p.x) << "\" y=\"" << num(p.y) << "\" font-size=\""
        << px(l.size_px) << "\" text-anchor=\"" << l.anchor << "\" font-weight=\"" << l.weight
        << "\" fill=\"" << l.colour << "\" stroke=\"#ffffff\" stroke-width=\"" << px(3)
        << "\" paint-order=\"stroke\">" << xml_escape(l.text) << "</text>\n";
  }
  out << "</g>\n";
}

}  // namespace smacfit::scene_svg_detail
