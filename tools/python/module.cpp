// The `smacfit._smacfit` extension module: the library code of the `smacfit` command (the case
// reader, the rules, the engine, CRASH3, the fitter and the result objects) called in process.
// Results are the `--json` objects converted to Python; the pure-Python package around it
// (tools/python/smacfit/) gives the public functions, the exceptions and the Dask helpers.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/crash3.h"
#include "core/limits.h"
#include "core/simulate.h"
#include "fit/fitter.h"
#include "tools/case/case_reader.h"
#include "tools/case/case_rules.h"
#include "tools/case/case_summary.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/crash_command.h"
#include "tools/cli/fit_command.h"
#include "tools/cli/fit_run.h"
#include "tools/cli/output_files.h"
#include "tools/cli/report_command.h"
#include "tools/report/case_json.h"
#include "tools/report/crash_report.h"
#include "tools/report/report_data.h"
#include "tools/report/result_checks.h"
#include "tools/report/results_json.h"

namespace py = pybind11;

namespace smacfit {
namespace {

// Problems with the input: raised in Python as smacfit.CaseError with every line.
struct InputProblems : std::runtime_error {
  explicit InputProblems(std::vector<std::string> lines)
      : std::runtime_error(lines.empty() ? std::string("bad input") : lines.front()),
        problems(std::move(lines)) {}
  std::vector<std::string> problems;
};

// A numerical failure: raised in Python as smacfit.NumericalError.
struct NumericalProblem : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<std::string> diagnostic_lines(const std::vector<Diagnostic>& diagnostics) {
  std::vector<std::string> lines;
  for (const Diagnostic& d : diagnostics) lines.push_back(d.to_string());
  return lines;
}

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list(value.size());
      for (std::size_t i = 0; i < value.size(); ++i) list[i] = to_python(value[i]);
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = to_python(item);
      return dict;
    }
    default:
      return py::none();
  }
}

// `depth` counts the enclosing lists and dicts: a result is nested at most kMaxResultDepth
// levels (tools/report/result_checks.h), and a deeper value (or one that holds itself) is refused
// before the recursion could exhaust the stack.
nlohmann::json from_python(const py::handle& value, int depth = 0) {
  if (depth > kMaxResultDepth) {
    throw py::value_error("result: nested more than " + std::to_string(kMaxResultDepth) +
                          " levels deep, which no smacfit result is");
  }
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<std::int64_t>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [key, item] : value.cast<py::dict>()) {
      object[py::str(key).cast<std::string>()] = from_python(item, depth + 1);
    }
    return object;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json array = nlohmann::json::array();
    for (const py::handle& item : value) array.push_back(from_python(item, depth + 1));
    return array;
  }
  // A numpy array or scalar (the time histories): through its own list or number.
  if (py::hasattr(value, "tolist")) return from_python(value.attr("tolist")(), depth);
  throw py::type_error("cannot convert a " +
                       py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>() +
                       " into a result value");
}

// A case read and checked field by field, with its text (for pickling: a case goes to Dask
// workers as its text and its file name, and is read there again).
struct Case {
  CaseFile file;
};

std::shared_ptr<Case> read_case(const std::string& text, const std::string& label) {
  CaseReadResult read = read_case_text(text, label);
  if (!read.ok()) throw InputProblems(diagnostic_lines(read.diagnostics));
  auto loaded = std::make_shared<Case>();
  loaded->file = std::move(read.case_file);
  return loaded;
}

std::shared_ptr<Case> read_case_path(const std::string& path) {
  CaseReadResult read = read_case_file(path);
  if (!read.ok()) throw InputProblems(diagnostic_lines(read.diagnostics));
  auto loaded = std::make_shared<Case>();
  loaded->file = std::move(read.case_file);
  return loaded;
}

void require(const CaseFile& case_file, CaseCommand command) {
  const std::vector<Diagnostic> problems = case_problems(case_file, command);
  if (!problems.empty()) throw InputProblems(diagnostic_lines(problems));
}

py::dict check_case(const Case& loaded) {
  const CaseFile& case_file = loaded.file;
  require(case_file, case_file.has_fit_section ? CaseCommand::Fit : CaseCommand::Simulate);
  py::dict would_not_run;
  would_not_run["crash"] = diagnostic_lines(case_problems(case_file, CaseCommand::Crash));
  would_not_run["fit"] = case_file.has_fit_section
                             ? std::vector<std::string>()
                             : diagnostic_lines(case_problems(case_file, CaseCommand::Fit));
  py::dict out;
  out["case"] = case_file.path;
  out["name"] = case_file.scenario.name;
  out["input_sha256"] = case_file.sha256;
  out["has_fit_section"] = case_file.has_fit_section;
  out["summary"] = describe_case(case_file);
  out["would_not_run"] = would_not_run;
  // What reads but may not be what was meant (a number without its unit among values in one):
  // `check --json`'s `warnings`, each {file, line, column, field, message}.
  nlohmann::json warnings = nlohmann::json::array();
  for (const Diagnostic& d : case_file.warnings()) warnings.push_back(diagnostic_json(d));
  out["warnings"] = to_python(warnings);
  return out;
}

// `simulate --json` (report data included); without `history` unless asked for.
py::object simulate_case(const Case& loaded, bool history) {
  const CaseFile& case_file = loaded.file;
  require(case_file, CaseCommand::Simulate);
  nlohmann::json result_json;
  {
    py::gil_scoped_release released;
    HistoryRecorder recorder(case_file.scenario);
    const SimulationResult result = simulate(case_file.scenario, &recorder);
    if (result.status == RunStatus::InvalidInput) {
      throw InputProblems({case_file.path + ": " + result.message()});
    }
    if (result.status == RunStatus::NumericalFailure) {
      throw NumericalProblem(case_file.path + ": numerical failure: " + result.message());
    }
    result_json = simulation_result_json(case_file, result);
    add_report_data(case_file, case_file.scenario, result, recorder, &result_json);
  }
  const std::string non_finite = first_non_finite(result_json);
  if (!non_finite.empty()) {
    throw NumericalProblem(case_file.path + ": numerical failure: not a finite number at " +
                           non_finite);
  }
  if (!history) result_json.erase("history");
  return to_python(result_json);
}

py::object crash_case(const Case& loaded, double restitution) {
  const CaseFile& case_file = loaded.file;
  nlohmann::json result_json;
  {
    py::gil_scoped_release released;
    const Crash3CaseAnalysis analysis = analyze_case_crash3(case_file.scenario, restitution);
    if (!analysis.problems.empty()) {
      throw InputProblems(diagnostic_lines(case_file.diagnostics(analysis.problems)));
    }
    // As `smacfit crash` (exit 4): a speed or delta-V past any road vehicle's is no result.
    const std::vector<std::string> beyond = crash3_figures_beyond_limit(analysis.crash3);
    if (!beyond.empty()) {
      std::string message = case_file.path + ": numerical failure: " + beyond.front();
      for (std::size_t i = 1; i < beyond.size(); ++i) message += "; " + beyond[i];
      throw NumericalProblem(message);
    }
    result_json = crash_result_json(case_file, analysis);
  }
  const std::string non_finite = first_non_finite(result_json);
  if (!non_finite.empty()) {
    throw NumericalProblem(case_file.path + ": numerical failure: not a finite number at " +
                           non_finite);
  }
  return to_python(result_json);
}

FitRunOptions run_options(int threads, int monte_carlo, std::optional<std::uint64_t> seed,
                          const std::string& optimizer, int posterior = 0, int walkers = 0,
                          bool until_converged = false) {
  FitRunOptions options;
  options.threads = threads;
  options.monte_carlo = monte_carlo;
  options.posterior = posterior;
  options.posterior_until_converged = until_converged;
  options.posterior_walkers = walkers;
  options.random_seed = seed;
  options.optimizer = optimizer;
  return options;
}

// How often a fit waiting on the interpreter's main thread looks for a signal (Ctrl-C).
constexpr std::chrono::milliseconds kSignalPoll{50};

bool on_main_thread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// Runs `work(cancel)` (a fit with `cancel` in its options) with the GIL released. On the
// interpreter's main thread the work runs on a thread of its own while this one checks every
// 50 ms for a signal Python has to handle (PyErr_CheckSignals): on Ctrl-C `cancel` is set, the
// fit's guards refuse every further simulation so that it ends within one, and the signal's
// exception (KeyboardInterrupt) is raised instead of a result. Elsewhere (a Dask worker's
// thread) no signal reaches the thread, and the work runs here.
template <typename Work>
auto interruptible(const Work& work) {
  std::atomic<bool> cancel{false};
  if (!on_main_thread()) {
    py::gil_scoped_release released;
    return work(&cancel);
  }
  auto done = std::async(std::launch::async, [&work, &cancel] { return work(&cancel); });
  for (;;) {
    bool ready = false;
    {
      py::gil_scoped_release released;
      ready = done.wait_for(kSignalPoll) == std::future_status::ready;
    }
    if (ready) return done.get();
    if (PyErr_CheckSignals() != 0) {
      cancel.store(true);
      {
        py::gil_scoped_release released;
        done.wait();  // what it ends with (a stopped fit, an error) is dropped with it
      }
      throw py::error_already_set();
    }
  }
}

// The kept posterior samples as a numpy array (samples x unknowns), in the units of the result's
// `unknowns` (angles in degrees), walker by walker within each kept step.
py::array_t<double> posterior_samples(const FitRun& run) {
  const PosteriorSummary& posterior = *run.posterior;
  const EnsembleChain& chain = posterior.chain;
  const py::ssize_t kept =
      static_cast<py::ssize_t>(chain.steps - posterior.burn_in) * chain.walkers;
  py::array_t<double> samples({kept, static_cast<py::ssize_t>(chain.dimension)});
  auto view = samples.mutable_unchecked<2>();
  py::ssize_t row = 0;
  for (int step = posterior.burn_in; step < chain.steps; ++step) {
    for (int k = 0; k < chain.walkers; ++k, ++row) {
      for (int i = 0; i < chain.dimension; ++i) {
        view(row, i) = si_to_display(run.parameters.unknowns[i].dimension, chain.at(step, k, i));
      }
    }
  }
  return samples;
}

// The result of a fit as Python gets it, or the exception.
py::object fit_result(const CaseFile& case_file, const FitRun& run) {
  if (run.exit_status == kExitBadInput) throw InputProblems(run.errors);
  if (run.exit_status == kExitNumericalFailure) {
    throw NumericalProblem(run.errors.empty() ? case_file.path + ": numerical failure"
                                              : run.errors.front());
  }
  const std::string non_finite = first_non_finite(run.result);
  if (!non_finite.empty()) {
    throw NumericalProblem(case_file.path + ": numerical failure: not a finite number at " +
                           non_finite);
  }
  py::dict out;
  out["result"] = to_python(run.result);
  out["report"] = run.report;
  if (run.posterior && run.posterior->ok) out["posterior_samples"] = posterior_samples(run);
  return out;
}

py::object fit_case(const Case& loaded, int threads, int monte_carlo,
                    std::optional<std::uint64_t> seed, const std::string& optimizer, int posterior,
                    int walkers, bool until_converged) {
  const FitRunOptions options =
      run_options(threads, monte_carlo, seed, optimizer, posterior, walkers, until_converged);
  const auto started = std::chrono::steady_clock::now();
  const FitRun run = interruptible([&](const std::atomic<bool>* cancel) {
    FitRunOptions with_cancel = options;
    with_cancel.cancel = cancel;
    return run_fit(loaded.file, with_cancel, started);
  });
  return fit_result(loaded.file, run);
}

// A fit split up for a cluster: the search here, the Monte Carlo samples anywhere (each
// sample's draws depend only on the seed and its index), the result from all of them.
class SplitFit {
 public:
  SplitFit(std::shared_ptr<Case> loaded, int threads, int monte_carlo,
           std::optional<std::uint64_t> seed, const std::string& optimizer)
      : case_(std::move(loaded)), started_(std::chrono::steady_clock::now()) {
    plan_ = plan_fit(case_->file, run_options(threads, monte_carlo, seed, optimizer));
    if (!plan_.problems.empty()) throw InputProblems(plan_.problems);
    summary_ = interruptible([this](const std::atomic<bool>* cancel) {
      FitOptions options = plan_.fit_options;
      options.cancel = cancel;
      return fit(*plan_.model, options);
    });
  }

  bool failed() const { return summary_.status == FitStatus::Failed; }
  std::vector<double> best_values() const { return summary_.values; }
  int monte_carlo() const { return plan_.monte_carlo; }

  // The result, with the samples 0 .. N-1 in index order (as monte_carlo_samples gives them).
  py::object finish(const py::list& samples) {
    std::optional<MonteCarloSummary> mc;
    if (plan_.monte_carlo > 0 && !failed()) {
      std::vector<MonteCarloSample> all;
      for (const py::handle& item : samples) {
        const auto sample = item.cast<py::tuple>();
        all.push_back({sample[0].cast<bool>(), sample[1].cast<std::vector<double>>(),
                       sample[2].cast<std::vector<double>>()});
      }
      if (static_cast<int>(all.size()) != plan_.monte_carlo) {
        throw py::value_error("expected " + std::to_string(plan_.monte_carlo) +
                              " Monte Carlo samples, got " + std::to_string(all.size()));
      }
      mc = combine_monte_carlo(all, plan_.parameters.size(), case_->file.scenario.vehicles.size());
    }
    FitRun run;
    {
      py::gil_scoped_release released;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
      run = finish_fit(case_->file, plan_, summary_, mc, wall);
    }
    return fit_result(case_->file, run);
  }

 private:
  std::shared_ptr<Case> case_;
  std::chrono::steady_clock::time_point started_;
  FitPlan plan_;
  FitSummary summary_;
};

// A posterior whose walkers' log-densities are evaluated elsewhere (smacfit.dask.posterior): the
// search here, then the sampler of `smacfit fit --posterior`, each batch of its points (the
// starting walkers, then the proposals of each half of the ensemble) given to a Python function
// that answers (log-density, delta-V per vehicle) per point, as PosteriorDensity does. The chain
// is that of the local run, bit for bit, at the same seed.
class DistributedPosterior {
 public:
  DistributedPosterior(std::shared_ptr<Case> loaded, int threads, int samples, int walkers,
                       std::optional<std::uint64_t> seed, const std::string& optimizer,
                       bool until_converged)
      : case_(std::move(loaded)), started_(std::chrono::steady_clock::now()) {
    plan_ = plan_fit(case_->file,
                     run_options(threads, 0, seed, optimizer, samples, walkers, until_converged));
    if (!plan_.problems.empty()) throw InputProblems(plan_.problems);
    summary_ = interruptible([this](const std::atomic<bool>* cancel) {
      FitOptions options = plan_.fit_options;
      options.cancel = cancel;
      return fit(*plan_.model, options);
    });
  }

  // Whether the search left a best fit to sample around (as run_fit: not failed, not stopped).
  bool samples() const {
    return plan_.posterior && summary_.status != FitStatus::Failed && summary_.stopped_by.empty();
  }

  // The result, as smacfit.fit(case, posterior=N) gives it; `evaluate(points)` is called with
  // a list of points (lists of floats, SI) and returns a list of (log_density, delta_v) tuples.
  py::object sample(const py::object& evaluate) {
    std::optional<PosteriorSummary> posterior;
    if (samples()) {
      const PosteriorBatch batch = [&evaluate](const std::vector<std::vector<double>>& points) {
        py::gil_scoped_acquire held;
        const py::object answered = evaluate(py::cast(points));
        std::vector<PosteriorPoint> out;
        for (const py::handle& item : answered) {
          const auto pair = item.cast<py::tuple>();
          out.push_back({pair[0].cast<double>(), pair[1].cast<std::vector<double>>()});
        }
        return out;
      };
      posterior = interruptible([&](const std::atomic<bool>* cancel) {
        PosteriorOptions options = *plan_.posterior;
        options.cancel = cancel;
        return sample_posterior(*plan_.model, summary_, options, batch);
      });
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    FitRun run;
    {
      py::gil_scoped_release released;
      run = finish_fit(case_->file, plan_, summary_, std::nullopt, wall, true, posterior);
    }
    return fit_result(case_->file, run);
  }

 private:
  std::shared_ptr<Case> case_;
  std::chrono::steady_clock::time_point started_;
  FitPlan plan_;
  FitSummary summary_;
};

// The posterior's log-density of a case's fit at any point (evaluate_posterior_point), for the
// workers of smacfit.dask.posterior: the model is set up once, and each batch is evaluated with
// the GIL released.
class PosteriorDensity {
 public:
  explicit PosteriorDensity(const std::shared_ptr<Case>& loaded)
      : plan_(plan_fit(loaded->file, run_options(1, 0, std::nullopt, ""))) {
    if (!plan_.problems.empty()) throw InputProblems(plan_.problems);
  }

  py::list evaluate(const std::vector<std::vector<double>>& points) const {
    std::vector<PosteriorPoint> evaluated;
    {
      py::gil_scoped_release released;
      for (const std::vector<double>& x : points) {
        evaluated.push_back(evaluate_posterior_point(*plan_.model, x));
      }
    }
    py::list out;
    for (const PosteriorPoint& point : evaluated) {
      out.append(py::make_tuple(point.log_density, point.delta_v));
    }
    return out;
  }

 private:
  FitPlan plan_;
};

// The names of a case's unknowns (the fit's ParameterSet); none without a fit section or when
// they cannot be built (the case's problems say why when it is fitted).
std::vector<std::string> unknown_names(const Case& loaded) {
  std::vector<std::string> names;
  if (!loaded.file.has_fit_section) return names;
  std::vector<Problem> problems;
  const ParameterSet set = build_parameters(loaded.file.scenario, loaded.file.fit, &problems);
  if (!problems.empty()) return names;
  for (const Unknown& unknown : set.unknowns) names.push_back(unknown.name);
  return names;
}

// Monte Carlo samples [first, first + count) of a fit whose search ended at `best_values`:
// (ok, unknowns SI, delta-V per vehicle) each.
py::list monte_carlo_sample_range(const Case& loaded, const std::vector<double>& best_values,
                                  int first, int count, std::optional<std::uint64_t> seed,
                                  const std::string& optimizer, int threads) {
  if (first < 0 || count < 0 || first + count > limits::kMaxMonteCarloSamples) {
    throw py::value_error("samples out of range");
  }
  const FitPlan plan = plan_fit(loaded.file, run_options(threads, 0, seed, optimizer));
  if (!plan.problems.empty()) throw InputProblems(plan.problems);
  if (static_cast<int>(best_values.size()) != plan.parameters.size()) {
    throw py::value_error("best_values: one value per unknown");
  }
  std::vector<MonteCarloSample> samples;
  {
    py::gil_scoped_release released;
    samples = monte_carlo_samples(*plan.model, best_values, first, count, loaded.file.fit.uncertain,
                                  plan.fit_options);
  }
  py::list out;
  for (const MonteCarloSample& s : samples) out.append(py::make_tuple(s.ok, s.values, s.delta_v));
  return out;
}

// Writes the scene diagram and the HTML page of a result, all-or-nothing.
std::vector<std::string> write_report(const py::handle& result, const std::string& html,
                                      const std::string& svg) {
  const nlohmann::json result_json = from_python(result);
  if (html.empty() && svg.empty()) throw py::value_error("nothing to write: give html= or svg=");
  if (const std::vector<std::string> problems = result_problems(result_json, "result");
      !problems.empty()) {
    throw InputProblems(problems);
  }
  if (!result_json.is_object() || !result_json.contains("scene")) {
    throw InputProblems(
        {"the result carries no report data (`scene`, `history`, `outlines`): "
         "give the result of simulate(case, history=True) or fit()"});
  }
  OutputFiles outputs;
  std::ostringstream out;
  std::ostringstream err;
  int status = kExitOk;
  {
    py::gil_scoped_release released;
    add_figure_outputs(result_json, svg, html, &outputs);
    status = outputs.commit(out, err);
  }
  if (status == kExitNumericalFailure) throw NumericalProblem(err.str());
  if (status != kExitOk) throw py::value_error(err.str());
  std::vector<std::string> written;
  if (!svg.empty()) written.push_back(svg);
  if (!html.empty()) written.push_back(html);
  return written;
}

// The exceptions are the package's own (tools/python/smacfit/errors.py).
void register_exceptions() {
  py::register_exception_translator([](std::exception_ptr raised) {
    try {
      if (raised) std::rethrow_exception(raised);
    } catch (const InputProblems& e) {
      const py::object errors = py::module_::import("smacfit.errors");
      const py::object error = errors.attr("CaseError")(py::cast(e.problems));
      PyErr_SetObject(errors.attr("CaseError").ptr(), error.ptr());
    } catch (const NumericalProblem& e) {
      const py::object errors = py::module_::import("smacfit.errors");
      PyErr_SetString(errors.attr("NumericalError").ptr(), e.what());
    }
  });
}

void bind_case(py::module_& m) {
  py::class_<Case, std::shared_ptr<Case>>(m, "Case", R"doc(A case read and checked, field by field.

Made by smacfit.load_case (from a YAML or JSON case file, or a dict of the same structure), and
taken by every function that takes a case. It pickles as its text and its file name, so it
travels to Dask workers without the file (and is read there again).

Attributes: path (the file it was read from, or the dict's label), name (the scenario's name),
input_sha256 (of the text read), text (that text, bytes), unknowns (the names of the fit's
unknowns, nuisance parameters included; empty without a fit section).)doc")
      .def_property_readonly(
          "path", [](const Case& c) { return c.file.path; },
          "The file the case was read from, or the label of a dict.")
      .def_property_readonly(
          "name", [](const Case& c) { return c.file.scenario.name; }, "The scenario's name.")
      .def_property_readonly(
          "input_sha256", [](const Case& c) { return c.file.sha256; },
          "The SHA-256 of the text read, as results record it (run.input_sha256).")
      .def_property_readonly(
          "text", [](const Case& c) { return py::bytes(c.file.text); }, "The text read (bytes).")
      .def_property_readonly("unknowns", &unknown_names,
                             "The names of the fit's unknowns, in the order of a result's "
                             "`unknowns` and of posterior draws' columns; empty without a fit "
                             "section.")
      .def("__repr__",
           [](const Case& c) {
             return "<smacfit.Case " + c.file.path + ": " + c.file.scenario.name + ">";
           })
      .def(py::pickle(
          [](const Case& c) { return py::make_tuple(py::bytes(c.file.text), c.file.path); },
          [](const py::tuple& state) {
            return read_case(state[0].cast<std::string>(), state[1].cast<std::string>());
          }));
}

void bind_functions(py::module_& m) {
  m.def("read_case_file", &read_case_path, py::arg("path"));
  m.def("read_case_text", &read_case, py::arg("text"), py::arg("label"));
  m.def("check", &check_case, py::arg("case"));
  m.def("simulate", &simulate_case, py::arg("case"), py::arg("history"));
  m.def("crash", &crash_case, py::arg("case"), py::arg("restitution"));
  m.def("fit", &fit_case, py::arg("case"), py::arg("threads"), py::arg("monte_carlo"),
        py::arg("seed"), py::arg("optimizer"), py::arg("posterior") = 0, py::arg("walkers") = 0,
        py::arg("until_converged") = false);
  m.attr("max_threads") = limits::kMaxThreads;
  m.attr("max_monte_carlo_samples") = limits::kMaxMonteCarloSamples;
  m.attr("max_posterior_samples") = limits::kMaxPosteriorSamples;
  m.attr("optimizers") = known_optimizers();
  m.def("monte_carlo_samples", &monte_carlo_sample_range, py::arg("case"), py::arg("best_values"),
        py::arg("first"), py::arg("count"), py::arg("seed"), py::arg("optimizer"),
        py::arg("threads"));
  m.def("report", &write_report, py::arg("result"), py::arg("html"), py::arg("svg"));
}

// The pieces smacfit.dask drives: a fit split into its search and Monte Carlo samples, and the
// posterior whose walkers' densities the workers evaluate.
void bind_distributed(py::module_& m) {
  py::class_<SplitFit>(m, "SplitFit")
      .def(py::init<std::shared_ptr<Case>, int, int, std::optional<std::uint64_t>,
                    const std::string&>(),
           py::arg("case"), py::arg("threads"), py::arg("monte_carlo"), py::arg("seed"),
           py::arg("optimizer"))
      .def_property_readonly("failed", &SplitFit::failed)
      .def_property_readonly("best_values", &SplitFit::best_values)
      .def_property_readonly("monte_carlo", &SplitFit::monte_carlo)
      .def("finish", &SplitFit::finish, py::arg("samples"));

  py::class_<DistributedPosterior>(m, "DistributedPosterior")
      .def(py::init<std::shared_ptr<Case>, int, int, int, std::optional<std::uint64_t>,
                    const std::string&, bool>(),
           py::arg("case"), py::arg("threads"), py::arg("samples"), py::arg("walkers"),
           py::arg("seed"), py::arg("optimizer"), py::arg("until_converged") = false)
      .def_property_readonly("samples", &DistributedPosterior::samples)
      .def("sample", &DistributedPosterior::sample, py::arg("evaluate"));

  py::class_<PosteriorDensity>(m, "PosteriorDensity")
      .def(py::init<const std::shared_ptr<Case>&>(), py::arg("case"))
      .def("evaluate", &PosteriorDensity::evaluate, py::arg("points"));
}

}  // namespace
}  // namespace smacfit

PYBIND11_MODULE(_smacfit, m) {
  using namespace smacfit;
  m.doc() = "smacfit in process: the case reader, the SMAC engine, CRASH3 and the fitter";
  m.attr("version") = program_version();
  register_exceptions();
  bind_case(m);
  bind_functions(m);
  bind_distributed(m);
}
