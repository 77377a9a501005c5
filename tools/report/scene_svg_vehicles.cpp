#include <algorithm>
#include <array>
#include <cmath>

#include "core/scenario.h"
#include "tools/report/scene_svg_writer.h"
#include "tools/report/text_format.h"

namespace smacfit::scene_svg_detail {

void SceneWriter::evidence(std::ostream& out) const {
  out << "<g class=\"evidence\">\n";
  for (const Evidence::Mark& m : s_.evidence.marks) {
    const VehicleInfo& v = s_.vehicles[m.vehicle];
    out << "<polyline class=\"mark\" data-vehicle=\"" << xml_escape(v.id) << "\" data-wheel=\""
        << xml_escape(m.wheel) << "\" points=\"" << pts(m.points)
        << "\" fill=\"none\" stroke=\"#2b2b2b\" stroke-opacity=\"0.75\" stroke-width=\"" << px(3.5)
        << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
    for (std::size_t i = 1; i < m.points.size(); ++i) drawn({u(m.points[i - 1]), u(m.points[i])});
    if (!m.points.empty()) {
      const Pt p = u(m.points.front());
      label(3, p, {p.x, p.y - 6 / scale_}, v.id + " " + m.wheel + " mark", 9.5, "#2b2b2b");
    }
  }
  for (const Evidence::Rest& r : s_.evidence.positions) {
    const VehicleInfo& v = s_.vehicles[r.vehicle];
    const Pt c = u({r.pose.x, r.pose.y});
    const double d = 5 / scale_;
    out << "<path class=\"position\" data-vehicle=\"" << xml_escape(v.id) << "\" d=\"M"
        << num(c.x - d) << ',' << num(c.y - d) << " L" << num(c.x + d) << ',' << num(c.y + d)
        << " M" << num(c.x - d) << ',' << num(c.y + d) << " L" << num(c.x + d) << ','
        << num(c.y - d) << "\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(2)
        << "\" fill=\"none\"/>\n";
    label(2, c, {c.x + 8 / scale_, c.y - 6 / scale_}, v.id + " position", 9.5, v.colour, "start");
  }
  for (const Evidence::Rest& r : s_.evidence.rest) {
    const VehicleInfo& v = measured_body(r);
    if (r.has_heading) {
      out << "<polygon class=\"outline measured\" data-vehicle=\"" << xml_escape(v.id)
          << "\" data-state=\"measured-rest\" points=\"" << pts(rectangle(v, r.pose))
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1.8)
          << "\" stroke-dasharray=\"" << px(7) << ' ' << px(4) << "\"/>\n";
      std::vector<Pt> corners;
      for (const Pt& p : rectangle(v, r.pose)) corners.push_back(u(p));
      drawn(corners);
      out << "<polygon class=\"heading-mark measured\" points=\"" << pts(heading_mark(v, r.pose))
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1)
          << "\" stroke-dasharray=\"" << px(3) << ' ' << px(2) << "\"/>\n";
    } else {
      const Pt c = u({r.pose.x, r.pose.y});
      out << "<circle class=\"measured-rest-point\" data-vehicle=\"" << xml_escape(v.id)
          << "\" cx=\"" << num(c.x) << "\" cy=\"" << num(c.y) << "\" r=\"" << num(r.sigma * s_.k)
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1.5)
          << "\" stroke-dasharray=\"" << px(5) << ' ' << px(3) << "\"/>\n";
      const double radius = r.sigma * s_.k;
      drawn({{c.x - radius, c.y - radius}, {c.x + radius, c.y + radius}});
    }
    const Pt c = u({r.pose.x, r.pose.y});
    label(1, c, {c.x, c.y + 0.5 * v.width * s_.k + 14 / scale_},
          v.id + " measured rest" + (r.has_heading ? "" : " (no heading; circle: sigma)"), 10,
          v.colour);
  }
  out << "</g>\n";
}

void SceneWriter::paths(std::ostream& out) const {
  out << "<g class=\"paths\">\n";
  for (const VehicleInfo& vehicle : s_.vehicles) {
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
    time_ticks(out, vehicle);
  }
  out << "</g>\n";
}

// Dots on a vehicle's CG path every tick interval, a bigger one at the first time.
void SceneWriter::time_ticks(std::ostream& out, const VehicleInfo& v) const {
  out << "<g class=\"time-ticks\" data-vehicle=\"" << xml_escape(v.id) << "\" data-interval=\""
      << num(tick_interval_) << "\" fill=\"" << v.colour << "\">";
  std::size_t i = 0;
  const int ticks = steps_within(s_.t.front(), s_.t.back(), tick_interval_);
  for (int n = 0; n < ticks; ++n) {
    const double time = s_.t.front() + n * tick_interval_;
    while (i + 1 < s_.t.size() && s_.t[i + 1] <= time) ++i;
    Pt p{v.x[i], v.y[i]};
    if (i + 1 < s_.t.size() && s_.t[i + 1] > s_.t[i]) {
      const double f = (time - s_.t[i]) / (s_.t[i + 1] - s_.t[i]);
      p = {v.x[i] + f * (v.x[i + 1] - v.x[i]), v.y[i] + f * (v.y[i + 1] - v.y[i])};
    }
    const Pt q = u(p);
    out << "<circle cx=\"" << num(q.x) << "\" cy=\"" << num(q.y) << "\" r=\""
        << px(n == 0 ? 3.5 : 2) << "\"/>";
  }
  out << "</g>\n";
}

void SceneWriter::alternatives(std::ostream& out) const {
  if (s_.alternatives.empty()) return;
  out << "<g class=\"alternatives\" opacity=\"0.45\">\n";
  for (const Alternative& a : s_.alternatives) {
    for (const auto& [vehicle, state] : a.rests) {
      const VehicleInfo& v = s_.vehicles[vehicle];
      if (v.fixed || state.points.empty()) continue;
      out << "<polygon class=\"outline alternative\" data-vehicle=\"" << xml_escape(v.id)
          << "\" data-state=\"alternative-rest\" data-alternative=\"" << a.number
          << "\" data-cost=\"" << num(a.cost) << "\" points=\"" << pts(state.points)
          << "\" fill=\"none\" stroke=\"" << v.colour << "\" stroke-width=\"" << px(1.2)
          << "\" stroke-dasharray=\"" << px(1.5) << ' ' << px(2.5) << "\"/>\n";
      const Pt c = u({state.pose.x, state.pose.y});
      label(4, c, c, "alt " + std::to_string(a.number), 9, v.colour);
    }
    for (const auto& [vehicle, state] : a.trailer_rests) {
      const VehicleInfo& t = s_.vehicles[vehicle].trailer.front();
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
  std::vector<Pt> drawn_points;
  for (const Pt& p : state.points) drawn_points.push_back(u(p));
  drawn(drawn_points);
  if (!v.fixed && (weight == 0 || weight == 3)) {
    out << "<polygon class=\"heading-mark\" points=\"" << pts(heading_mark(v, state.pose))
        << "\" fill=\"" << v.colour << "\" fill-opacity=\"" << (weight >= 3 ? 0.8 : 0.35)
        << "\"/>\n";
  }
}

void SceneWriter::outlines(std::ostream& out) const {
  out << "<g class=\"outlines\">\n";
  for (const VehicleInfo& v : s_.vehicles) {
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
  vehicle_labels();
  out << "</g>\n";
}

// The labels of the vehicles at rest and at their start, on top of every outline.
void SceneWriter::vehicle_labels() const {
  for (const VehicleInfo& v : s_.vehicles) {
    for (const VehicleInfo& t : v.trailer) {
      const auto rest = t.states.find("rest");
      if (rest == t.states.end()) continue;
      const Pt c = u({rest->second.pose.x, rest->second.pose.y});
      label(0, c, {c.x, c.y + 4 / scale_}, t.id, 10, t.colour, "middle", "bold");
    }
    const auto rest = v.states.find("rest");
    if (rest != v.states.end()) {
      const Pt c = u({rest->second.pose.x, rest->second.pose.y});
      label(0, c, {c.x, c.y - 0.5 * v.width * s_.k - 8 / scale_}, v.fixed ? v.id : v.id + " rest",
            12, v.colour, "middle", "bold");
    }
    const auto start = v.states.find("start");
    if (!v.fixed && start != v.states.end() && !v.x.empty()) {
      const Pt c = u({start->second.pose.x, start->second.pose.y});
      label(0, c, {c.x, c.y + 0.5 * v.width * s_.k + 16 / scale_}, v.id + " start", 11, v.colour,
            "middle", "bold");
    }
  }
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

}  // namespace smacfit::scene_svg_detail
