#include "tools/report/crash_page.h"

#include <sstream>
#include <vector>

#include "core/units.h"
#include "tools/case/input_text.h"
#include "tools/report/crash_report.h"
#include "tools/report/html_report.h"
#include "tools/report/results_json.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

// Print-friendly and plain: the page is an exhibit, read on screen or printed to PDF.
constexpr const char* kStyle =
    "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:70em}\n"
    "table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #ccc;padding:.3em .6em;"
    "text-align:left}th{background:#f0f0f0}td.number{text-align:right;"
    "font-variant-numeric:tabular-nums}\npre{background:#f8f8f8;padding:1em;overflow-x:auto;"
    "font-size:.85em}\n.meta{color:#555;font-size:.9em}\n"
    // Printed as the fit's page is (its A4 page, running head and foot: print_page_style), the
    // text report small enough that its tables (up to about 135 columns) keep their rows on one
    // line; a longer line of prose wraps.
    "@media print{body{margin:0;max-width:none}pre{white-space:pre-wrap;background:none;padding:0;"
    "font-size:8.5px}table,tr{break-inside:avoid}}\n";

std::string cell(const std::optional<double>& value, double scale, int decimals) {
  return value ? fixed(*value * scale, decimals) : std::string("-");
}

// The impact speed in the units of the table's last three columns: the display system's first.
std::vector<const char*> impact_speed_units(UnitSystem units) {
  if (units == UnitSystem::Us) return {"mph", "km/h", "m/s"};
  return {"m/s", "km/h", "mph"};
}

// In SI: energy in kJ, delta-V in m/s; in US units: ft-lb and mph.
void result_table(const Crash3CaseAnalysis& a, UnitSystem units, std::ostream& out) {
  const bool us = units == UnitSystem::Us;
  const double foot_pound = unit_factor(Dimension::Length, "ft").value_or(1.0) *
                            unit_factor(Dimension::Force, "lbf").value_or(1.0);  // J
  const std::vector<const char*> speed_units = impact_speed_units(units);
  out << "<table>\n<tr><th>vehicle</th><th>crush energy (" << (us ? "ft-lb" : "kJ")
      << ")</th><th>delta-V (" << (us ? "mph" : "m/s") << ")</th><th>PDOF (deg)</th>";
  for (const char* unit : speed_units) out << "<th>impact speed (" << unit << ")</th>";
  out << "</tr>\n";
  for (const Crash3VehicleResult& v : a.crash3.vehicles) {
    const auto in_unit_of = [&v](const char* unit, int decimals) {
      return v.impact_speed ? fixed(in_unit(*v.impact_speed, Dimension::Speed, unit), decimals)
                            : std::string("-");
    };
    out << "<tr><td>" << xml_escape(v.id) << "</td><td class=\"number\">"
        << (us ? fixed(v.crush_energy / foot_pound, 0) : fixed(v.crush_energy / 1000.0, 2))
        << "</td><td class=\"number\">"
        << cell(v.delta_v, us ? shown_unit(Dimension::Speed, units).per_si : 1.0, 2)
        << "</td><td class=\"number\">" << cell(v.pdof, kRadToDeg, 1) << "</td>";
    for (const char* unit : speed_units) {
      out << "<td class=\"number\">" << in_unit_of(unit, std::string(unit) == "m/s" ? 2 : 1)
          << "</td>";
    }
    out << "</tr>\n";
  }
  out << "</table>\n";
}

}  // namespace

std::string crash_html(const CaseFile& case_file, const Crash3CaseAnalysis& a, UnitSystem units) {
  const std::string name = a.scenario.name;
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>smacfit "
         "crash: "
      << xml_escape(name) << "</title>\n<style>\n"
      << kStyle << "</style>\n"
      << print_page_style("crash", name, case_file.sha256, program_version())
      << "</head>\n<body>\n<h1>smacfit crash: " << xml_escape(name)
      << "</h1>\n<p class=\"meta\">Case <code>" << xml_escape(printable(case_file.path))
      << "</code>, SHA-256 <code>" << xml_escape(case_file.sha256) << "</code></p>\n";
  out << "<h2>Result (method: " << xml_escape(std::string(crash3_method_name(a.crash3.method)))
      << ")</h2>\n";
  result_table(a, units, out);
  out << "<h2>Report</h2>\n<pre>" << xml_escape(crash_report(case_file, a, units)) << "</pre>\n";
  out << "<script type=\"application/json\" id=\"smacfit-result\">"
      << embedded_json(crash_result_json(case_file, a)) << "</script>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace smacfit
