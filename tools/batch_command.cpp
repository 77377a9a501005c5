#include "tools/batch_command.h"

#include <glob.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "core/limits.h"
#include "tools/case_reader.h"
#include "tools/cli_support.h"
#include "tools/finite_guard.h"
#include "tools/fit_command.h"
#include "tools/output_files.h"
#include "tools/report_command.h"
#include "tools/results_json.h"

namespace smacfit {

namespace {

namespace fs = std::filesystem;

bool is_case_file(const fs::path& path) {
  const std::string extension = path.extension().string();
  return extension == ".yaml" || extension == ".yml" || extension == ".json";
}

bool is_glob(const std::string& input) { return input.find_first_of("*?[") != std::string::npos; }

// A name that is safe as the base of a file name in the output directory.
bool is_safe_name(const std::string& name) {
  if (name.empty() || name.front() == '.' || name.size() > 200) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
  });
}

// The files of one command-line input, sorted by name.
std::vector<std::string> expand_input(const std::string& input,
                                      std::vector<std::string>* problems) {
  std::vector<std::string> paths;
  std::error_code error;
  if (is_glob(input)) {
    glob_t matches{};
    if (glob(input.c_str(), 0, nullptr, &matches) == 0) {
      for (std::size_t i = 0; i < matches.gl_pathc; ++i) {
        const fs::path path(matches.gl_pathv[i]);
        if (fs::is_regular_file(path, error)) paths.push_back(path.string());
      }
    }
    globfree(&matches);
    if (paths.empty()) problems->push_back(input + ": no case file matches this pattern");
  } else if (fs::is_directory(input, error)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(input, error)) {
      if (entry.is_regular_file(error) && is_case_file(entry.path())) {
        paths.push_back(entry.path().string());
      }
    }
    if (paths.empty()) problems->push_back(input + ": no .yaml, .yml or .json case file here");
  } else if (fs::exists(input, error)) {
    paths.push_back(input);
  } else {
    problems->push_back(input + ": no such file or directory");
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// A manifest: one case a line, `PATH [name=NAME] [monte_carlo=N] [optimizer=NAME] [seed=N]`;
// a relative path is relative to the manifest's directory; `#` starts a comment.
void read_manifest(const BatchCommandOptions& options, BatchCaseList* list) {
  const std::string& manifest = options.manifest_path;
  std::ifstream in(manifest, std::ios::binary);
  if (!in) {
    list->problems.push_back(manifest + ": cannot open the manifest");
    return;
  }
  const fs::path base = fs::path(manifest).parent_path();
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::size_t comment = line.find('#');
    if (comment != std::string::npos) line.erase(comment);
    std::vector<std::pair<std::string, std::size_t>> words;  // word, 0-based column
    for (std::size_t at = 0; at < line.size();) {
      at = line.find_first_not_of(" \t\r", at);
      if (at == std::string::npos) break;
      const std::size_t end = std::min(line.find_first_of(" \t\r", at), line.size());
      words.emplace_back(line.substr(at, end - at), at);
      at = end;
    }
    if (words.empty()) continue;
    const auto problem = [&](std::size_t column, const std::string& field,
                             const std::string& message) {
      list->problems.push_back(manifest + ":" + std::to_string(line_number) + ":" +
                               std::to_string(column + 1) + ": " + field + ": " + message);
    };
    BatchCase batch_case;
    const fs::path path(words[0].first);
    batch_case.path = path.is_absolute() || base.empty() ? path.string() : (base / path).string();
    batch_case.name = path.stem().string();
    batch_case.monte_carlo = options.monte_carlo;
    batch_case.optimizer = options.optimizer;
    bool ok = true;
    for (std::size_t w = 1; w < words.size(); ++w) {
      const auto& [word, column] = words[w];
      const std::size_t equals = word.find('=');
      const std::string key = word.substr(0, equals);
      const std::string value = equals == std::string::npos ? "" : word.substr(equals + 1);
      if (equals == std::string::npos || value.empty()) {
        problem(column, key, "expected key=value (name, monte_carlo, optimizer, seed)");
        ok = false;
      } else if (key == "name") {
        if (!is_safe_name(value)) {
          problem(column, key,
                  "must be letters, digits, '-', '_' or '.' (not first), got \"" + value + "\"");
          ok = false;
        }
        batch_case.name = value;
      } else if (key == "monte_carlo" || key == "seed") {
        const bool digits =
            value.find_first_not_of("0123456789") == std::string::npos && value.size() <= 19;
        const unsigned long long number = digits ? std::stoull(value) : 0;
        if (!digits || (key == "monte_carlo" &&
                        number > static_cast<unsigned long long>(limits::kMaxMonteCarloSamples))) {
          problem(column, key,
                  key == "seed" ? "must be a whole number >= 0, got \"" + value + "\""
                                : "must be a whole number from 0 to " +
                                      std::to_string(limits::kMaxMonteCarloSamples) + ", got \"" +
                                      value + "\"");
          ok = false;
        } else if (key == "seed") {
          batch_case.random_seed = number;
        } else {
          batch_case.monte_carlo = static_cast<int>(number);
        }
      } else if (key == "optimizer") {
        batch_case.optimizer = value;
      } else {
        problem(column, key, "unknown option (name, monte_carlo, optimizer, seed)");
        ok = false;
      }
    }
    std::error_code error;
    if (!fs::is_regular_file(batch_case.path, error)) {
      problem(words[0].second, "case", batch_case.path + ": no such case file");
      ok = false;
    }
    if (ok) list->cases.push_back(batch_case);
  }
}

// What became of one case.
struct CaseOutcome {
  int exit_status = kExitInternalError;
  std::vector<std::string> errors;  // when it has no result
  nlohmann::json result;            // its `fit --json` result, when it has one
  bool resumed = false;             // the result was there already
};

const char* outcome_status(const CaseOutcome& outcome) {
  switch (outcome.exit_status) {
    case kExitOk:
      return "converged";
    case kExitNotConverged:
      return "not_converged";
    case kExitBadInput:
      return "bad_input";
    case kExitNumericalFailure:
      return "numerical_failure";
    default:
      return "internal_error";
  }
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct CaseFiles {
  fs::path json;
  fs::path report;
  fs::path html;
};

CaseFiles case_files(const fs::path& output_dir, const std::string& name) {
  return {output_dir / (name + ".json"), output_dir / (name + ".md"),
          output_dir / (name + ".html")};
}

// The result already in the output directory for this input hash, or null.
nlohmann::json existing_result(const CaseFiles& files, const std::string& input_hash) {
  std::error_code error;
  if (!fs::is_regular_file(files.json, error) || !fs::is_regular_file(files.html, error)) {
    return nullptr;
  }
  const nlohmann::json result = nlohmann::json::parse(read_bytes(files.json), nullptr, false);
  if (result.is_discarded() || !result.is_object() || !result.contains("batch") ||
      result["batch"].value("input_sha256", std::string()) != input_hash) {
    return nullptr;
  }
  return result;
}

// A case that has no result now has no files of an earlier run either: the output directory
// never shows a result that is not the case's.
void remove_stale(const CaseFiles& files) {
  std::error_code error;
  for (const fs::path& path : {files.json, files.report, files.html}) fs::remove(path, error);
}

CaseOutcome run_case(const BatchCase& batch_case, const BatchCommandOptions& options,
                     const fs::path& output_dir) {
  const auto started = std::chrono::steady_clock::now();
  const long baseline = non_finite_numbers_on_this_thread();
  CaseOutcome outcome;
  const CaseFiles files = case_files(output_dir, batch_case.name);
  CaseReadResult read = read_case_file(batch_case.path);
  if (!read.ok()) {
    outcome.exit_status = kExitBadInput;
    for (const Diagnostic& d : read.diagnostics) outcome.errors.push_back(d.to_string());
    remove_stale(files);
    return outcome;
  }
  const CaseFile& case_file = read.case_file;
  const std::string input_hash = batch_input_hash(case_file.text, batch_case);
  if (!options.rerun) {
    nlohmann::json result = existing_result(files, input_hash);
    if (!result.is_null()) {
      outcome.resumed = true;
      outcome.exit_status =
          result.value("status", std::string()) == "converged" ? kExitOk : kExitNotConverged;
      outcome.result = std::move(result);
      return outcome;
    }
  }
  FitRunOptions run_options;
  run_options.monte_carlo = batch_case.monte_carlo;
  run_options.threads = options.threads;
  run_options.optimizer = batch_case.optimizer;
  if (batch_case.random_seed) run_options.random_seed = *batch_case.random_seed;
  FitRun run = run_fit(case_file, run_options, started);
  if (run.exit_status == kExitBadInput || run.exit_status == kExitNumericalFailure) {
    outcome.exit_status = run.exit_status;
    outcome.errors = run.errors;
    remove_stale(files);
    return outcome;
  }
  run.result["batch"] = {
      {"input_sha256", input_hash}, {"case", batch_case.path}, {"name", batch_case.name}};
  OutputFiles outputs;
  outputs.count_this_thread_since(baseline);
  outputs.add_json(files.json.string(), run.result, 2);
  outputs.add(files.report.string(), run.report);
  add_figure_outputs(run.result, "", files.html.string(), &outputs);
  std::ostringstream ignored;
  std::ostringstream errors;
  const int written = outputs.commit(ignored, errors);
  if (written != kExitOk) {
    outcome.exit_status = written;
    std::string line;
    std::istringstream lines(errors.str());
    while (std::getline(lines, line)) outcome.errors.push_back(batch_case.path + ": " + line);
    remove_stale(files);
    return outcome;
  }
  outcome.exit_status = run.exit_status;
  outcome.result = std::move(run.result);
  return outcome;
}

void show_progress(int done, int total) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::cerr << "\rsmacfit batch: [" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << done << "/"
            << total << " cases" << std::flush;
  if (done == total) std::cerr << "\n";
}

// Runs every case on `jobs` threads; outcome i is case i's, whatever the schedule.
std::vector<CaseOutcome> run_cases(const std::vector<BatchCase>& cases,
                                   const BatchCommandOptions& options, const fs::path& output_dir,
                                   bool progress) {
  std::vector<CaseOutcome> outcomes(cases.size());
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  const int total = static_cast<int>(cases.size());
  if (progress) show_progress(0, total);
  const auto worker = [&]() {
    // The interrupt signals go to the main thread, whose handler removes the temporary files.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    sigaddset(&signals, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    for (std::size_t i = next++; i < cases.size(); i = next++) {
      try {
        outcomes[i] = run_case(cases[i], options, output_dir);
      } catch (const std::exception& e) {
        outcomes[i].exit_status = kExitInternalError;
        outcomes[i].errors = {cases[i].path + ": internal error: " + e.what()};
      }
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        show_progress(++done, total);
      }
    }
  };
  const int jobs = std::max(1, std::min(options.jobs, total));
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  return outcomes;
}

// One vehicle of a summary row: its fitted impact speed, the sd of a fitted speed, CRASH3's.
struct VehicleRow {
  std::string id;
  nlohmann::json impact_speed;
  nlohmann::json impact_speed_sd;
  nlohmann::json crash3_impact_speed;
};

std::vector<VehicleRow> vehicle_rows(const nlohmann::json& result) {
  std::vector<VehicleRow> rows;
  if (!result.is_object()) return rows;
  for (const nlohmann::json& vehicle : result.value("vehicles", nlohmann::json::array())) {
    VehicleRow row;
    row.id = vehicle.value("id", std::string());
    row.impact_speed = vehicle.value("impact_speed", nlohmann::json(nullptr));
    for (const nlohmann::json& unknown : result.value("unknowns", nlohmann::json::array())) {
      if (unknown.value("name", std::string()) == row.id + ".speed") {
        row.impact_speed_sd = unknown.value("sd", nlohmann::json(nullptr));
      }
    }
    for (const nlohmann::json& c : result["crash3"].value("vehicles", nlohmann::json::array())) {
      if (c.value("id", std::string()) == row.id) {
        row.crash3_impact_speed = c.value("impact_speed", nlohmann::json(nullptr));
      }
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json summary_entry(const BatchCase& batch_case, const CaseOutcome& outcome) {
  const nlohmann::json& result = outcome.result;
  const bool has_result = result.is_object();
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehicleRow& row : vehicle_rows(result)) {
    vehicles.push_back({{"id", row.id},
                        {"impact_speed", row.impact_speed},
                        {"impact_speed_sd", row.impact_speed_sd},
                        {"crash3_impact_speed", row.crash3_impact_speed}});
  }
  const auto field = [&](const char* key) {
    return has_result ? result.value(key, nlohmann::json(nullptr)) : nlohmann::json(nullptr);
  };
  return {
      {"case", batch_case.path},
      {"name", batch_case.name},
      {"status", outcome_status(outcome)},
      {"exit_status", outcome.exit_status},
      {"quality", field("quality")},
      {"cost", field("cost")},
      {"degrees_of_freedom", field("degrees_of_freedom")},
      {"p_value", field("p_value")},
      {"vehicles", vehicles},
      {"wall_seconds",
       has_result ? result["run"].value("wall_seconds", nlohmann::json(nullptr)) : nullptr},
      {"resumed", outcome.resumed},
      {"result", has_result ? nlohmann::json(batch_case.name + ".json") : nullptr},
      {"report", has_result ? nlohmann::json(batch_case.name + ".html") : nullptr},
      {"errors", outcome.errors},
  };
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// A number of the summary as text: JSON's shortest exact form (empty for null).
std::string number_text(const nlohmann::json& value) {
  return value.is_null() ? std::string() : value.dump();
}

std::string join_errors(const nlohmann::json& errors) {
  std::string text;
  for (const nlohmann::json& e : errors) text += (text.empty() ? "" : "; ") + e.get<std::string>();
  return text;
}

std::string summary_csv(const nlohmann::json& entries) {
  std::size_t most_vehicles = 0;
  for (const nlohmann::json& e : entries)
    most_vehicles = std::max(most_vehicles, e["vehicles"].size());
  std::ostringstream out;
  out << "case,name,status,quality,cost,degrees_of_freedom,p_value";
  for (std::size_t v = 1; v <= most_vehicles; ++v) {
    out << ",vehicle_" << v << ",impact_speed_" << v << ",impact_speed_sd_" << v
        << ",crash3_impact_speed_" << v;
  }
  out << ",wall_seconds,resumed,result,report,error\n";
  for (const nlohmann::json& e : entries) {
    out << csv_cell(e["case"].get<std::string>()) << ',' << csv_cell(e["name"].get<std::string>())
        << ',' << e["status"].get<std::string>() << ','
        << (e["quality"].is_string() ? e["quality"].get<std::string>() : "") << ','
        << number_text(e["cost"]) << ',' << number_text(e["degrees_of_freedom"]) << ','
        << number_text(e["p_value"]);
    for (std::size_t v = 0; v < most_vehicles; ++v) {
      if (v < e["vehicles"].size()) {
        const nlohmann::json& vehicle = e["vehicles"][v];
        out << ',' << csv_cell(vehicle["id"].get<std::string>()) << ','
            << number_text(vehicle["impact_speed"]) << ','
            << number_text(vehicle["impact_speed_sd"]) << ','
            << number_text(vehicle["crash3_impact_speed"]);
      } else {
        out << ",,,,";
      }
    }
    out << ',' << number_text(e["wall_seconds"]) << ',' << (e["resumed"].get<bool>() ? 1 : 0) << ','
        << (e["result"].is_string() ? csv_cell(e["result"].get<std::string>()) : "") << ','
        << (e["report"].is_string() ? csv_cell(e["report"].get<std::string>()) : "") << ','
        << csv_cell(join_errors(e["errors"])) << '\n';
  }
  return out.str();
}

std::string display_number(const nlohmann::json& value, int decimals) {
  if (!value.is_number()) return "";
  return fixed(value.get<double>(), decimals);
}

std::string p_value_display(const nlohmann::json& value) {
  if (!value.is_number()) return "n/a";
  const double p = value.get<double>();
  if (p >= 1e-4) return fixed(p, 4);
  std::ostringstream out;
  out << std::scientific << std::setprecision(1) << p;
  return out.str();
}

std::string speeds_text(const nlohmann::json& vehicles, bool crash3) {
  std::string text;
  for (const nlohmann::json& v : vehicles) {
    if (!text.empty()) text += "; ";
    text += v["id"].get<std::string>() + " ";
    const nlohmann::json& speed = crash3 ? v["crash3_impact_speed"] : v["impact_speed"];
    text += speed.is_number() ? display_number(speed, 2) : std::string("n/a");
    if (!crash3 && v["impact_speed_sd"].is_number()) {
      text += " ± " + display_number(v["impact_speed_sd"], 2);
    }
  }
  return text;
}

std::string index_html(const nlohmann::json& entries) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<title>smacfit batch</title>\n<style>\n"
         "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222}\n"
         "table{border-collapse:collapse}th,td{border:1px solid #ccc;padding:.3em .6em;"
         "text-align:left;vertical-align:top}\nth{background:#f0f0f0}\n"
         ".converged{background:#eef8ee}.not_converged{background:#fff6dd}"
         ".bad_input,.numerical_failure,.internal_error{background:#fde8e8}\n"
         "td.number{text-align:right;font-variant-numeric:tabular-nums}\n"
         "</style>\n</head>\n<body>\n<h1>smacfit batch</h1>\n";
  std::map<std::string, int> counts;
  for (const nlohmann::json& e : entries) ++counts[e["status"].get<std::string>()];
  out << "<p>" << entries.size() << " case" << (entries.size() == 1 ? "" : "s");
  for (const auto& [status, count] : counts) out << ", " << count << " " << xml_escape(status);
  out << ". Impact speeds in m/s (fit ± sd; CRASH3 beside). Summary: "
         "<a href=\"summary.csv\">summary.csv</a>, <a href=\"summary.json\">summary.json</a>."
         "</p>\n<table>\n<tr><th>case</th><th>status</th><th>quality</th><th>cost</th>"
         "<th>p-value</th><th>impact speeds (fit)</th><th>CRASH3</th><th>wall (s)</th>"
         "<th>files</th></tr>\n";
  for (const nlohmann::json& e : entries) {
    const std::string status = e["status"].get<std::string>();
    out << "<tr class=\"" << xml_escape(status) << "\"><td>"
        << xml_escape(e["name"].get<std::string>()) << "<br><small>"
        << xml_escape(e["case"].get<std::string>()) << "</small></td><td>" << xml_escape(status)
        << (e["resumed"].get<bool>() ? " (kept)" : "") << "</td><td>"
        << (e["quality"].is_string() ? xml_escape(e["quality"].get<std::string>()) : "")
        << "</td><td class=\"number\">" << display_number(e["cost"], 3)
        << "</td><td class=\"number\">"
        << (e["result"].is_string() ? p_value_display(e["p_value"]) : "") << "</td>";
    if (e["result"].is_string()) {
      out << "<td>" << xml_escape(speeds_text(e["vehicles"], false)) << "</td><td>"
          << xml_escape(speeds_text(e["vehicles"], true)) << "</td><td class=\"number\">"
          << display_number(e["wall_seconds"], 2) << "</td><td><a href=\""
          << xml_escape(e["report"].get<std::string>()) << "\">report</a> · <a href=\""
          << xml_escape(e["result"].get<std::string>()) << "\">json</a> · <a href=\""
          << xml_escape(e["name"].get<std::string>() + ".md") << "\">md</a></td></tr>\n";
    } else {
      out << "<td colspan=\"4\"><pre>" << xml_escape(join_errors(e["errors"]))
          << "</pre></td></tr>\n";
    }
  }
  out << "</table>\n</body>\n</html>\n";
  return out.str();
}

int batch_exit_status(const std::vector<CaseOutcome>& outcomes) {
  const auto any = [&](int status) {
    return std::any_of(outcomes.begin(), outcomes.end(),
                       [status](const CaseOutcome& o) { return o.exit_status == status; });
  };
  if (any(kExitInternalError)) return kExitInternalError;
  if (any(kExitBadInput)) return kExitBadInput;
  if (any(kExitNumericalFailure)) return kExitNumericalFailure;
  if (any(kExitNotConverged)) return kExitNotConverged;
  return kExitOk;
}

}  // namespace

BatchCaseList list_batch_cases(const BatchCommandOptions& options) {
  BatchCaseList list;
  for (const std::string& input : options.inputs) {
    for (const std::string& path : expand_input(input, &list.problems)) {
      BatchCase batch_case;
      batch_case.path = path;
      batch_case.name = fs::path(path).stem().string();
      batch_case.monte_carlo = options.monte_carlo;
      batch_case.optimizer = options.optimizer;
      if (!is_safe_name(batch_case.name)) {
        list.problems.push_back(path +
                                ": its name is not usable as a file name in the output "
                                "directory; list it in a manifest with name=NAME");
        continue;
      }
      list.cases.push_back(batch_case);
    }
  }
  if (!options.manifest_path.empty()) read_manifest(options, &list);
  std::map<std::string, std::string> by_name;
  for (const BatchCase& batch_case : list.cases) {
    const auto [at, inserted] = by_name.emplace(batch_case.name, batch_case.path);
    if (!inserted) {
      list.problems.push_back(batch_case.path + ": its results would be named \"" +
                              batch_case.name + "\" like those of " + at->second +
                              "; give one of them another name=NAME in a manifest");
    }
  }
  if (list.problems.empty() && list.cases.empty()) {
    list.problems.push_back(
        "smacfit batch: no cases; give directories, globs, case files or "
        "--manifest FILE");
  }
  return list;
}

std::string batch_input_hash(const std::string& case_bytes, const BatchCase& batch_case) {
  std::ostringstream options;
  options << "smacfit-batch/1\nversion " << program_version() << "\nmonte_carlo "
          << batch_case.monte_carlo << "\noptimizer " << batch_case.optimizer << "\nseed "
          << (batch_case.random_seed ? std::to_string(*batch_case.random_seed) : "case") << "\n";
  return sha256_hex(sha256_hex(case_bytes) + "\n" + options.str());
}

int run_batch_command(const BatchCommandOptions& options, std::ostream& out, std::ostream& err) {
  std::vector<std::string> problems;
  if (options.output_dir.empty()) problems.push_back("--out: the output directory is required");
  if (options.jobs < 1 || options.jobs > limits::kMaxThreads) {
    problems.push_back("--jobs: must be from 1 to " + std::to_string(limits::kMaxThreads));
  }
  if (options.threads < 1 || options.threads > limits::kMaxThreads) {
    problems.push_back("--threads: must be from 1 to " + std::to_string(limits::kMaxThreads));
  }
  if (options.monte_carlo < 0 || options.monte_carlo > limits::kMaxMonteCarloSamples) {
    problems.push_back("--monte-carlo: must be from 0 to " +
                       std::to_string(limits::kMaxMonteCarloSamples));
  }
  BatchCaseList list = list_batch_cases(options);
  for (const std::string& p : list.problems) problems.push_back(p);
  const fs::path output_dir(options.output_dir);
  std::error_code error;
  if (problems.empty()) {
    fs::create_directories(output_dir, error);
    if (!fs::is_directory(output_dir, error)) {
      problems.push_back(options.output_dir + ": cannot create the output directory");
    }
  }
  if (!problems.empty()) {
    for (const std::string& p : problems) err << p << '\n';
    err << "smacfit: nothing was run or written\n";
    return kExitBadInput;
  }

  const bool progress = options.progress && isatty(STDERR_FILENO) != 0;
  const std::vector<CaseOutcome> outcomes = run_cases(list.cases, options, output_dir, progress);

  const long baseline = non_finite_numbers_on_this_thread();
  nlohmann::json entries = nlohmann::json::array();
  for (std::size_t i = 0; i < list.cases.size(); ++i) {
    entries.push_back(summary_entry(list.cases[i], outcomes[i]));
  }
  const int status = batch_exit_status(outcomes);
  const nlohmann::json summary = {{"format", "smacfit-batch/1"},
                                  {"version", program_version()},
                                  {"exit_status", status},
                                  {"cases", entries}};
  std::ostringstream text;
  std::map<std::string, int> counts;
  for (const nlohmann::json& e : entries) ++counts[e["status"].get<std::string>()];
  text << "smacfit batch: " << entries.size() << " case" << (entries.size() == 1 ? "" : "s");
  for (const auto& [name, count] : counts) text << ", " << count << " " << name;
  std::size_t resumed = 0;
  for (const CaseOutcome& o : outcomes) resumed += o.resumed ? 1 : 0;
  if (resumed > 0) text << " (" << resumed << " kept from an earlier run)";
  text << "\n";
  for (const nlohmann::json& e : entries) {
    text << "  " << std::left << std::setw(28) << e["name"].get<std::string>() << ' '
         << std::setw(18) << e["status"].get<std::string>() << std::right;
    if (e["result"].is_string()) {
      text << " cost " << display_number(e["cost"], 3) << "  p " << p_value_display(e["p_value"])
           << "  " << speeds_text(e["vehicles"], false) << " m/s\n";
    } else {
      text << " " << join_errors(e["errors"]) << '\n';
    }
  }
  text << "Summary in " << (output_dir / "summary.csv").string() << ", "
       << (output_dir / "summary.json").string() << " and " << (output_dir / "index.html").string()
       << "\n";
  OutputFiles outputs;
  outputs.count_this_thread_since(baseline);
  outputs.add((output_dir / "summary.csv").string(), summary_csv(entries));
  outputs.add_json((output_dir / "summary.json").string(), summary, 2);
  outputs.add((output_dir / "index.html").string(), index_html(entries));
  outputs.set_stdout(text.str());
  const int written = outputs.commit(out, err);
  if (written != kExitOk) return written;
  for (const nlohmann::json& e : entries) {
    for (const nlohmann::json& line : e["errors"]) err << line.get<std::string>() << '\n';
  }
  return status;
}

}  // namespace smacfit
