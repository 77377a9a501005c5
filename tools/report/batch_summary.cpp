#include "tools/report/batch_summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/limits.h"
#include "tools/report/html_report.h"
#include "tools/report/results_json.h"
#include "tools/report/scene_svg.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

using Json = nlohmann::json;

// Reads members of a result as hostile input: the first problem found stays in `problem`, and
// every read after it gives nothing.
class HostileReader {
 public:
  bool ok() const { return problem_.empty(); }
  const std::string& problem() const { return problem_; }
  void fail(const std::string& path, const std::string& message) {
    if (ok()) problem_ = path + ": " + message;
  }

  // The member `key` of `object` (at `path`), or null when absent; a problem if `object` is not
  // an object.
  const Json& member(const Json& object, const char* key, const std::string& path) {
    static const Json kNull;
    if (!object.is_object()) {
      fail(path, "not an object");
      return kNull;
    }
    const auto at = object.find(key);
    return at == object.end() ? kNull : *at;
  }

  // A finite number; nothing when it is null or absent and not `required`.
  std::optional<double> number(const Json& object, const char* key, const std::string& path,
                               bool required) {
    const Json& value = member(object, key, path);
    const std::string where = path.empty() ? key : path + "." + key;
    if (!ok()) return std::nullopt;
    if (value.is_null()) {
      if (required) fail(where, "missing");
      return std::nullopt;
    }
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      fail(where, "not a finite number");
      return std::nullopt;
    }
    return value.get<double>();
  }

  std::string text(const Json& object, const char* key, const std::string& path) {
    const Json& value = member(object, key, path);
    if (ok() && (!value.is_string() || value.get<std::string>().empty())) {
      fail(path.empty() ? key : path + "." + key, "not a non-empty string");
    }
    return ok() ? value.get<std::string>() : std::string();
  }

  // An array of at most `most` items.
  const Json& array(const Json& object, const char* key, const std::string& path,
                    std::size_t most) {
    static const Json kEmpty = Json::array();
    const Json& value = member(object, key, path);
    const std::string where = path.empty() ? key : path + "." + key;
    if (ok() && !value.is_array()) fail(where, "not an array");
    if (ok() && value.size() > most) fail(where, "more than " + std::to_string(most) + " items");
    return ok() ? value : kEmpty;
  }

 private:
  std::string problem_;
};

bool one_of(const std::string& value, std::initializer_list<const char*> names) {
  return std::any_of(names.begin(), names.end(), [&](const char* n) { return value == n; });
}

void read_header_fields(const Json& result, HostileReader* in, SummaryEntry* entry) {
  if (!result.is_object()) return in->fail("result", "not a JSON object");
  if (in->text(result, "format", "") != "smacfit-result/1" && in->ok()) {
    in->fail("format", "not smacfit-result/1");
  }
  if (in->text(result, "command", "") != "fit" && in->ok()) in->fail("command", "not fit");
  entry->status = in->text(result, "status", "");
  if (in->ok() && !one_of(entry->status, {"converged", "not_converged"})) {
    in->fail("status", "not converged or not_converged");
  }
  entry->exit_status = entry->status == "converged" ? 0 : 3;
  if (in->ok() && result.contains("stopped_by")) {
    entry->stopped_by = in->text(result, "stopped_by", "");
  }
  // A Monte Carlo run that a guard stopped leaves the fit converged and the case not (exit 3).
  const Json& mc = in->member(result, "monte_carlo", "");
  if (in->ok() && !mc.is_null()) {
    const Json& stopped = in->member(mc, "stopped", "monte_carlo");
    if (in->ok() && !stopped.is_null() &&
        (!stopped.is_number_integer() || stopped.get<long long>() < 0)) {
      in->fail("monte_carlo.stopped", "not a whole number >= 0");
    } else if (in->ok() && !stopped.is_null() && stopped.get<long long>() > 0) {
      entry->exit_status = 3;
      entry->status = "not_converged";
    }
  }
  entry->quality = in->text(result, "quality", "");
  if (in->ok() && !one_of(*entry->quality,
                          {"good", "suspiciously good", "questionable", "poor", "unassessed"})) {
    in->fail("quality", "not good, suspiciously good, questionable, poor or unassessed");
  }
  entry->cost = in->number(result, "cost", "", true);
  const Json& dof = in->member(result, "degrees_of_freedom", "");
  if (in->ok() && !dof.is_number_integer()) {
    in->fail("degrees_of_freedom", "not a whole number");
  } else if (in->ok()) {
    entry->degrees_of_freedom = dof.get<long long>();
  }
  entry->p_value = in->number(result, "p_value", "", false);
  if (in->ok() && entry->p_value && (*entry->p_value < 0 || *entry->p_value > 1)) {
    in->fail("p_value", "not from 0 to 1");
  }
  entry->wall_seconds = in->number(in->member(result, "run", ""), "wall_seconds", "run", true);
  if (in->ok() && *entry->wall_seconds < 0) in->fail("run.wall_seconds", "negative");
}

void read_vehicle_fields(const Json& result, HostileReader* in, SummaryEntry* entry) {
  const std::size_t most = limits::kMaxVehicles;
  const Json& vehicles = in->array(result, "vehicles", "", most);
  const Json& unknowns = in->array(result, "unknowns", "", limits::kMaxListEntries);
  const Json& crash3 = in->array(in->member(result, "crash3", ""), "vehicles", "crash3", most);
  for (std::size_t v = 0; v < vehicles.size() && in->ok(); ++v) {
    const std::string path = "vehicles[" + std::to_string(v) + "]";
    SummaryVehicle row;
    row.id = in->text(vehicles[v], "id", path);
    row.impact_speed = in->number(vehicles[v], "impact_speed", path, false);
    for (std::size_t u = 0; u < unknowns.size() && in->ok(); ++u) {
      const std::string at = "unknowns[" + std::to_string(u) + "]";
      if (in->text(unknowns[u], "name", at) == row.id + ".speed") {
        row.impact_speed_sd = in->number(unknowns[u], "sd", at, false);
      }
    }
    for (std::size_t c = 0; c < crash3.size() && in->ok(); ++c) {
      const std::string at = "crash3.vehicles[" + std::to_string(c) + "]";
      if (in->text(crash3[c], "id", at) == row.id) {
        row.crash3_impact_speed = in->number(crash3[c], "impact_speed", at, false);
      }
    }
    entry->vehicles.push_back(row);
  }
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// A number of the summary as JSON: its shortest exact form, or null.
Json json_number(const std::optional<double>& value) { return value ? Json(*value) : Json(); }

// A number of the summary as text: JSON's shortest exact form (empty when there is none).
std::string number_text(const std::optional<double>& value) {
  return value ? Json(*value).dump() : std::string();
}

std::string join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += (text.empty() ? "" : "; ") + line;
  return text;
}

std::string display_number(const std::optional<double>& value, int decimals) {
  return value ? fixed(*value, decimals) : std::string();
}

std::string p_value_display(const std::optional<double>& value) {
  if (!value) return "n/a";
  if (*value >= 1e-4) return fixed(*value, 4);
  std::ostringstream out;
  out << std::scientific << std::setprecision(1) << *value;
  return out.str();
}

// "V1 7.60 ± 1.07; V2 ..." in m/s, or in mph for a case in US units.
std::string speeds_text(const SummaryEntry& e, bool crash3) {
  const double scale = shown_unit(Dimension::Speed, e.units).per_si;
  const auto speed_text = [scale](const std::optional<double>& speed) {
    return speed ? display_number(*speed * scale, 2) : std::string("n/a");
  };
  std::string text;
  for (const SummaryVehicle& v : e.vehicles) {
    if (!text.empty()) text += "; ";
    text += v.id + " " + speed_text(crash3 ? v.crash3_impact_speed : v.impact_speed);
    if (!crash3 && v.impact_speed_sd) text += " ± " + speed_text(v.impact_speed_sd);
  }
  return text;
}

std::string speed_unit(const SummaryEntry& e) {
  return std::string(shown_unit(Dimension::Speed, e.units).name);
}

// Whether a case of the summary is shown in US units: then each speed cell of the index names
// its unit, since the cases' units may differ (an all-SI index says "in m/s" once).
bool any_in_us_units(const std::vector<SummaryEntry>& entries) {
  return std::any_of(entries.begin(), entries.end(),
                     [](const SummaryEntry& e) { return e.units == UnitSystem::Us; });
}

std::map<std::string, int> status_counts(const std::vector<SummaryEntry>& entries) {
  std::map<std::string, int> counts;
  for (const SummaryEntry& e : entries) ++counts[e.status];
  return counts;
}

void index_row(const SummaryEntry& e, bool unit_in_cells, std::ostream& out) {
  const std::string unit = unit_in_cells ? " " + speed_unit(e) : "";
  out << "<tr class=\"" << xml_escape(e.status) << "\"><td>" << xml_escape(e.name) << "<br><small>"
      << xml_escape(e.case_path) << "</small></td><td>" << xml_escape(e.status)
      << (e.resumed ? " (kept)" : "") << "</td><td>" << xml_escape(e.quality.value_or(""))
      << "</td><td class=\"number\">" << display_number(e.cost, 3) << "</td><td class=\"number\">"
      << (e.has_result ? p_value_display(e.p_value) : "") << "</td>";
  if (e.has_result) {
    out << "<td>" << xml_escape(speeds_text(e, false) + unit) << "</td><td>"
        << xml_escape(speeds_text(e, true) + unit) << "</td><td class=\"number\">"
        << display_number(e.wall_seconds, 2) << "</td><td><a href=\"" << xml_escape(e.name)
        << ".html\">report</a> · <a href=\"" << xml_escape(e.name)
        << ".json\">json</a> · <a href=\"" << xml_escape(e.name) << ".md\">md</a>";
    if (e.stopped_by) out << "<br><small>stopped: " << xml_escape(*e.stopped_by) << "</small>";
    if (!e.notes.empty()) out << "<br><small>" << xml_escape(join(e.notes)) << "</small>";
    out << "</td></tr>\n";
  } else {
    out << "<td colspan=\"4\"><pre>" << xml_escape(join(e.errors)) << "</pre>";
    if (!e.notes.empty()) out << "<small>" << xml_escape(join(e.notes)) << "</small>";
    out << "</td></tr>\n";
  }
}

// What a printed page of the index is of: the number of cases and, where they share one, their
// folder ("smacfit batch: 12 cases in cases/").
std::string batch_title(const std::vector<SummaryEntry>& entries) {
  std::string title = "smacfit batch: " + std::to_string(entries.size()) + " case" +
                      (entries.size() == 1 ? "" : "s");
  if (entries.empty()) return title;
  const std::filesystem::path folder =
      std::filesystem::path(entries.front().case_path).parent_path();
  for (const SummaryEntry& e : entries) {
    if (std::filesystem::path(e.case_path).parent_path() != folder) return title;
  }
  return folder.empty() ? title : title + " in " + folder.string() + "/";
}

}  // namespace

ResultFields read_result_fields(const nlohmann::json& result) {
  HostileReader in;
  SummaryEntry entry;
  read_header_fields(result, &in, &entry);
  if (in.ok()) read_vehicle_fields(result, &in, &entry);
  if (!in.ok()) return {std::nullopt, in.problem()};
  entry.has_result = true;
  entry.units = result_unit_system(result);
  return {entry, ""};
}

std::string summary_csv(const std::vector<SummaryEntry>& entries) {
  std::size_t most_vehicles = 0;
  for (const SummaryEntry& e : entries) most_vehicles = std::max(most_vehicles, e.vehicles.size());
  std::ostringstream out;
  out << "case,name,status,quality,cost,degrees_of_freedom,p_value";
  for (std::size_t v = 1; v <= most_vehicles; ++v) {
    out << ",vehicle_" << v << ",impact_speed_" << v << ",impact_speed_sd_" << v
        << ",crash3_impact_speed_" << v;
  }
  out << ",wall_seconds,resumed,result,report,error\n";
  for (const SummaryEntry& e : entries) {
    out << csv_cell(e.case_path) << ',' << csv_cell(e.name) << ',' << e.status << ','
        << csv_cell(e.quality.value_or("")) << ',' << number_text(e.cost) << ','
        << (e.degrees_of_freedom ? std::to_string(*e.degrees_of_freedom) : "") << ','
        << number_text(e.p_value);
    for (std::size_t v = 0; v < most_vehicles; ++v) {
      if (v < e.vehicles.size()) {
        const SummaryVehicle& vehicle = e.vehicles[v];
        out << ',' << csv_cell(vehicle.id) << ',' << number_text(vehicle.impact_speed) << ','
            << number_text(vehicle.impact_speed_sd) << ','
            << number_text(vehicle.crash3_impact_speed);
      } else {
        out << ",,,,";
      }
    }
    out << ',' << number_text(e.wall_seconds) << ',' << (e.resumed ? 1 : 0) << ','
        << (e.has_result ? csv_cell(e.name + ".json") : "") << ','
        << (e.has_result ? csv_cell(e.name + ".html") : "") << ',' << csv_cell(join(e.errors))
        << '\n';
  }
  return out.str();
}

nlohmann::json summary_json(const std::vector<SummaryEntry>& entries, int exit_status) {
  Json cases = Json::array();
  for (const SummaryEntry& e : entries) {
    Json vehicles = Json::array();
    for (const SummaryVehicle& v : e.vehicles) {
      vehicles.push_back({{"id", v.id},
                          {"impact_speed", json_number(v.impact_speed)},
                          {"impact_speed_sd", json_number(v.impact_speed_sd)},
                          {"crash3_impact_speed", json_number(v.crash3_impact_speed)}});
    }
    cases.push_back({
        {"case", e.case_path},
        {"name", e.name},
        {"status", e.status},
        {"exit_status", e.exit_status},
        {"quality", e.quality ? Json(*e.quality) : Json()},
        {"cost", json_number(e.cost)},
        {"degrees_of_freedom", e.degrees_of_freedom ? Json(*e.degrees_of_freedom) : Json()},
        {"p_value", json_number(e.p_value)},
        {"vehicles", vehicles},
        {"wall_seconds", json_number(e.wall_seconds)},
        {"stopped_by", e.stopped_by ? Json(*e.stopped_by) : Json()},
        {"resumed", e.resumed},
        {"result", e.has_result ? Json(e.name + ".json") : Json()},
        {"report", e.has_result ? Json(e.name + ".html") : Json()},
        {"errors", e.errors},
        {"notes", e.notes},
    });
  }
  return {{"format", "smacfit-batch/1"},
          {"version", program_version()},
          {"exit_status", exit_status},
          {"cases", cases}};
}

std::string index_html(const std::vector<SummaryEntry>& entries) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<title>smacfit batch</title>\n<style>\n"
         "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222}\n"
         "table{border-collapse:collapse}th,td{border:1px solid #ccc;padding:.3em .6em;"
         "text-align:left;vertical-align:top}\nth{background:#f0f0f0}\n"
         ".converged{background:#eef8ee}.not_converged{background:#fff6dd}"
         ".bad_input,.numerical_failure,.internal_error{background:#fde8e8}\n"
         "td.number{text-align:right;font-variant-numeric:tabular-nums}\n"
         // A case's problems and its path wrap within the page: unwrapped, one long message
         // widened the table past the window and past a printed page, whose right columns were
         // cut off.
         "td pre{margin:0;white-space:pre-wrap}td pre,td small{overflow-wrap:anywhere}\n"
         // Printed, a case's row stays on one page; the page, and the batch and its number in
         // its margins, are print_margin_style's, as on the fit's and crash's pages.
         "@media print{tr{break-inside:avoid}}\n"
         "</style>\n"
      << print_margin_style(batch_title(entries), std::string("smacfit batch ") + program_version(),
                            "")
      << "</head>\n<body>\n<h1>smacfit batch</h1>\n";
  out << "<p>" << entries.size() << " case" << (entries.size() == 1 ? "" : "s");
  for (const auto& [status, count] : status_counts(entries)) {
    out << ", " << count << " " << xml_escape(status);
  }
  const bool unit_in_cells = any_in_us_units(entries);
  out << (unit_in_cells ? ". Impact speeds in each case's display units (fit ± sd; CRASH3 "
                          "beside; summary.csv and summary.json in m/s). Summary: "
                        : ". Impact speeds in m/s (fit ± sd; CRASH3 beside). Summary: ")
      << "<a href=\"summary.csv\">summary.csv</a>, <a href=\"summary.json\">summary.json</a>."
         "</p>\n<table>\n<tr><th>case</th><th>status</th><th>quality</th><th>cost</th>"
         "<th>p-value</th><th>impact speeds (fit)</th><th>CRASH3</th><th>wall (s)</th>"
         "<th>files</th></tr>\n";
  for (const SummaryEntry& e : entries) index_row(e, unit_in_cells, out);
  out << "</table>\n</body>\n</html>\n";
  return out.str();
}

std::string summary_text(const std::vector<SummaryEntry>& entries, const std::string& output_dir) {
  std::ostringstream text;
  text << "smacfit batch: " << entries.size() << " case" << (entries.size() == 1 ? "" : "s");
  for (const auto& [name, count] : status_counts(entries)) text << ", " << count << " " << name;
  const auto resumed = std::count_if(entries.begin(), entries.end(),
                                     [](const SummaryEntry& e) { return e.resumed; });
  if (resumed > 0) text << " (" << resumed << " kept from an earlier run)";
  text << "\n";
  for (const SummaryEntry& e : entries) {
    text << "  " << std::left << std::setw(28) << e.name << ' ' << std::setw(18) << e.status
         << std::right;
    if (e.has_result) {
      text << " cost " << display_number(e.cost, 3) << "  p " << p_value_display(e.p_value) << "  "
           << speeds_text(e, false) << " " << speed_unit(e) << "\n";
    } else {
      text << " " << join(e.errors) << '\n';
    }
    if (e.stopped_by) text << "    stopped: " << *e.stopped_by << '\n';
    for (const std::string& note : e.notes) text << "    " << note << '\n';
  }
  const std::filesystem::path dir(output_dir);
  text << "Summary in " << (dir / "summary.csv").string() << ", " << (dir / "summary.json").string()
       << " and " << (dir / "index.html").string() << "\n";
  return text.str();
}

}  // namespace smacfit
