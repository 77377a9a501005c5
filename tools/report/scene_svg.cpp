#include "tools/report/scene_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>
#include <vector>

#include "core/scenario.h"
#include "tools/report/finite_guard.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

using nlohmann::json;

constexpr double kFoot = 0.3048;  // m
constexpr std::array<const char*, 6> kColours = {"#1f5fbf", "#c0392b", "#1e8449",
                                                 "#8e44ad", "#d35400", "#117a8b"};
constexpr std::array<const char*, 5> kZoneFills = {"#ecd9a0", "#cfe6bf", "#cadcf0", "#f3cdcd",
                                                   "#e0d0ec"};
constexpr std::array<const char*, 4> kWheels = {"LF", "RF", "LR", "RR"};
// Crush shallower than this is not shaded (as in the engine's damaged-side test).
constexpr double kCrushShown = 0.005;  // m

struct Pt {
  double x = 0;
  double y = 0;
};

// A number for an attribute or a label: at most four decimals, no trailing zeros.
std::string num(double v) {
  if (!std::isfinite(v)) {
    count_non_finite();  // the drawing is not written (tools/report/finite_guard.h)
    return "0";
  }
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.4f", v);
  std::string s(buffer);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

double number(const json& j, const char* key, double fallback = 0.0) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string text_of(const json& j, const char* key, const std::string& fallback = "") {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

// How many points first, first + step, ... lie within `last` (1e-9 of slack): counted, not
// stepped, so that a step lost in the rounding of a large `first` cannot loop for ever, and at
// most kMaxSteps (a grid or a row of time dots no drawing needs more of).
int steps_within(double first, double last, double step) {
  constexpr double kMaxSteps = 1000;
  if (!(step > 0) || !(last + 1e-9 >= first)) return 0;
  return static_cast<int>(std::min(kMaxSteps, std::floor((last + 1e-9 - first) / step) + 1));
}

const json& member(const json& j, const char* key) {
  static const json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

std::vector<Pt> points_of(const json& list) {
  std::vector<Pt> points;
  if (!list.is_array()) return points;
  for (const json& p : list) {
    if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number()) {
      points.push_back({p[0].get<double>(), p[1].get<double>()});
    }
  }
  return points;
}

std::vector<double> numbers_of(const json& list) {
  std::vector<double> values;
  if (!list.is_array()) return values;
  for (const json& v : list) values.push_back(v.is_number() ? v.get<double>() : 0.0);
  return values;
}

// A pose in earth axes (m, rad).
struct Pose {
  double x = 0;
  double y = 0;
  double heading = 0;
  // Earth position of a point given in vehicle axes (x forward, y right).
  Pt earth(const Pt& local) const {
    const double c = std::cos(heading);
    const double s = std::sin(heading);
    return {x + c * local.x - s * local.y, y + s * local.x + c * local.y};
  }
};

struct OutlineState {
  bool present = false;
  double time = 0;
  Pose pose;
  std::vector<Pt> points;  // earth, m
};

OutlineState state_of(const json& j) {
  OutlineState state;
  if (!j.is_object()) return state;
  state.present = true;
  state.time = number(j, "time");
  state.pose = {number(j, "x"), number(j, "y"), number(j, "heading") * kDegToRad};
  state.points = points_of(member(j, "points"));
  return state;
}

struct VehicleInfo {
  std::string id;
  std::string description;
  bool fixed = false;
  bool is_trailer = false;
  std::string colour;
  double length = 0;
  double width = 0;
  double cg_to_front = 0;
  std::vector<Pt> wheels;  // vehicle axes, m: LF, RF, LR, RR (a trailer: LT, RT)
  std::vector<std::string> wheel_names;
  // History (m, rad).
  std::vector<double> x, y, heading;
  // Outlines.
  std::vector<Pt> undeformed, deformed;  // vehicle axes, m
  std::map<std::string, OutlineState> states;
  // An articulated vehicle: its trailer (drawn in the vehicle's colour); a trailer: the hitch's
  // x in its axes.
  std::vector<VehicleInfo> trailer;  // none or one
  double hitch_x = 0;
};

// A vehicle and its trailer, if it has one.
std::vector<const VehicleInfo*> bodies(const VehicleInfo& v) {
  std::vector<const VehicleInfo*> list = {&v};
  for (const VehicleInfo& t : v.trailer) list.push_back(&t);
  return list;
}

// Geometry of a vehicle or trailer entry of `scene.vehicles`.
void read_geometry(const json& v, VehicleInfo* info) {
  info->id = text_of(v, "id");
  info->description = text_of(v, "description");
  info->length = number(v, "length");
  info->width = number(v, "width");
  info->cg_to_front = number(v, "cg_to_front");
  const json& wheels = member(v, "wheels");
  for (std::size_t w = 0; w < info->wheel_names.size(); ++w) {
    const std::vector<Pt> p =
        points_of(json::array({member(wheels, info->wheel_names[w].c_str())}));
    info->wheels.push_back(p.empty() ? Pt{} : p[0]);
  }
}

// The history series (`history.vehicles` entry) of a vehicle or trailer.
void read_history(const json& hv, std::size_t samples, VehicleInfo* v) {
  v->x = numbers_of(member(hv, "x"));
  v->y = numbers_of(member(hv, "y"));
  v->heading = numbers_of(member(hv, "heading"));
  for (double& h : v->heading) h *= kDegToRad;
  if (v->x.size() != samples || v->y.size() != samples || v->heading.size() != samples) {
    v->x.clear();
    v->y.clear();
    v->heading.clear();
  }
}

// The outlines (`outlines.vehicles` entry) of a vehicle or trailer.
void read_outlines(const json& ov, VehicleInfo* v) {
  v->undeformed = points_of(member(ov, "undeformed"));
  v->deformed = points_of(member(ov, "deformed"));
  const json& states = member(ov, "states");
  if (states.is_object()) {
    for (const auto& [name, state] : states.items()) v->states[name] = state_of(state);
  }
}

struct Evidence {
  struct Rest {
    std::size_t vehicle = 0;
    bool trailer = false;  // the vehicle's trailer
    Pose pose;
    bool has_heading = false;
    double sigma = 0;
  };
  struct Mark {
    std::size_t vehicle = 0;
    std::string wheel;
    std::vector<Pt> points;
  };
  std::vector<Rest> rest;
  std::vector<Rest> positions;
  std::vector<Mark> marks;
};

struct Zone {
  std::string name;
  double friction = 0;
  bool half_plane = false;
  std::vector<Pt> polygon;
  Pt from, to;
  bool right = true;
};

struct Alternative {
  int number = 0;
  double cost = 0;
  std::vector<std::pair<std::size_t, OutlineState>> rests;
  std::vector<std::pair<std::size_t, OutlineState>> trailer_rests;  // by the towing vehicle
};

// Keeps the part of `polygon` for which `inside` holds, where the boundary is a straight line
// and `cut` gives the crossing on an edge (Sutherland-Hodgman, one clipping edge).
template <typename Inside, typename Cut>
std::vector<Pt> clip(const std::vector<Pt>& polygon, Inside inside, Cut cut) {
  std::vector<Pt> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Pt& p = polygon[i];
    const Pt& q = polygon[(i + 1) % polygon.size()];
    const bool in_p = inside(p);
    const bool in_q = inside(q);
    if (in_p) out.push_back(p);
    if (in_p != in_q) out.push_back(cut(p, q));
  }
  return out;
}

// Clips a polygon to the half-plane f(p) >= 0 for an affine f.
template <typename F>
std::vector<Pt> clip_affine(const std::vector<Pt>& polygon, F f) {
  return clip(
      polygon, [&](const Pt& p) { return f(p) >= 0; },
      [&](const Pt& p, const Pt& q) {
        const double fp = f(p);
        const double fq = f(q);
        const double t = fp / (fp - fq);
        return Pt{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
      });
}

std::vector<Pt> clip_to_box(std::vector<Pt> polygon, double x0, double y0, double x1, double y1) {
  polygon = clip_affine(polygon, [&](const Pt& p) { return p.x - x0; });
  polygon = clip_affine(polygon, [&](const Pt& p) { return x1 - p.x; });
  polygon = clip_affine(polygon, [&](const Pt& p) { return p.y - y0; });
  polygon = clip_affine(polygon, [&](const Pt& p) { return y1 - p.y; });
  return polygon;
}

Pt centroid(const std::vector<Pt>& polygon) {
  double area = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Pt& p = polygon[i];
    const Pt& q = polygon[(i + 1) % polygon.size()];
    const double cross = p.x * q.y - q.x * p.y;
    area += cross;
    cx += (p.x + q.x) * cross;
    cy += (p.y + q.y) * cross;
  }
  if (std::abs(area) < 1e-12) {
    Pt mean;
    for (const Pt& p : polygon) {
      mean.x += p.x / static_cast<double>(polygon.size());
      mean.y += p.y / static_cast<double>(polygon.size());
    }
    return mean;
  }
  return {cx / (3.0 * area), cy / (3.0 * area)};
}

class SceneWriter {
 public:
  explicit SceneWriter(const json& result) { read(result); }
  std::string write(const SceneSvgOptions& options);

 private:
  void read(const json& result);
  void layout();
  Pt u(const Pt& metres) const { return {metres.x * k_, metres.y * k_}; }
  std::string pts(const std::vector<Pt>& metres) const;
  std::string px(double pixels) const { return num(pixels / scale_); }
  std::vector<Pt> rectangle(const VehicleInfo& v, const Pose& pose) const;
  // The body a measured rest item is of: the vehicle, or its trailer.
  const VehicleInfo& measured_body(const Evidence::Rest& r) const {
    const VehicleInfo& v = vehicles_[r.vehicle];
    return r.trailer && !v.trailer.empty() ? v.trailer[0] : v;
  }
  std::vector<Pt> heading_mark(const VehicleInfo& v, const Pose& pose) const;

  void title(std::ostream& out) const;
  void zones(std::ostream& out) const;
  void grid(std::ostream& out) const;
  void evidence(std::ostream& out) const;
  void paths(std::ostream& out) const;
  void alternatives(std::ostream& out) const;
  void outlines(std::ostream& out) const;
  void outline(std::ostream& out, const VehicleInfo& v, const std::string& state_name,
               const OutlineState& state, int weight) const;
  void crush(std::ostream& out, const VehicleInfo& v, const std::string& state_name,
             const OutlineState& state) const;
  void trailer_outlines(std::ostream& out, const VehicleInfo& v, bool draw_start) const;
  void axes_glyph(std::ostream& out) const;
  void scale_bar(std::ostream& out) const;
  void legend(std::ostream& out) const;
  void label(std::ostream& out, const Pt& at_user, const std::string& text, double size_px,
             const std::string& colour, const char* anchor = "middle",
             const char* weight = "normal") const;

  std::string command_;
  std::string name_;
  std::string unit_ = "m";
  std::string version_;
  std::string sha_;
  double k_ = 1.0;  // user units per metre
  double default_friction_ = 0.75;
  std::vector<Zone> zones_;
  std::vector<VehicleInfo> vehicles_;
  std::vector<double> t_;
  Evidence evidence_;
  std::vector<Alternative> alternatives_;
  bool any_contact_ = false;

  // Layout, user units.
  double x0_ = 0, y0_ = 0, w_ = 0, h_ = 0;  // the plot area
  double scale_ = 1;                        // px per user unit
  double view_x_ = 0, view_y_ = 0, view_w_ = 0, view_h_ = 0;
  double grid_step_ = 1;
  double bar_length_ = 1;
  double tick_interval_ = 0.1;  // s, dots on the CG paths
  struct LegendEntry {
    std::string glyph;
    std::string colour;
    std::string text;
  };
  std::vector<LegendEntry> legend_;
  int legend_rows_ = 0;
};

void SceneWriter::read(const json& result) {
  command_ = text_of(result, "command", "simulate");
  const json& scene = member(result, "scene");
  name_ = text_of(scene, "name", "smacfit result");
  unit_ = text_of(scene, "length_unit", "m") == "ft" ? "ft" : "m";
  k_ = unit_ == "ft" ? 1.0 / kFoot : 1.0;
  const json& run = member(result, "run");
  version_ = text_of(run, "version");
  sha_ = text_of(run, "input_sha256");

  const json& surface = member(scene, "surface");
  default_friction_ = number(surface, "friction", 0.75);
  const json& zones = member(surface, "zones");
  if (zones.is_array()) {
    for (const json& z : zones) {
      Zone zone;
      zone.name = text_of(z, "name");
      zone.friction = number(z, "friction");
      if (z.contains("half_plane")) {
        zone.half_plane = true;
        const std::vector<Pt> through = points_of(member(member(z, "half_plane"), "through"));
        if (through.size() != 2) continue;
        zone.from = through[0];
        zone.to = through[1];
        zone.right = text_of(member(z, "half_plane"), "side", "right") == "right";
      } else {
        zone.polygon = points_of(member(z, "polygon"));
        if (zone.polygon.size() < 3) continue;
      }
      zones_.push_back(zone);
    }
  }

  std::map<std::string, std::size_t> index;
  const json& vehicles = member(scene, "vehicles");
  if (vehicles.is_array()) {
    for (const json& v : vehicles) {
      VehicleInfo info;
      info.wheel_names.assign(kWheels.begin(), kWheels.end());
      read_geometry(v, &info);
      info.fixed = member(v, "fixed").is_boolean() && member(v, "fixed").get<bool>();
      info.colour = info.fixed ? "#555555" : kColours[vehicles_.size() % kColours.size()];
      const json& trailer = member(v, "trailer");
      if (trailer.is_object() && !info.fixed) {
        VehicleInfo t;
        t.is_trailer = true;
        t.wheel_names = {"LT", "RT"};
        read_geometry(trailer, &t);
        t.colour = info.colour;
        t.hitch_x = number(member(trailer, "hitch"), "trailer_x");
        info.trailer.push_back(t);
      }
      index[info.id] = vehicles_.size();
      vehicles_.push_back(info);
    }
  }

  const json& history = member(result, "history");
  t_ = numbers_of(member(history, "t"));
  const json& history_vehicles = member(history, "vehicles");
  if (history_vehicles.is_array()) {
    for (const json& hv : history_vehicles) {
      const auto it = index.find(text_of(hv, "id"));
      if (it == index.end()) continue;
      VehicleInfo& v = vehicles_[it->second];
      read_history(hv, t_.size(), &v);
      if (!v.trailer.empty()) read_history(member(hv, "trailer"), t_.size(), &v.trailer[0]);
    }
  }

  const json& outlines = member(result, "outlines");
  const json& outline_vehicles = member(outlines, "vehicles");
  if (outline_vehicles.is_array()) {
    for (const json& ov : outline_vehicles) {
      const auto it = index.find(text_of(ov, "id"));
      if (it == index.end()) continue;
      VehicleInfo& v = vehicles_[it->second];
      read_outlines(ov, &v);
      if (!v.trailer.empty()) read_outlines(member(ov, "trailer"), &v.trailer[0]);
      if (v.states.count("first_contact") > 0) any_contact_ = true;
      if (!v.trailer.empty() && v.trailer[0].states.count("first_contact") > 0) {
        any_contact_ = true;
      }
    }
  }
  const json& alternatives = member(outlines, "alternatives");
  if (alternatives.is_array()) {
    int n = 0;
    for (const json& a : alternatives) {
      Alternative alternative;
      alternative.number = ++n;
      alternative.cost = number(a, "cost");
      const json& list = member(a, "vehicles");
      if (!list.is_array()) continue;
      for (const json& r : list) {
        const auto it = index.find(text_of(r, "id"));
        if (it == index.end()) continue;
        alternative.rests.emplace_back(it->second, state_of(r));
        if (member(r, "trailer").is_object() && !vehicles_[it->second].trailer.empty()) {
          alternative.trailer_rests.emplace_back(it->second, state_of(member(r, "trailer")));
        }
      }
      alternatives_.push_back(alternative);
    }
  }

  const json& evidence = member(scene, "evidence");
  auto rest_items = [&](const json& list, std::vector<Evidence::Rest>* out) {
    if (!list.is_array()) return;
    for (const json& r : list) {
      const auto it = index.find(text_of(r, "vehicle"));
      if (it == index.end()) continue;
      Evidence::Rest item;
      item.vehicle = it->second;
      item.trailer = member(r, "trailer").is_boolean() && member(r, "trailer").get<bool>();
      item.has_heading = member(r, "heading").is_number();
      item.pose = {number(r, "x"), number(r, "y"), number(r, "heading") * kDegToRad};
      item.sigma = number(r, "sigma_position", 0.3);
      out->push_back(item);
    }
  };
  rest_items(member(evidence, "rest"), &evidence_.rest);
  rest_items(member(evidence, "positions"), &evidence_.positions);
  const json& marks = member(evidence, "marks");
  if (marks.is_array()) {
    for (const json& m : marks) {
      const auto it = index.find(text_of(m, "vehicle"));
      if (it == index.end()) continue;
      evidence_.marks.push_back({it->second, text_of(m, "wheel"), points_of(member(m, "points"))});
    }
  }
}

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

void SceneWriter::layout() {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = min_x, max_x = -min_x, max_y = -min_x;
  auto add = [&](const Pt& metres) {
    const Pt p = u(metres);
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  };
  for (const VehicleInfo& vehicle : vehicles_) {
    for (const VehicleInfo* v : bodies(vehicle)) {
      for (std::size_t i = 0; i < v->x.size(); ++i) add({v->x[i], v->y[i]});
      for (const auto& [name, state] : v->states) {
        for (const Pt& p : state.points) add(p);
      }
    }
  }
  for (const Evidence::Rest& r : evidence_.rest) {
    for (const Pt& p : rectangle(measured_body(r), r.pose)) add(p);
  }
  for (const Evidence::Rest& r : evidence_.positions) add({r.pose.x, r.pose.y});
  for (const Evidence::Mark& m : evidence_.marks) {
    for (const Pt& p : m.points) add(p);
  }
  for (const Alternative& a : alternatives_) {
    for (const auto& [vehicle, state] : a.rests) {
      for (const Pt& p : state.points) add(p);
    }
    for (const auto& [vehicle, state] : a.trailer_rests) {
      for (const Pt& p : state.points) add(p);
    }
  }
  if (!std::isfinite(min_x)) {
    for (const Zone& z : zones_) {
      for (const Pt& p : z.polygon) add(p);
    }
  }
  if (!std::isfinite(min_x)) {
    min_x = min_y = -10 * k_;
    max_x = max_y = 10 * k_;
  }
  // Room around the content, and a minimum extent so that a short run is not blown up.
  const double minimum = 8.0 * k_;
  for (double* lo : {&min_x, &min_y}) {
    double* hi = lo == &min_x ? &max_x : &max_y;
    if (*hi - *lo < minimum) {
      const double mid = 0.5 * (*hi + *lo);
      *lo = mid - 0.5 * minimum;
      *hi = mid + 0.5 * minimum;
    }
  }
  const double pad = std::max(0.06 * std::max(max_x - min_x, max_y - min_y), 1.0 * k_);
  x0_ = min_x - pad;
  y0_ = min_y - pad;
  w_ = max_x - min_x + 2 * pad;
  h_ = max_y - min_y + 2 * pad;
  scale_ = std::min(1000.0 / w_, 640.0 / h_);

  grid_step_ = nice_step(std::max(w_, h_) / 10.0);
  // The scale bar: a round length of about a quarter of the plot width.
  bar_length_ = nice_step(w_ / 5.0);

  double duration = 0;
  if (!t_.empty()) duration = t_.back() - t_.front();
  tick_interval_ = nice_step(std::max(duration, 0.01) / 20.0);

  // The legend, two columns.
  legend_.clear();
  bool articulated = false;
  for (const VehicleInfo& v : vehicles_) {
    std::string text = v.id + (v.fixed ? " (fixed object)" : "");
    if (!v.trailer.empty()) {
      articulated = true;
      text += " with trailer";
    }
    if (!v.description.empty()) {
      text +=
          ": " + (v.description.size() > 58 ? v.description.substr(0, 55) + "..." : v.description);
    }
    legend_.push_back({"swatch", v.colour, text});
  }
  bool moving = false;
  for (const VehicleInfo& v : vehicles_) moving = moving || (!v.fixed && !v.states.empty());
  if (moving) {
    legend_.push_back({"outline-1", "#333",
                       any_contact_ ? "simulated outline at first contact"
                                    : "simulated outline at start (t = 0)"});
    if (any_contact_)
      legend_.push_back({"outline-2", "#333", "simulated outline at the primary separation"});
    legend_.push_back({"outline-3", "#333", "simulated outline at rest (end of run)"});
  }
  if (articulated) {
    legend_.push_back({"hitch", "#333", "trailer hitch (drawn with each trailer outline)"});
  }
  if (!evidence_.rest.empty()) {
    legend_.push_back({"dashed", "#333", "measured rest position (evidence)"});
  }
  if (any_contact_) {
    legend_.push_back({"hatch", "#a93226", "crush: undeformed outline minus deformed"});
  }
  if (!t_.empty()) {
    legend_.push_back(
        {"cg-path", "#333", "simulated CG path, dots every " + num(tick_interval_) + " s"});
    legend_.push_back({"wheel-path", "#333", "simulated wheel paths"});
  }
  if (!evidence_.marks.empty()) legend_.push_back({"mark", "#333", "measured tire marks"});
  if (!evidence_.positions.empty()) {
    legend_.push_back({"cross", "#333", "measured positions passed through"});
  }
  if (!alternatives_.empty()) {
    legend_.push_back({"alternative", "#333", "alternative solutions: rest outlines (faint)"});
  }
  for (std::size_t z = 0; z < zones_.size(); ++z) {
    legend_.push_back(
        {"zone", kZoneFills[z % kZoneFills.size()],
         "friction zone " + zones_[z].name + ": \xce\xbc " + num(zones_[z].friction)});
  }
  legend_.push_back({"zone", "#ffffff", "road elsewhere: \xce\xbc " + num(default_friction_)});
  legend_rows_ = static_cast<int>((legend_.size() + 1) / 2);

  const double left = 64.0 / scale_;
  const double right = 24.0 / scale_;
  const double top = 78.0 / scale_;
  const double bottom = (60.0 + 20.0 * legend_rows_ + 52.0) / scale_;
  view_x_ = x0_ - left;
  view_y_ = y0_ - top;
  view_w_ = std::max(w_ + left + right, 820.0 / scale_);
  view_h_ = h_ + top + bottom;
}

void SceneWriter::label(std::ostream& out, const Pt& at, const std::string& text, double size_px,
                        const std::string& colour, const char* anchor, const char* weight) const {
  out << "<text x=\"" << num(at.x) << "\" y=\"" << num(at.y) << "\" font-size=\"" << px(size_px)
      << "\" text-anchor=\"" << anchor << "\" font-weight=\"" << weight << "\" fill=\"" << colour
      << "\" stroke=\"#ffffff\" stroke-width=\"" << px(3) << "\" paint-order=\"stroke\">"
      << xml_escape(text) << "</text>\n";
}

void SceneWriter::title(std::ostream& out) const {
  out << "<g class=\"title\">\n";
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(view_y_ + 24 / scale_)
      << "\" font-size=\"" << px(17) << "\" font-weight=\"bold\" fill=\"#111\">"
      << xml_escape(name_) << "</text>\n";
  std::string sub = "smacfit " + command_ + (command_ == "fit" ? " (best fit)" : "") +
                    ": plan view to scale, SAE frame, lengths in " +
                    (unit_ == "ft" ? std::string("feet") : std::string("metres"));
  if (!version_.empty()) sub += "; version " + version_;
  if (!sha_.empty()) sub += "; case sha256 " + sha_.substr(0, 12);
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(view_y_ + 42 / scale_)
      << "\" font-size=\"" << px(11.5) << "\" fill=\"#444\">" << xml_escape(sub) << "</text>\n";
  out << "</g>\n";
}

void SceneWriter::zones(std::ostream& out) const {
  out << "<g class=\"zones\">\n";
  const double x1 = x0_ + w_;
  const double y1 = y0_ + h_;
  for (std::size_t z = 0; z < zones_.size(); ++z) {
    const Zone& zone = zones_[z];
    std::vector<Pt> polygon;
    if (zone.half_plane) {
      // The plot rectangle cut by the line; "right" is 90 deg clockwise from the line's
      // direction seen from above, which in these axes (y down) is cross(d, p - a) > 0.
      polygon = {{x0_, y0_}, {x1, y0_}, {x1, y1}, {x0_, y1}};
      const Pt a = u(zone.from);
      const Pt b = u(zone.to);
      const double sign = zone.right ? 1.0 : -1.0;
      polygon = clip_affine(polygon, [&](const Pt& p) {
        return sign * ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x));
      });
    } else {
      for (const Pt& p : zone.polygon) polygon.push_back(u(p));
      polygon = clip_to_box(polygon, x0_, y0_, x1, y1);
    }
    if (polygon.size() < 3) continue;
    out << "<polygon class=\"zone\" data-zone=\"" << xml_escape(zone.name) << "\" points=\"";
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      out << (i ? " " : "") << num(polygon[i].x) << ',' << num(polygon[i].y);
    }
    out << "\" fill=\"" << kZoneFills[z % kZoneFills.size()]
        << "\" stroke=\"#b8a878\" stroke-width=\"" << px(0.8) << "\"/>\n";
    const Pt c = centroid(polygon);
    label(out, c, zone.name + " (\xce\xbc " + num(zone.friction) + ")", 11, "#6b5a2a");
  }
  out << "</g>\n";
}

void SceneWriter::grid(std::ostream& out) const {
  out << "<g class=\"grid\" data-step=\"" << num(grid_step_) << "\">\n";
  const double x1 = x0_ + w_;
  const double y1 = y0_ + h_;
  const double first_x = std::ceil(x0_ / grid_step_) * grid_step_;
  const double first_y = std::ceil(y0_ / grid_step_) * grid_step_;
  for (int k = 0; k < steps_within(first_x, x1, grid_step_); ++k) {
    const double x = first_x + k * grid_step_;
    const bool axis = std::abs(x) < 1e-9 * grid_step_;
    out << "<line x1=\"" << num(x) << "\" y1=\"" << num(y0_) << "\" x2=\"" << num(x) << "\" y2=\""
        << num(y1) << "\" stroke=\"" << (axis ? "#888" : "#dddddd") << "\" stroke-width=\""
        << px(axis ? 1.0 : 0.6) << "\"/>\n";
    out << "<text x=\"" << num(x) << "\" y=\"" << num(y0_ - 6 / scale_) << "\" font-size=\""
        << px(10) << "\" text-anchor=\"middle\" fill=\"#555\">" << num(x) << "</text>\n";
  }
  for (int k = 0; k < steps_within(first_y, y1, grid_step_); ++k) {
    const double y = first_y + k * grid_step_;
    const bool axis = std::abs(y) < 1e-9 * grid_step_;
    out << "<line x1=\"" << num(x0_) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x1) << "\" y2=\""
        << num(y) << "\" stroke=\"" << (axis ? "#888" : "#dddddd") << "\" stroke-width=\""
        << px(axis ? 1.0 : 0.6) << "\"/>\n";
    out << "<text x=\"" << num(x0_ - 6 / scale_) << "\" y=\"" << num(y + 3.5 / scale_)
        << "\" font-size=\"" << px(10) << "\" text-anchor=\"end\" fill=\"#555\">" << num(y)
        << "</text>\n";
  }
  out << "<text x=\"" << num(x0_ + w_ / 2) << "\" y=\"" << num(y0_ - 20 / scale_)
      << "\" font-size=\"" << px(11) << "\" text-anchor=\"middle\" fill=\"#333\">X (" << unit_
      << "), + to the right</text>\n";
  const Pt y_title{x0_ - 50 / scale_, y0_ + h_ / 2};
  out << "<text x=\"" << num(y_title.x) << "\" y=\"" << num(y_title.y) << "\" font-size=\""
      << px(11) << "\" text-anchor=\"middle\" fill=\"#333\" transform=\"rotate(-90 "
      << num(y_title.x) << ' ' << num(y_title.y) << ")\">Y (" << unit_
      << "), + down the page</text>\n";
  out << "</g>\n";
}

void SceneWriter::evidence(std::ostream& out) const {
  out << "<g class=\"evidence\">\n";
  for (const Evidence::Mark& m : evidence_.marks) {
    const VehicleInfo& v = vehicles_[m.vehicle];
    out << "<polyline class=\"mark\" data-vehicle=\"" << xml_escape(v.id) << "\" data-wheel=\""
        << xml_escape(m.wheel) << "\" points=\"" << pts(m.points)
        << "\" fill=\"none\" stroke=\"#2b2b2b\" stroke-opacity=\"0.75\" stroke-width=\"" << px(3.5)
        << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
    if (!m.points.empty()) {
      const Pt p = u(m.points.front());
      label(out, {p.x, p.y - 6 / scale_}, v.id + " " + m.wheel + " mark", 9.5, "#2b2b2b");
    }
  }
  for (const Evidence::Rest& r : evidence_.positions) {
    const VehicleInfo& v = vehicles_[r.vehicle];
    const Pt c = u({r.pose.x, r.pose.y});
    const double d = 5 / scale_;
    out << "<path class=\"position\" data-vehicle=\"" << xml_escape(v.id) << "\" d=\"M"
        << num(c.x - d) << ',' << num(c.y - d) << " L" << num(c.x + d) << ',' << num(c.y + d)
        << " M" << num(c.x - d) << ',' << num(c.y + d) << " L" << num(c.x + d) << ','
        << num(c.y - d) << "\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(2)
        << "\" fill=\"none\"/>\n";
    label(out, {c.x + 8 / scale_, c.y - 6 / scale_}, v.id + " position", 9.5, v.colour, "start");
  }
  for (const Evidence::Rest& r : evidence_.rest) {
    const VehicleInfo& v = measured_body(r);
    if (r.has_heading) {
      out << "<polygon class=\"outline measured\" data-vehicle=\"" << xml_escape(v.id)
          << "\" data-state=\"measured-rest\" points=\"" << pts(rectangle(v, r.pose))
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1.8)
          << "\" stroke-dasharray=\"" << px(7) << ' ' << px(4) << "\"/>\n";
      out << "<polygon class=\"heading-mark measured\" points=\"" << pts(heading_mark(v, r.pose))
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1)
          << "\" stroke-dasharray=\"" << px(3) << ' ' << px(2) << "\"/>\n";
    } else {
      const Pt c = u({r.pose.x, r.pose.y});
      out << "<circle class=\"measured-rest-point\" data-vehicle=\"" << xml_escape(v.id)
          << "\" cx=\"" << num(c.x) << "\" cy=\"" << num(c.y) << "\" r=\"" << num(r.sigma * k_)
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1.5)
          << "\" stroke-dasharray=\"" << px(5) << ' ' << px(3) << "\"/>\n";
    }
    const Pt c = u({r.pose.x, r.pose.y});
    label(out, {c.x, c.y + 0.5 * v.width * k_ + 14 / scale_},
          v.id + " measured rest" + (r.has_heading ? "" : " (no heading; circle: sigma)"), 10,
          v.colour);
  }
  out << "</g>\n";
}

void SceneWriter::paths(std::ostream& out) const {
  out << "<g class=\"paths\">\n";
  for (const VehicleInfo& vehicle : vehicles_) {
    if (vehicle.fixed || vehicle.x.empty()) continue;
    // A trailer's paths (wheels LT, RT and CG, the CG path dashed) come after its vehicle's.
    for (const VehicleInfo* body : bodies(vehicle)) {
      const VehicleInfo& b = *body;
      if (b.x.empty()) continue;
      for (std::size_t w = 0; w < b.wheels.size(); ++w) {
        std::vector<Pt> path;
        path.reserve(b.x.size());
        for (std::size_t i = 0; i < b.x.size(); ++i) {
          path.push_back(Pose{b.x[i], b.y[i], b.heading[i]}.earth(b.wheels[w]));
        }
        out << "<polyline class=\"wheel-path\" data-vehicle=\"" << xml_escape(b.id)
            << "\" data-wheel=\"" << b.wheel_names[w] << "\" points=\"" << pts(path)
            << "\" fill=\"none\" stroke=\"" << b.colour
            << "\" stroke-opacity=\"0.45\" stroke-width=\"" << px(0.8) << "\"/>\n";
      }
      std::vector<Pt> cg;
      cg.reserve(b.x.size());
      for (std::size_t i = 0; i < b.x.size(); ++i) cg.push_back({b.x[i], b.y[i]});
      out << "<polyline class=\"cg-path" << (b.is_trailer ? " trailer" : "") << "\" data-vehicle=\""
          << xml_escape(b.id) << "\" points=\"" << pts(cg) << "\" fill=\"none\" stroke=\""
          << b.colour << "\" stroke-width=\"" << px(1.6);
      if (b.is_trailer) out << "\" stroke-dasharray=\"" << px(6) << ' ' << px(3);
      out << "\"/>\n";
    }
    const VehicleInfo& v = vehicle;
    // Time dots.
    out << "<g class=\"time-ticks\" data-vehicle=\"" << xml_escape(v.id) << "\" data-interval=\""
        << num(tick_interval_) << "\" fill=\"" << v.colour << "\">";
    std::size_t i = 0;
    const int ticks = steps_within(t_.front(), t_.back(), tick_interval_);
    for (int n = 0; n < ticks; ++n) {
      const double time = t_.front() + n * tick_interval_;
      while (i + 1 < t_.size() && t_[i + 1] <= time) ++i;
      Pt p{v.x[i], v.y[i]};
      if (i + 1 < t_.size() && t_[i + 1] > t_[i]) {
        const double f = (time - t_[i]) / (t_[i + 1] - t_[i]);
        p = {v.x[i] + f * (v.x[i + 1] - v.x[i]), v.y[i] + f * (v.y[i + 1] - v.y[i])};
      }
      const Pt q = u(p);
      out << "<circle cx=\"" << num(q.x) << "\" cy=\"" << num(q.y) << "\" r=\""
          << px(n == 0 ? 3.5 : 2) << "\"/>";
    }
    out << "</g>\n";
  }
  out << "</g>\n";
}

void SceneWriter::alternatives(std::ostream& out) const {
  if (alternatives_.empty()) return;
  out << "<g class=\"alternatives\" opacity=\"0.45\">\n";
  for (const Alternative& a : alternatives_) {
    for (const auto& [vehicle, state] : a.rests) {
      const VehicleInfo& v = vehicles_[vehicle];
      if (v.fixed || state.points.empty()) continue;
      out << "<polygon class=\"outline alternative\" data-vehicle=\"" << xml_escape(v.id)
          << "\" data-state=\"alternative-rest\" data-alternative=\"" << a.number
          << "\" data-cost=\"" << num(a.cost) << "\" points=\"" << pts(state.points)
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1.2)
          << "\" stroke-dasharray=\"" << px(1.5) << ' ' << px(2.5) << "\"/>\n";
      label(out, u({state.pose.x, state.pose.y}), "alt " + std::to_string(a.number), 9, v.colour);
    }
    for (const auto& [vehicle, state] : a.trailer_rests) {
      const VehicleInfo& t = vehicles_[vehicle].trailer.front();
      if (state.points.empty()) continue;
      out << "<polygon class=\"outline alternative trailer\" data-vehicle=\"" << xml_escape(t.id)
          << "\" data-state=\"alternative-rest\" data-alternative=\"" << a.number
          << "\" data-cost=\"" << num(a.cost) << "\" points=\"" << pts(state.points)
          << "\" fill=\"none\" stroke=\"" << t.colour << "\" stroke-width=\"" << px(1.2)
          << "\" stroke-dasharray=\"" << px(1.5) << ' ' << px(2.5) << "\"/>\n";
    }
  }
  out << "</g>\n";
}

void SceneWriter::crush(std::ostream& out, const VehicleInfo& v, const std::string& state_name,
                        const OutlineState& state) const {
  const std::size_t n = v.undeformed.size();
  if (n < 3 || v.deformed.size() != n) return;
  std::vector<bool> crushed(n);
  for (std::size_t k = 0; k < n; ++k) {
    crushed[k] = std::hypot(v.undeformed[k].x, v.undeformed[k].y) -
                     std::hypot(v.deformed[k].x, v.deformed[k].y) >
                 kCrushShown;
  }
  const auto uncrushed = std::find(crushed.begin(), crushed.end(), false);
  if (uncrushed == crushed.end()) return;  // crushed all round: nothing sensible to shade
  const std::size_t first = static_cast<std::size_t>(uncrushed - crushed.begin());
  // Every run of crushed vectors, with its uncrushed neighbour at each end so that the region
  // closes on the outline: the undeformed points one way, the deformed ones back.
  for (std::size_t i = 1; i < n; ++i) {
    const std::size_t k = (first + i) % n;
    if (!crushed[k] || crushed[(k + n - 1) % n]) continue;
    std::vector<std::size_t> run = {(k + n - 1) % n};
    std::size_t j = k;
    while (crushed[j]) {
      run.push_back(j);
      j = (j + 1) % n;
    }
    run.push_back(j);
    std::vector<Pt> region;
    for (std::size_t r : run) region.push_back(state.pose.earth(v.undeformed[r]));
    for (auto it = run.rbegin(); it != run.rend(); ++it) {
      region.push_back(state.pose.earth(v.deformed[*it]));
    }
    out << "<polygon class=\"crush\" data-vehicle=\"" << xml_escape(v.id) << "\" data-state=\""
        << state_name << "\" points=\"" << pts(region)
        << "\" fill=\"url(#smacfit-crush-hatch)\" stroke=\"#a93226\" stroke-width=\"" << px(0.6)
        << "\"/>\n";
  }
}

void SceneWriter::outline(std::ostream& out, const VehicleInfo& v, const std::string& state_name,
                          const OutlineState& state, int weight) const {
  static constexpr std::array<double, 4> kStroke = {0.9, 1.0, 1.5, 2.4};
  static constexpr std::array<double, 4> kFill = {0.0, 0.06, 0.12, 0.28};
  out << "<polygon class=\"outline simulated" << (v.is_trailer ? " trailer" : "")
      << "\" data-vehicle=\"" << xml_escape(v.id) << "\" data-state=\"" << state_name
      << "\" data-time=\"" << num(state.time) << "\" data-heading=\""
      << num(state.pose.heading * kRadToDeg) << "\" points=\"" << pts(state.points) << "\" fill=\""
      << (v.fixed ? "#bbbbbb" : v.colour) << "\" fill-opacity=\"" << (v.fixed ? 0.6 : kFill[weight])
      << "\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(kStroke[weight])
      << "\" stroke-linejoin=\"round\"/>\n";
  if (!v.fixed && (weight == 0 || weight == 3)) {
    out << "<polygon class=\"heading-mark\" points=\"" << pts(heading_mark(v, state.pose))
        << "\" fill=\"" << v.colour << "\" fill-opacity=\"" << (weight >= 3 ? 0.8 : 0.35)
        << "\"/>\n";
  }
}

void SceneWriter::outlines(std::ostream& out) const {
  out << "<g class=\"outlines\">\n";
  for (const VehicleInfo& v : vehicles_) {
    const auto state = [&](const char* name) {
      const auto it = v.states.find(name);
      return it == v.states.end() ? OutlineState{} : it->second;
    };
    const OutlineState start = state("start");
    const OutlineState first = state("first_contact");
    const OutlineState separation = state("separation");
    const OutlineState rest = state("rest");
    if (v.fixed) {
      if (rest.present) outline(out, v, "fixed", rest, 3);
      continue;
    }
    // The start outline is drawn where the vehicle moved before its first contact (more than
    // half its width), or when it never touched anything.
    const bool draw_start =
        start.present &&
        (!first.present ||
         std::hypot(first.pose.x - start.pose.x, first.pose.y - start.pose.y) > 0.5 * v.width);
    if (draw_start) outline(out, v, "start", start, 0);
    if (first.present) outline(out, v, "first-contact", first, 1);
    if (separation.present) {
      outline(out, v, "separation", separation, 2);
      crush(out, v, "separation", separation);
    }
    if (rest.present) {
      outline(out, v, "rest", rest, 3);
      if (first.present) crush(out, v, "rest", rest);
    }
    if (!v.trailer.empty()) {
      trailer_outlines(out, v, draw_start);
    }
  }
  // Labels on top of every outline.
  for (const VehicleInfo& v : vehicles_) {
    for (const VehicleInfo& t : v.trailer) {
      const auto rest = t.states.find("rest");
      if (rest == t.states.end()) continue;
      const Pt c = u({rest->second.pose.x, rest->second.pose.y});
      label(out, {c.x, c.y + 4 / scale_}, t.id, 10, t.colour, "middle", "bold");
    }
    const auto rest = v.states.find("rest");
    if (rest != v.states.end()) {
      const Pt c = u({rest->second.pose.x, rest->second.pose.y});
      label(out, {c.x, c.y - 0.5 * v.width * k_ - 8 / scale_}, v.fixed ? v.id : v.id + " rest", 12,
            v.colour, "middle", "bold");
    }
    const auto start = v.states.find("start");
    if (!v.fixed && start != v.states.end() && !v.x.empty()) {
      const Pt c = u({start->second.pose.x, start->second.pose.y});
      label(out, {c.x, c.y + 0.5 * v.width * k_ + 16 / scale_}, v.id + " start", 11, v.colour,
            "middle", "bold");
    }
  }
  out << "</g>\n";
}

// The trailer of vehicle v at every state the vehicle is drawn in (an articulated vehicle's
// outline states are those of the combination: both bodies at the same times), each with the
// hitch point.
void SceneWriter::trailer_outlines(std::ostream& out, const VehicleInfo& v, bool draw_start) const {
  const VehicleInfo& t = v.trailer.front();
  const auto draw = [&](const char* key, const std::string& name, int weight, bool shade) {
    const auto it = t.states.find(key);
    if (it == t.states.end()) return;
    const OutlineState& state = it->second;
    outline(out, t, name, state, weight);
    if (shade) crush(out, t, name, state);
    const Pt h = u(state.pose.earth({t.hitch_x, 0.0}));
    out << "<circle class=\"hitch\" data-vehicle=\"" << xml_escape(t.id) << "\" data-state=\""
        << name << "\" cx=\"" << num(h.x) << "\" cy=\"" << num(h.y) << "\" r=\"" << px(3.2)
        << "\" fill=\"#ffffff\" stroke=\"" << t.colour << "\" stroke-width=\"" << px(1.4)
        << "\"/>\n";
  };
  const bool touched = t.states.count("first_contact") > 0;
  if (draw_start) draw("start", "start", 0, false);
  draw("first_contact", "first-contact", 1, false);
  draw("separation", "separation", 2, true);
  draw("rest", "rest", 3, touched);
}

void SceneWriter::axes_glyph(std::ostream& out) const {
  const double x = x0_ + 14 / scale_;
  const double y = y0_ + 14 / scale_;
  const double len = 44 / scale_;
  out << "<g class=\"axes\">\n<rect x=\"" << num(x - 8 / scale_) << "\" y=\"" << num(y - 8 / scale_)
      << "\" width=\"" << px(96) << "\" height=\"" << px(84)
      << "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#999\" stroke-width=\"" << px(0.6)
      << "\"/>\n";
  for (const auto& [dx, dy, name] :
       {std::tuple<double, double, const char*>{len, 0, "+X"}, {0, len, "+Y"}}) {
    out << "<line x1=\"" << num(x) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x + dx)
        << "\" y2=\"" << num(y + dy) << "\" stroke=\"#222\" stroke-width=\"" << px(1.5)
        << "\" marker-end=\"url(#smacfit-arrow)\"/>\n";
    out << "<text x=\"" << num(x + dx + (dx > 0 ? 6 : -4) / scale_) << "\" y=\""
        << num(y + dy + (dy > 0 ? 14 : 4) / scale_) << "\" font-size=\"" << px(11)
        << "\" font-weight=\"bold\" fill=\"#222\">" << name << "</text>\n";
  }
  out << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << px(3)
      << "\" fill=\"none\" stroke=\"#222\" stroke-width=\"" << px(1) << "\"/>";
  out << "<text x=\"" << num(x + 12 / scale_) << "\" y=\"" << num(y + 30 / scale_)
      << "\" font-size=\"" << px(9) << "\" fill=\"#444\">Z into page</text>\n</g>\n";
}

void SceneWriter::scale_bar(std::ostream& out) const {
  const double x = x0_;
  const double y = y0_ + h_ + 22 / scale_;
  const double leading = bar_length_ / std::pow(10.0, std::floor(std::log10(bar_length_)));
  const int segments = std::abs(leading - 2.0) < 1e-9 ? 4 : 5;
  const double segment = bar_length_ / segments;
  out << "<g class=\"scale-bar\" data-length=\"" << num(bar_length_) << "\" data-unit=\"" << unit_
      << "\">\n";
  out << "<rect class=\"scale-bar-frame\" x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\""
      << num(bar_length_) << "\" height=\"" << px(6) << "\" fill=\"#ffffff\" stroke=\"#111\" "
      << "stroke-width=\"" << px(0.8) << "\"/>\n";
  for (int i = 0; i < segments; i += 2) {
    out << "<rect x=\"" << num(x + i * segment) << "\" y=\"" << num(y) << "\" width=\""
        << num(segment) << "\" height=\"" << px(6) << "\" fill=\"#111\"/>\n";
  }
  out << "<text x=\"" << num(x) << "\" y=\"" << num(y + 18 / scale_) << "\" font-size=\"" << px(10)
      << "\" text-anchor=\"middle\" fill=\"#111\">0</text>\n";
  out << "<text class=\"scale-bar-label\" x=\"" << num(x + bar_length_) << "\" y=\""
      << num(y + 18 / scale_) << "\" font-size=\"" << px(10)
      << "\" text-anchor=\"middle\" fill=\"#111\">" << num(bar_length_) << ' ' << unit_
      << "</text>\n";
  out << "<text x=\"" << num(x + bar_length_ + 18 / scale_) << "\" y=\"" << num(y + 6 / scale_)
      << "\" font-size=\"" << px(10) << "\" fill=\"#444\">grid " << num(grid_step_) << ' ' << unit_
      << "</text>\n</g>\n";
}

void SceneWriter::legend(std::ostream& out) const {
  const double top = y0_ + h_ + 60 / scale_;
  const double column = (view_w_ - 32 / scale_) / 2;
  out << "<g class=\"legend\">\n";
  out << "<rect x=\"" << num(view_x_ + 8 / scale_) << "\" y=\"" << num(top - 14 / scale_)
      << "\" width=\"" << num(view_w_ - 16 / scale_) << "\" height=\""
      << px(20.0 * legend_rows_ + 50) << "\" fill=\"#fafafa\" stroke=\"#bbb\" stroke-width=\""
      << px(0.6) << "\"/>\n";
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const LegendEntry& e = legend_[i];
    const double x = view_x_ + 16 / scale_ + static_cast<double>(i % 2) * column;
    const double y = top + static_cast<double>(i / 2) * 20 / scale_;
    const double gx = x, gy = y - 8 / scale_, gw = 30 / scale_, gh = 11 / scale_;
    auto rect = [&](const std::string& attributes) {
      out << "<rect x=\"" << num(gx) << "\" y=\"" << num(gy) << "\" width=\"" << num(gw)
          << "\" height=\"" << num(gh) << "\" " << attributes << "/>";
    };
    auto line = [&](const std::string& attributes) {
      out << "<line x1=\"" << num(gx) << "\" y1=\"" << num(gy + gh / 2) << "\" x2=\""
          << num(gx + gw) << "\" y2=\"" << num(gy + gh / 2) << "\" " << attributes << "/>";
    };
    if (e.glyph == "swatch") {
      rect("fill=\"" + e.colour + "\" fill-opacity=\"0.6\" stroke=\"" + e.colour +
           "\" stroke-width=\"" + px(1) + "\"");
    } else if (e.glyph == "outline-1") {
      rect("fill=\"none\" stroke=\"#333\" stroke-width=\"" + px(1.0) + "\"");
    } else if (e.glyph == "outline-2") {
      rect("fill=\"#333\" fill-opacity=\"0.12\" stroke=\"#333\" stroke-width=\"" + px(1.5) + "\"");
    } else if (e.glyph == "outline-3") {
      rect("fill=\"#333\" fill-opacity=\"0.28\" stroke=\"#333\" stroke-width=\"" + px(2.4) + "\"");
    } else if (e.glyph == "dashed") {
      rect("fill=\"none\" stroke=\"#333\" stroke-width=\"" + px(1.8) + "\" stroke-dasharray=\"" +
           px(7) + " " + px(4) + "\"");
    } else if (e.glyph == "hatch") {
      rect("fill=\"url(#smacfit-crush-hatch)\" stroke=\"#a93226\" stroke-width=\"" + px(0.6) +
           "\"");
    } else if (e.glyph == "cg-path") {
      line("stroke=\"#333\" stroke-width=\"" + px(1.6) + "\"");
      for (int d = 0; d < 3; ++d) {
        out << "<circle cx=\"" << num(gx + (4 + 11 * d) / scale_) << "\" cy=\"" << num(gy + gh / 2)
            << "\" r=\"" << px(2) << "\" fill=\"#333\"/>";
      }
    } else if (e.glyph == "wheel-path") {
      line("stroke=\"#333\" stroke-opacity=\"0.45\" stroke-width=\"" + px(0.8) + "\"");
    } else if (e.glyph == "mark") {
      line("stroke=\"#2b2b2b\" stroke-opacity=\"0.75\" stroke-width=\"" + px(3.5) +
           "\" stroke-linecap=\"round\"");
    } else if (e.glyph == "cross") {
      const double cx = gx + gw / 2, cy = gy + gh / 2, d = 5 / scale_;
      out << "<path d=\"M" << num(cx - d) << ',' << num(cy - d) << " L" << num(cx + d) << ','
          << num(cy + d) << " M" << num(cx - d) << ',' << num(cy + d) << " L" << num(cx + d) << ','
          << num(cy - d) << "\" stroke=\"#333\" stroke-width=\"" << px(2) << "\"/>";
    } else if (e.glyph == "alternative") {
      rect("fill=\"none\" stroke=\"#333\" stroke-opacity=\"0.45\" stroke-width=\"" + px(1.2) +
           "\" stroke-dasharray=\"" + px(1.5) + " " + px(2.5) + "\"");
    } else if (e.glyph == "hitch") {
      out << "<circle cx=\"" << num(gx + gw / 2) << "\" cy=\"" << num(gy + gh / 2) << "\" r=\""
          << px(3.2) << "\" fill=\"#ffffff\" stroke=\"#333\" stroke-width=\"" << px(1.4) << "\"/>";
    } else if (e.glyph == "zone") {
      rect("fill=\"" + e.colour + "\" stroke=\"#b8a878\" stroke-width=\"" + px(0.8) + "\"");
    }
    out << "<text x=\"" << num(x + 38 / scale_) << "\" y=\"" << num(y + 1 / scale_)
        << "\" font-size=\"" << px(11) << "\" fill=\"#222\">" << xml_escape(e.text) << "</text>\n";
  }
  const double foot = top + legend_rows_ * 20 / scale_ + 6 / scale_;
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(foot) << "\" font-size=\""
      << px(10.5) << "\" fill=\"#333\">Frame: SAE earth axes seen from above. X to the right, +Y "
      << "down the page (Y is 90\xc2\xb0 clockwise from X), Z into the page; headings clockwise "
      << "from +X.</text>\n";
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(foot + 15 / scale_)
      << "\" font-size=\"" << px(10.5) << "\" fill=\"#333\">Lengths in "
      << (unit_ == "ft" ? "feet (1 ft = 0.3048 m)" : "metres") << "; one drawing unit is one "
      << unit_ << ". Simulated: solid; measured: dashed.</text>\n";
  out << "</g>\n";
}

std::string SceneWriter::write(const SceneSvgOptions& options) {
  layout();
  std::ostringstream out;
  if (options.standalone) out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" id=\"smacfit-scene\" "
      << "viewBox=\"" << num(view_x_) << ' ' << num(view_y_) << ' ' << num(view_w_) << ' '
      << num(view_h_) << "\" width=\"" << num(view_w_ * scale_) << "\" height=\""
      << num(view_h_ * scale_) << "\" data-length-unit=\"" << unit_ << "\" data-units-per-metre=\""
      << num(k_) << "\" data-px-per-unit=\"" << num(scale_) << "\" data-plot=\"" << num(x0_) << ' '
      << num(y0_) << ' ' << num(w_) << ' ' << num(h_) << "\" data-colours=\"";
  for (std::size_t i = 0; i < vehicles_.size(); ++i) out << (i ? " " : "") << vehicles_[i].colour;
  out << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  out << "<title>Scene diagram: " << xml_escape(name_) << "</title>\n";
  out << "<desc>Plan view to scale in the SAE frame: X to the right, +Y down the page, Z into the "
         "page; one user unit is one "
      << (unit_ == "ft" ? "foot" : "metre") << ".</desc>\n";
  const double hatch = 5 / scale_;
  out << "<defs>\n<pattern id=\"smacfit-crush-hatch\" patternUnits=\"userSpaceOnUse\" width=\""
      << num(hatch) << "\" height=\"" << num(hatch) << "\" patternTransform=\"rotate(45)\">"
      << "<rect width=\"" << num(hatch) << "\" height=\"" << num(hatch)
      << "\" fill=\"#e74c3c\" fill-opacity=\"0.25\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\""
      << num(hatch) << "\" stroke=\"#a93226\" stroke-width=\"" << px(1.4) << "\"/></pattern>\n"
      << "<marker id=\"smacfit-arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" "
      << "markerWidth=\"6\" markerHeight=\"6\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" "
      << "fill=\"#222\"/></marker>\n</defs>\n";
  out << "<rect class=\"background\" x=\"" << num(view_x_) << "\" y=\"" << num(view_y_)
      << "\" width=\"" << num(view_w_) << "\" height=\"" << num(view_h_)
      << "\" fill=\"#ffffff\"/>\n";
  title(out);
  zones(out);
  grid(out);
  out << "<rect class=\"plot-frame\" x=\"" << num(x0_) << "\" y=\"" << num(y0_) << "\" width=\""
      << num(w_) << "\" height=\"" << num(h_) << "\" fill=\"none\" stroke=\"#444\" stroke-width=\""
      << px(1) << "\"/>\n";
  evidence(out);
  paths(out);
  alternatives(out);
  outlines(out);
  if (options.moving_layer) out << "<g id=\"smacfit-moving\"></g>\n";
  axes_glyph(out);
  scale_bar(out);
  legend(out);
  out << "</svg>\n";
  return out.str();
}

}  // namespace

std::string scene_svg(const nlohmann::json& result, const SceneSvgOptions& options) {
  SceneWriter writer(result);
  return writer.write(options);
}

}  // namespace smacfit
