#include "tools/report/html_report.h"

#include <cstdio>
#include <sstream>

#include "tools/report/edr_report.h"
#include "tools/report/report_assets.h"
#include "tools/report/scene_svg.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

std::string string_at(const nlohmann::json& j, const char* a, const char* b) {
  if (!j.is_object() || !j.contains(a) || !j[a].is_object()) return "";
  const nlohmann::json& inner = j[a];
  return inner.contains(b) && inner[b].is_string() ? inner[b].get<std::string>() : "";
}

// Installed before anything else runs, so that the self-test sees every error of the page.
constexpr const char* kErrorCapture = R"(window.smacfitErrors = [];
window.addEventListener('error', function (e) {
  window.smacfitErrors.push('error: ' + (e.message || (e.target && e.target.tagName) || 'unknown') +
                            (e.lineno ? ' at line ' + e.lineno : ''));
}, true);
window.addEventListener('unhandledrejection', function (e) {
  window.smacfitErrors.push('unhandled rejection: ' + e.reason);
});
(function () {
  var original = console.error;
  console.error = function () {
    window.smacfitErrors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    return original.apply(console, arguments);
  };
}());
)";

// Runs after the report script: reports a script that failed before its own self-test.
constexpr const char* kSelftestFallback = R"(if (window.location.hash === '#selftest') {
  var box = document.getElementById('selftest');
  if (box.getAttribute('data-status') === 'not-run') {
    box.setAttribute('data-status', 'fail');
    box.textContent = JSON.stringify({errors: window.smacfitErrors, checks: {}});
  }
}
)";

// `text` as a CSS string literal: quotes, backslashes and control characters escaped, and `<`
// too, so that no text can close the <style> element.
std::string css_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\' || c == '<' || byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\%x ", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Every printed page of smacfit's HTML (the report, crash's page, the batch index): A4, its
// margins, the margin boxes' fonts and "page N of M" at the bottom right.
constexpr const char* kPrintedPage =
    "@page {\n  size: A4;\n  margin: 16mm 12mm 16mm 12mm;\n"
    "  @top-left { font: bold 9px Helvetica, Arial, sans-serif; color: #222; }\n"
    "  @top-right { font: 9px Helvetica, Arial, sans-serif; color: #555; }\n"
    "  @bottom-left { font: 8px monospace; color: #333; }\n"
    "  @bottom-right { content: \"page \" counter(page) \" of \" counter(pages); font: 9px "
    "Helvetica, Arial, sans-serif; color: #555; }\n}\n";

}  // namespace

std::string print_margin_style(const std::string& top_left, const std::string& top_right,
                               const std::string& bottom_left) {
  std::ostringstream out;
  // A4 and the margin boxes' fonts, the page number at the bottom right, then what the boxes
  // say: two @page rules, whose declarations the browser combines.
  out << "<style media=\"print\" id=\"print-running-head\">\n"
      << kPrintedPage << "@page {\n"
      << "  @top-left { content: " << css_string(top_left) << "; }\n"
      << "  @top-right { content: " << css_string(top_right) << "; }\n";
  if (!bottom_left.empty())
    out << "  @bottom-left { content: " << css_string(bottom_left) << "; }\n";
  out << "}\n</style>\n";
  return out.str();
}

// Beside the page number of the page's style sheet, so that each page of a printed exhibit names
// the run it shows.
std::string print_page_style(const std::string& command, const std::string& name,
                             const std::string& sha, const std::string& version) {
  return print_margin_style(
      name, "smacfit " + command + (version.empty() ? "" : " " + version),
      "case input SHA-256 " + (sha.empty() ? std::string("not recorded") : sha));
}

std::string embedded_json(const nlohmann::json& result) {
  const std::string text = result.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string html_report(const nlohmann::json& result, std::optional<UnitSystem> units) {
  const std::string command = result.contains("command") && result["command"].is_string()
                                  ? result["command"].get<std::string>()
                                  : "simulate";
  std::string name = string_at(result, "scene", "name");
  if (name.empty()) name = "smacfit result";
  const std::string version = string_at(result, "run", "version");
  const std::string sha = string_at(result, "run", "input_sha256");
  SceneSvgOptions svg_options;
  svg_options.standalone = false;
  svg_options.moving_layer = true;
  const UnitSystem system = units ? *units : result_unit_system(result);
  svg_options.units = system;

  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<meta name=\"generator\" content=\"smacfit " << xml_escape(version) << "\">\n"
      << "<title>smacfit " << xml_escape(command) << ": " << xml_escape(name) << "</title>\n"
      << "<style>\n"
      << report_assets::kCss << "</style>\n<script>\n"
      << kErrorCapture << "</script>\n"
      << print_page_style(command, name, sha, version) << "</head>\n<body data-units=\""
      << unit_system_name(system) << "\">\n"
      << "<header id=\"report-header\"></header>\n"
      << "<noscript><p class=\"warning\">The diagram below is static; the time slider, the plots "
         "and the tables need JavaScript.</p></noscript>\n"
      << "<section id=\"scene\">\n<h2>Scene diagram</h2>\n<figure id=\"scene-figure\">\n"
      << scene_svg(result, svg_options) << "</figure>\n"
      << "<div class=\"controls\" id=\"scene-controls\">"
      << "<button id=\"play-button\" type=\"button\" aria-pressed=\"false\">Play</button>"
      << "<input type=\"range\" id=\"time-slider\" aria-label=\"simulated time\" value=\"0\">"
      << "<span id=\"time-readout\"></span>"
      << "<label>speed <select id=\"play-rate\"><option value=\"0.1\">0.1 x</option>"
      << "<option value=\"0.25\">0.25 x</option><option value=\"1\">1 x</option></select></label>"
      << "</div>\n<div id=\"scene-readout\"></div>\n</section>\n"
      << edr_section_html(result, system) << "<div id=\"report-body\"></div>\n"
      << "<footer>Generated by smacfit " << xml_escape(version)
      << ". This page is self-contained and works offline. It embeds the result object (the "
         "same JSON as <code>--json</code>, in <code>script#smacfit-result</code>); "
         "<code>smacfit report RESULT.json --html OUT.html</code> redraws a saved "
         "result.</footer>\n"
      << "<pre id=\"selftest\" data-status=\"not-run\"></pre>\n"
      << "<script type=\"application/json\" id=\"smacfit-result\">" << embedded_json(result)
      << "</script>\n<script>\n"
      << report_assets::kPlotsJs << "</script>\n<script>\n"
      << report_assets::kJs << "</script>\n<script>\n"
      << kSelftestFallback << "</script>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace smacfit
