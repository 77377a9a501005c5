#include "tools/report/scene_svg.h"

#include <sstream>

#include "tools/report/scene_svg_writer.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace scene_svg_detail {

std::string SceneWriter::write(const SceneSvgOptions& options) {
  layout();
  std::ostringstream out;
  if (options.standalone) out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" id=\"smacfit-scene\" "
      << "viewBox=\"" << num(view_x_) << ' ' << num(view_y_) << ' ' << num(view_w_) << ' '
      << num(view_h_) << "\" width=\"" << num(view_w_ * scale_) << "\" height=\""
      << num(view_h_ * scale_) << "\" data-length-unit=\"" << s_.unit
      << "\" data-units-per-metre=\"" << num(s_.k) << "\" data-px-per-unit=\"" << num(scale_)
      << "\" data-plot=\"" << num(x0_) << ' ' << num(y0_) << ' ' << num(w_) << ' ' << num(h_)
      << "\" data-colours=\"";
  for (std::size_t i = 0; i < s_.vehicles.size(); ++i)
    out << (i ? " " : "") << s_.vehicles[i].colour;
  out << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  out << "<title>Scene diagram: " << xml_escape(s_.name) << "</title>\n";
  out << "<desc>Plan view to scale in the SAE frame: X to the right, +Y down the page, Z into the "
         "page; one user unit is one "
      << (s_.unit == "ft" ? "foot" : "metre") << ".</desc>\n";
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
  // The road geometry over the grid and under everything measured or simulated: road edges
  // under tire marks under vehicles.
  site(out);
  out << "<rect class=\"plot-frame\" x=\"" << num(x0_) << "\" y=\"" << num(y0_) << "\" width=\""
      << num(w_) << "\" height=\"" << num(h_) << "\" fill=\"none\" stroke=\"#444\" stroke-width=\""
      << px(1) << "\"/>\n";
  evidence(out);
  paths(out);
  alternatives(out);
  outlines(out);
  // The vehicles at the slider's time move over the outlines but under the labels, so that no
  // position of the slider (the start, where a page is printed) hides a label.
  if (options.moving_layer) out << "<g id=\"smacfit-moving\"></g>\n";
  labels(out);
  axes_glyph(out);
  scale_bar(out);
  legend(out);
  out << "</svg>\n";
  return out.str();
}

}  // namespace scene_svg_detail

UnitSystem result_unit_system(const nlohmann::json& result) {
  if (!result.is_object() || !result.contains("scene") || !result["scene"].is_object()) {
    return UnitSystem::Si;
  }
  const nlohmann::json& scene = result["scene"];
  const auto unit = scene.find("length_unit");
  return unit != scene.end() && unit->is_string() && unit->get<std::string>() == "ft"
             ? UnitSystem::Us
             : UnitSystem::Si;
}

std::string scene_svg(const nlohmann::json& result, const SceneSvgOptions& options) {
  scene_svg_detail::SceneWriter writer(result, options.units);
  return writer.write(options);
}

}  // namespace smacfit
