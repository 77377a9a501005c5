// The scene diagram: a to-scale plan view of a run in SVG, drawn from a result object that
// carries the report data of tools/report/report_data.h (`scene`, `history`, `outlines`), so that a
// saved `--json` result redraws exactly.
//
// Orientation: SVG's own axes, x to the right and y down the page, are the SAE earth axes X and
// Y seen from above (Y 90 deg clockwise from X, Z into the page), so a heading, clockwise from
// +X, is an SVG rotation. One SVG user unit is one unit of the drawing: a metre, or a foot in US
// display units (`scene.length_unit`, the display system of the run; SceneSvgOptions::units).
//
// The SVG is written here directly rather than with a library: it is a few element types
// (polygon, polyline, line, rect, text) whose coordinates we compute anyway, and the output
// stays byte-for-byte deterministic and free of dependencies.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/units.h"

namespace smacfit {

struct SceneSvgOptions {
  // A standalone file (XML declaration) or an element for inlining into an HTML page.
  bool standalone = true;
  // Adds an empty group `smacfit-moving` over the outlines and under the labels, which the HTML
  // report fills with the vehicles at the time of its slider.
  bool moving_layer = false;
  // The system the diagram is drawn and labelled in (`smacfit report --units`); unset: the
  // result's own (result_unit_system).
  std::optional<UnitSystem> units;
};

// The display system a result was made in (cases/case-format.md, "Display units"): US when its
// `scene.length_unit` is "ft", else SI (also for a result without report data).
UnitSystem result_unit_system(const nlohmann::json& result);

// The diagram of `result`; draws whatever report data the result holds (a failed fit has only
// its scene: road and evidence).
std::string scene_svg(const nlohmann::json& result, const SceneSvgOptions& options = {});

}  // namespace smacfit
