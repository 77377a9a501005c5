// The HTML report: one self-contained page (no network access when opened) with the scene
// diagram and a time slider that moves the vehicles along the simulated motion, the time
// histories, and for a fit the unknowns with their uncertainty (histograms after a Monte Carlo
// run), the residual table coloured by normalised residual and CRASH3 beside the fit; the run
// record. The page embeds the result object itself (the same JSON as `--json`) and renders
// everything from it, so `smacfit report RESULT.json --html` gives the same page.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/units.h"

namespace smacfit {

// The page for a result object carrying the report data of tools/report/report_data.h. Its
// stylesheet and script live in tools/report/ and are embedded at build time. Its diagram,
// tables, plots and keys are in `units` (`smacfit report --units`), else in the result's
// display system (result_unit_system, tools/report/scene_svg.h); `<body data-units>` names it.
std::string html_report(const nlohmann::json& result,
                        std::optional<UnitSystem> units = std::nullopt);

// The JSON text embedded in the page: `result` with every '<' written as \u003c, so that it
// can sit inside a <script> element; parses back to `result`.
std::string embedded_json(const nlohmann::json& result);

// The printed page, as a `<style media="print">` element: A4, its margins, the margin boxes'
// fonts and "page N of M" at the bottom right (the same on every page smacfit writes), and in
// the boxes `top_left`, `top_right` and, unless empty, `bottom_left`, each escaped so that it
// cannot end the element.
std::string print_margin_style(const std::string& top_left, const std::string& top_right,
                               const std::string& bottom_left);

// The running head and foot of every printed page, as a `<style media="print">` element: the
// case name and `smacfit COMMAND VERSION` at the top, the SHA-256 of the case input at the
// bottom left, in the page's margin boxes; the case's text escaped so that it cannot end the
// element.
std::string print_page_style(const std::string& command, const std::string& name,
                             const std::string& sha, const std::string& version);

}  // namespace smacfit
