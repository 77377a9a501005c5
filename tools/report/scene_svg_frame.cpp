#include <cmath>
#include <tuple>

#include "tools/report/scene_svg_writer.h"
#include "tools/report/text_format.h"

namespace smacfit::scene_svg_detail {

void SceneWriter::title(std::ostream& out) const {
  out << "<g class=\"title\">\n";
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(view_y_ + 24 / scale_)
      << "\" font-size=\"" << px(17) << "\" font-weight=\"bold\" fill=\"#111\">"
      << xml_escape(s_.name) << "</text>\n";
  std::string sub = "smacfit " + s_.command + (s_.command == "fit" ? " (best fit)" : "") +
                    ": plan view to scale, SAE frame, lengths in " +
                    (s_.unit == "ft" ? std::string("feet") : std::string("metres"));
  if (!s_.version.empty()) sub += "; version " + s_.version;
  if (!s_.sha.empty()) sub += "; case sha256 " + s_.sha.substr(0, 12);
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(view_y_ + 42 / scale_)
      << "\" font-size=\"" << px(11.5) << "\" fill=\"#444\">" << xml_escape(sub) << "</text>\n";
  out << "</g>\n";
}

void SceneWriter::zones(std::ostream& out) const {
  out << "<g class=\"zones\">\n";
  const double x1 = x0_ + w_;
  const double y1 = y0_ + h_;
  for (std::size_t z = 0; z < s_.zones.size(); ++z) {
    const Zone& zone = s_.zones[z];
    std::vector<Pt> polygon;
    if (zone.half_plane) {
      // The plot rectangle cut by the line; "right" is 90 deg clockwise from the line's
      // direction seen from above, which in these axes (y down) is cross(d, p - a) > 0.
      polygon = {{x0_, y0_}, {x1, y0_}, {x1, y1}, {x0_, y1}};
      const Pt a = u(zone.from);
      const Pt b = u(zone.to);
      const double sign = zone.right ? 1.0 : -1.0;
      polygon = clip_to_line(polygon, a, b, sign);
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
    label(5, c, c, zone.name + " (\xce\xbc " + num(zone.friction) + ")", 11, "#6b5a2a");
  }
  out << "</g>\n";
}

// The case's road geometry (`scene.site`): polygons filled faintly, then lines; a feature the
// case names is labelled, after everything else (priority 6) and clear of the vehicles and marks.
void SceneWriter::site(std::ostream& out) const {
  if (s_.site_lines.empty() && s_.site_polygons.empty()) return;
  out << "<g class=\"site\">\n";
  for (const SiteShape& shape : s_.site_polygons) {
    out << "<polygon class=\"site-polygon\" data-name=\"" << xml_escape(shape.name)
        << "\" points=\"" << pts(shape.points) << "\" fill=\"#d5d8dc\" fill-opacity=\"0.55\" "
        << "stroke=\"#6c7a89\" stroke-width=\"" << px(1.2) << "\"/>\n";
    if (shape.labelled) site_label(shape, true);
  }
  for (const SiteShape& shape : s_.site_lines) {
    out << "<polyline class=\"site-line\" data-name=\"" << xml_escape(shape.name) << "\" points=\""
        << pts(shape.points) << "\" fill=\"none\" stroke=\"#6c7a89\" "
        << "stroke-width=\"" << px(1.6) << "\" stroke-linejoin=\"round\"/>\n";
    if (shape.labelled) site_label(shape, false);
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
      << "\" font-size=\"" << px(11) << "\" text-anchor=\"middle\" fill=\"#333\">X (" << s_.unit
      << "), + to the right</text>\n";
  const Pt y_title{x0_ - 50 / scale_, y0_ + h_ / 2};
  out << "<text x=\"" << num(y_title.x) << "\" y=\"" << num(y_title.y) << "\" font-size=\""
      << px(11) << "\" text-anchor=\"middle\" fill=\"#333\" transform=\"rotate(-90 "
      << num(y_title.x) << ' ' << num(y_title.y) << ")\">Y (" << s_.unit
      << "), + down the page</text>\n";
  out << "</g>\n";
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
  out << "<g class=\"scale-bar\" data-length=\"" << num(bar_length_) << "\" data-unit=\"" << s_.unit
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
      << "\" text-anchor=\"middle\" fill=\"#111\">" << num(bar_length_) << ' ' << s_.unit
      << "</text>\n";
  out << "<text x=\"" << num(x + bar_length_ + 18 / scale_) << "\" y=\"" << num(y + 6 / scale_)
      << "\" font-size=\"" << px(10) << "\" fill=\"#444\">grid " << num(grid_step_) << ' '
      << s_.unit << "</text>\n</g>\n";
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
    const double x = view_x_ + 16 / scale_ + static_cast<double>(e.column) * column;
    const double y = top + static_cast<double>(e.row) * 20 / scale_;
    legend_glyph(out, e, x, y - 8 / scale_);
    out << "<text x=\"" << num(x + 38 / scale_) << "\" y=\"" << num(y + 1 / scale_)
        << "\" font-size=\"" << px(11) << "\" fill=\"#222\">" << xml_escape(e.text) << "</text>\n";
  }
  const double foot = top + legend_rows_ * 20 / scale_ + 6 / scale_;
  legend_frame_note(out, foot);
  out << "</g>\n";
}

// The glyph of a legend entry, 30 x 11 px with its top-left corner at (gx, gy).
void SceneWriter::legend_glyph(std::ostream& out, const LegendEntry& e, double gx,
                               double gy) const {
  const double gw = 30 / scale_, gh = 11 / scale_;
  auto rect = [&](const std::string& attributes) {
    out << "<rect x=\"" << num(gx) << "\" y=\"" << num(gy) << "\" width=\"" << num(gw)
        << "\" height=\"" << num(gh) << "\" " << attributes << "/>";
  };
  auto line = [&](const std::string& attributes) {
    out << "<line x1=\"" << num(gx) << "\" y1=\"" << num(gy + gh / 2) << "\" x2=\"" << num(gx + gw)
        << "\" y2=\"" << num(gy + gh / 2) << "\" " << attributes << "/>";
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
    rect("fill=\"url(#smacfit-crush-hatch)\" stroke=\"#a93226\" stroke-width=\"" + px(0.6) + "\"");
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
  } else if (e.glyph == "site-line") {
    line("stroke=\"#6c7a89\" stroke-width=\"" + px(1.6) + "\"");
  } else if (e.glyph == "site-polygon") {
    rect("fill=\"#d5d8dc\" fill-opacity=\"0.55\" stroke=\"#6c7a89\" stroke-width=\"" + px(1.2) +
         "\"");
  } else if (e.glyph == "zone") {
    rect("fill=\"" + e.colour + "\" stroke=\"#b8a878\" stroke-width=\"" + px(0.8) + "\"");
  }
}

// The two lines under the legend: the frame and the unit.
void SceneWriter::legend_frame_note(std::ostream& out, double foot) const {
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(foot) << "\" font-size=\""
      << px(10.5) << "\" fill=\"#333\">Frame: SAE earth axes seen from above. X to the right, +Y "
      << "down the page (Y is 90\xc2\xb0 clockwise from X), Z into the page; headings clockwise "
      << "from +X.</text>\n";
  out << "<text x=\"" << num(view_x_ + 16 / scale_) << "\" y=\"" << num(foot + 15 / scale_)
      << "\" font-size=\"" << px(10.5) << "\" fill=\"#333\">Lengths in "
      << (s_.unit == "ft" ? "feet (1 ft = 0.3048 m)" : "metres") << "; one drawing unit is one "
      << s_.unit << ". Simulated: solid; measured: dashed.</text>\n";
}

}  // namespace smacfit::scene_svg_detail
