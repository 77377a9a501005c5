#include "tools/cli/batch_command.h"

#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tools/case/case_reader.h"
#include "tools/case/input_text.h"
#include "tools/case/unit_system.h"
#include "tools/cli/batch_files.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/fit_command.h"
#include "tools/cli/fit_run.h"
#include "tools/cli/output_files.h"
#include "tools/report/batch_summary.h"
#include "tools/report/finite_guard.h"
#include "tools/report/html_report.h"
#include "tools/report/results_json.h"

namespace smacfit {

namespace {

namespace fs = std::filesystem;

const char* status_name(int exit_status) {
  switch (exit_status) {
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

SummaryEntry entry_of(const BatchCase& batch_case, int exit_status) {
  SummaryEntry entry;
  entry.case_path = batch_case.path;
  entry.name = batch_case.name;
  entry.exit_status = exit_status;
  entry.status = status_name(exit_status);
  return entry;
}

// A case without a result: its errors, and none of its earlier files that are provably this
// batch's (the directory never shows a result that is not the case's); any other file stays.
SummaryEntry failed_case(const BatchCase& batch_case, const CaseFiles& files, int exit_status,
                         std::vector<std::string> errors, std::vector<std::string> notes) {
  SummaryEntry entry = entry_of(batch_case, exit_status);
  entry.errors = std::move(errors);
  entry.notes = std::move(notes);
  for (std::string& note : remove_own_files(files, batch_case.name)) {
    entry.notes.push_back(std::move(note));
  }
  return entry;
}

// Writes a fitted case's files all-or-nothing; its summary entry. The result records the hashes
// of NAME.md and NAME.html as written, by which a rerun trusts them (the page embeds the result
// before the hashes, which are of the page).
SummaryEntry write_case(const BatchCase& batch_case, const CaseFiles& files, FitRun& run,
                        const std::string& input_hash, double timeout_seconds, long baseline,
                        std::vector<std::string> notes) {
  run.result["batch"] = {
      {"input_sha256", input_hash}, {"case", batch_case.path}, {"name", batch_case.name}};
  if (timeout_seconds > 0) run.result["batch"]["timeout_seconds"] = timeout_seconds;
  OutputFiles outputs;
  outputs.count_this_thread_since(baseline);
  outputs.check_json(run.result, "the result drawn");
  std::string html = html_report(run.result);
  run.result["batch"]["md_sha256"] = sha256_hex(run.report);
  run.result["batch"]["html_sha256"] = sha256_hex(html);
  ResultFields fields = read_result_fields(run.result);
  if (!fields.entry) {
    return failed_case(batch_case, files, kExitInternalError,
                       {batch_case.path +
                        ": internal error: the result fails the summary's "
                        "check: " +
                        fields.problem},
                       std::move(notes));
  }
  outputs.add_json(files.json.string(), run.result, 2);
  outputs.add(files.report.string(), std::move(run.report));
  outputs.add(files.html.string(), std::move(html));
  std::ostringstream ignored;
  std::ostringstream errors;
  const int written = outputs.commit(ignored, errors);
  if (written != kExitOk) {
    std::vector<std::string> lines;
    std::string line;
    std::istringstream text(errors.str());
    while (std::getline(text, line)) lines.push_back(batch_case.path + ": " + line);
    return failed_case(batch_case, files, written, std::move(lines), std::move(notes));
  }
  SummaryEntry entry = std::move(*fields.entry);
  entry.case_path = batch_case.path;
  entry.name = batch_case.name;
  entry.exit_status = run.exit_status;
  entry.status = status_name(run.exit_status);
  entry.notes = std::move(notes);
  return entry;
}

// Why a kept result that a guard stopped is not kept, or empty: it is kept only under the same
// --timeout (under a longer one it may finish; under a shorter one it would not be this run's).
std::string stopped_under_other_timeout(const EarlierResult& earlier, double timeout_seconds) {
  const double earlier_timeout = earlier.timeout_seconds.value_or(0);
  if (!earlier.fields.entry->stopped_by || earlier_timeout == timeout_seconds) return "";
  const auto seconds = [](double t) {
    return t > 0 ? "--timeout " + nlohmann::json(t).dump() + " s" : std::string("no --timeout");
  };
  return "the kept result was stopped (" + *earlier.fields.entry->stopped_by + ") under " +
         seconds(earlier_timeout) + "; this run has " +
         (timeout_seconds > 0 ? seconds(timeout_seconds) : std::string("none"));
}

// Why a kept result in other display units than this run's is not kept, or empty: its NAME.md
// and NAME.html are written in them (the result's `scene.length_unit` says which).
std::string kept_in_other_units(const EarlierResult& earlier, UnitSystem units) {
  const UnitSystem kept = earlier.fields.entry->units;
  if (kept == units) return "";
  return std::string("the kept result's reports are in ") + (kept == UnitSystem::Us ? "US" : "SI") +
         " units; this run's are " + (units == UnitSystem::Us ? "US" : "SI");
}

// One case: kept from an earlier run when its result is there with the same input hash and
// passes the summary's checks (and NAME.md and NAME.html are as written, in this run's display
// units), else fitted.
SummaryEntry run_case(const BatchCase& batch_case, const BatchCommandOptions& options,
                      const fs::path& output_dir, const EarlierResult& earlier) {
  const auto started = std::chrono::steady_clock::now();
  const long baseline = non_finite_numbers_on_this_thread();
  const CaseFiles files = case_files(output_dir, batch_case.name);
  CaseReadResult read = read_case_file(batch_case.path);
  if (!read.ok()) {
    std::vector<std::string> errors;
    for (const Diagnostic& d : read.diagnostics) errors.push_back(d.to_string());
    return failed_case(batch_case, files, kExitBadInput, std::move(errors), {});
  }
  const CaseFile& case_file = read.case_file;
  // The survey a case draws (`site.survey`) is an input of its page: a changed survey fits again.
  const std::string input_hash = batch_input_hash(
      case_file.site.survey ? case_file.text + "\nsite.survey " + case_file.site.survey->sha256
                            : case_file.text,
      batch_case);
  std::vector<std::string> notes;
  if (!options.rerun && earlier.claimed && earlier.input_sha256 == input_hash) {
    const std::string problem = kept_result_problem(files, earlier);
    std::string other_run =
        problem.empty() ? stopped_under_other_timeout(earlier, options.timeout_seconds) : "";
    if (problem.empty() && other_run.empty()) {
      other_run = kept_in_other_units(
          earlier, display_unit_system(case_file, unit_system_named(options.units)));
    }
    if (problem.empty() && other_run.empty()) {
      SummaryEntry entry = *earlier.fields.entry;
      entry.case_path = batch_case.path;
      entry.name = batch_case.name;
      entry.resumed = true;
      return entry;
    }
    notes.push_back(files.json.string() + ": " +
                    (problem.empty() ? other_run : "the kept result is not trusted: " + problem) +
                    "; the case was fitted again");
  }
  FitRunOptions run_options;
  run_options.monte_carlo = batch_case.monte_carlo;
  run_options.threads = options.threads;
  run_options.optimizer = batch_case.optimizer;
  if (batch_case.random_seed) run_options.random_seed = *batch_case.random_seed;
  run_options.max_wall_seconds = options.timeout_seconds;
  run_options.units = unit_system_named(options.units);
  FitRun run = run_fit(case_file, run_options, started);
  if (run.exit_status == kExitBadInput || run.exit_status == kExitNumericalFailure) {
    return failed_case(batch_case, files, run.exit_status, std::move(run.errors), std::move(notes));
  }
  return write_case(batch_case, files, run, input_hash, options.timeout_seconds, baseline,
                    std::move(notes));
}

// Drawn in one write, so that nothing else on the terminal comes between its parts.
void show_progress(int done, int total) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  const std::string bar =
      "\rsmacfit batch: [" + std::string(static_cast<std::size_t>(filled), '#') +
      std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] " + std::to_string(done) +
      "/" + std::to_string(total) + " cases" + (done == total ? "\n" : "");
  std::cerr << bar << std::flush;
}

// Runs every case on `jobs` threads; entry i is case i's, whatever the schedule. Each case's
// whole result is dropped once its files are written: only its summary entry is kept.
std::vector<SummaryEntry> run_cases(const std::vector<BatchCase>& cases,
                                    const std::vector<EarlierResult>& earlier,
                                    const BatchCommandOptions& options, const fs::path& output_dir,
                                    bool progress) {
  std::vector<SummaryEntry> entries(cases.size());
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
        entries[i] = run_case(cases[i], options, output_dir, earlier[i]);
      } catch (const std::exception& e) {
        entries[i] = entry_of(cases[i], kExitInternalError);
        entries[i].errors = {cases[i].path + ": internal error: " + e.what()};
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
  return entries;
}

int batch_exit_status(const std::vector<SummaryEntry>& entries) {
  const auto any = [&](int status) {
    return std::any_of(entries.begin(), entries.end(),
                       [status](const SummaryEntry& e) { return e.exit_status == status; });
  };
  if (any(kExitInternalError)) return kExitInternalError;
  if (any(kExitBadInput)) return kExitBadInput;
  if (any(kExitNumericalFailure)) return kExitNumericalFailure;
  if (any(kExitNotConverged)) return kExitNotConverged;
  return kExitOk;
}

// The command line's problems (the manifest's are the case list's).
std::vector<std::string> option_problems(const BatchCommandOptions& options) {
  std::vector<std::string> problems;
  if (options.output_dir.empty()) {
    problems.push_back("--out: an empty path; give the output directory");
  }
  // The command line's rules (cli_support.h), for a caller that skipped it.
  for (const std::string& problem :
       {whole_number_problem("--jobs", options.jobs, kThreadsRange),
        whole_number_problem("--threads", options.threads, kThreadsRange),
        whole_number_problem("--monte-carlo", options.monte_carlo, kMonteCarloRange),
        number_problem("--timeout", options.timeout_seconds, kTimeoutRange)}) {
    if (!problem.empty()) problems.push_back(problem);
  }
  if (!options.optimizer.empty()) {
    FitOptions fit_options;
    fit_options.optimizer = options.optimizer;
    for (const Problem& problem : fit_options.validate()) {
      if (problem.field == "fit.optimizer") problems.push_back("--optimizer: " + problem.message);
    }
  }
  return problems;
}

// Creates the output directory; why it cannot be, or empty once it is there.
std::string create_output_directory(const fs::path& dir) {
  struct stat status {};
  if (stat(dir.c_str(), &status) == 0 && !S_ISDIR(status.st_mode)) {
    return "it exists and is not a folder (" +
           std::string(S_ISREG(status.st_mode) ? "a file" : file_kind(status.st_mode)) + ")";
  }
  std::error_code error;
  fs::create_directories(dir, error);
  std::error_code status_error;
  if (fs::is_directory(dir, status_error)) return "";
  return error ? error.message() : "not a folder";
}

// Checks the output directory, locks it (creating it when it is not there) and reads what an
// earlier run left of each case; the problems, when the batch must not run.
std::vector<std::string> prepare_output_directory(const BatchCommandOptions& options,
                                                  const std::vector<BatchCase>& cases,
                                                  OutputDirectoryLock* lock,
                                                  std::vector<EarlierResult>* earlier) {
  const fs::path output_dir(options.output_dir);
  std::error_code error;
  const bool existed = fs::is_directory(output_dir, error);
  std::string problem;
  if (existed && !lock->lock(output_dir, &problem)) return {problem};
  std::vector<std::string> problems = output_directory_problems(options, cases, earlier);
  if (!problems.empty() || existed) return problems;
  if (const std::string why = create_output_directory(output_dir); !why.empty()) {
    return {"--out " + printable(options.output_dir) +
            ": cannot create the output directory: " + why};
  }
  if (!lock->lock(output_dir, &problem)) return {problem};
  return {};
}

int refuse(const std::vector<std::string>& problems, std::ostream& err) {
  for (const std::string& p : problems) err << p << '\n';
  err << "smacfit: nothing was run or written\n";
  return kExitBadInput;
}

}  // namespace

std::string batch_input_hash(const std::string& case_bytes, const BatchCase& batch_case) {
  std::ostringstream options;
  options << "smacfit-batch/1\nversion " << program_version() << "\nmonte_carlo "
          << batch_case.monte_carlo << "\noptimizer " << batch_case.optimizer << "\nseed "
          << (batch_case.random_seed ? std::to_string(*batch_case.random_seed) : "case") << "\n";
  return sha256_hex(sha256_hex(case_bytes) + "\n" + options.str());
}

int run_batch_command(const BatchCommandOptions& options, std::ostream& out, std::ostream& err) {
  std::vector<std::string> problems = option_problems(options);
  const BatchCaseList list = list_batch_cases(options);
  problems.insert(problems.end(), list.problems.begin(), list.problems.end());
  if (!problems.empty()) return refuse(problems, err);
  OutputDirectoryLock lock;
  std::vector<EarlierResult> earlier;
  problems = prepare_output_directory(options, list.cases, &lock, &earlier);
  if (!problems.empty()) return refuse(problems, err);
  const fs::path output_dir(options.output_dir);
  if (const int swept = sweep_temporaries(output_dir, list.cases); swept > 0) {
    err << "smacfit batch: removed " << swept << " temporary file" << (swept == 1 ? "" : "s")
        << " of an interrupted run from " << options.output_dir << '\n';
  }

  const bool progress = options.progress && isatty(STDERR_FILENO) != 0;
  const std::vector<SummaryEntry> entries =
      run_cases(list.cases, earlier, options, output_dir, progress);
  earlier.clear();

  const long baseline = non_finite_numbers_on_this_thread();
  const int status = batch_exit_status(entries);
  OutputFiles outputs;
  outputs.count_this_thread_since(baseline);
  outputs.add((output_dir / "summary.csv").string(), summary_csv(entries));
  outputs.add_json((output_dir / "summary.json").string(), summary_json(entries, status), 2);
  outputs.add((output_dir / "index.html").string(), index_html(entries));
  outputs.set_stdout(summary_text(entries, options.output_dir));
  const int written = outputs.commit(out, err);
  if (written != kExitOk) return written;
  for (const SummaryEntry& e : entries) {
    for (const std::string& line : e.errors) err << line << '\n';
    for (const std::string& line : e.notes) err << line << '\n';
  }
  return status;
}

}  // namespace smacfit
