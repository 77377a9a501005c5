#include "fit/search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlopt.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "fit/parallel_for.h"
#include "fit/polish.h"
#include "fit/uncertainty.h"

namespace smacfit::fitting {

namespace {

// Scrambled Halton points in the unit cube: the radical inverse in the first primes, shifted
// by a random vector (Cranley-Patterson rotation) drawn from the fit's seed.
std::vector<std::vector<double>> quasi_random_points(int count, int dimension, std::uint64_t seed) {
  static constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> shift(dimension);
  for (double& s : shift) s = uniform(rng);
  std::vector<std::vector<double>> points;
  for (int i = 1; i <= count; ++i) {
    std::vector<double> z(dimension);
    for (int d = 0; d < dimension; ++d) {
      const int base = kPrimes[d % 16];
      double inverse = 0.0;
      double f = 1.0 / base;
      for (int k = i; k > 0; k /= base, f /= base) inverse += f * (k % base);
      z[d] = std::fmod(inverse + shift[d], 1.0);
    }
    points.push_back(z);
  }
  return points;
}

// The unknowns with a prior that decide the collision's regime (UnknownKindInfo::decides_regime).
std::vector<int> regime_unknowns(const ParameterSet& set) {
  std::vector<int> out;
  for (int i = 0; i < set.size(); ++i) {
    const Unknown& u = set.unknowns[i];
    if (u.prior && unknown_kind(u.kind).decides_regime) out.push_back(i);
  }
  return out;
}

struct NloptContext {
  CostMemory* memory;
  const UnknownBox* box;
  const Subspace* space;
};

double nlopt_objective(const std::vector<double>& z, std::vector<double>& /*gradient*/,
                       void* data) {
  const auto* context = static_cast<const NloptContext*>(data);
  return context->memory->cost(context->space->full(*context->box, z));
}

// One NLopt search in the unit cube from `x0` (SI), moving the unknowns of `space` only.
LocalMinimum nlopt_search(CostMemory* memory, const UnknownBox& box, const Subspace& space,
                          nlopt::algorithm algorithm, const std::vector<double>& x0,
                          int max_evaluations, double x_tolerance, std::uint64_t seed) {
  const unsigned n = static_cast<unsigned>(space.free.size());
  Subspace from_x0 = space;
  from_x0.base = x0;
  NloptContext context{memory, &box, &from_x0};
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_min_objective(nlopt_objective, &context);
  opt.set_maxeval(max_evaluations);
  opt.set_xtol_abs(x_tolerance);
  opt.set_ftol_abs(1e-7);
  if (std::string(opt.get_algorithm_name()).find("global") == std::string::npos) {
    opt.set_initial_step(std::vector<double>(n, 0.05));
  }
  nlopt::srand(seed);  // for the stochastic algorithms (thread-local state in NLopt)
  std::vector<double> z = from_x0.reduced(box, x0);
  double cost = kFailedCost;
  LocalMinimum result;
  try {
    const nlopt::result status = opt.optimize(z, cost);
    result.converged = status == nlopt::SUCCESS || status == nlopt::XTOL_REACHED ||
                       status == nlopt::FTOL_REACHED || status == nlopt::STOPVAL_REACHED;
  } catch (const nlopt::roundoff_limited&) {
    result.converged = true;  // as good as the floating point allows
  } catch (const std::exception&) {
    result.converged = false;
  }
  result.values = from_x0.full(box, z);
  result.cost = memory->cost(result.values);
  return result;
}

LocalMinimum nlopt_search(CostMemory* memory, const UnknownBox& box, nlopt::algorithm algorithm,
                          const std::vector<double>& x0, int max_evaluations, double x_tolerance,
                          std::uint64_t seed) {
  return nlopt_search(memory, box, whole_space(x0), algorithm, x0, max_evaluations, x_tolerance,
                      seed);
}

// Two minima are distinct when some compared unknown differs by more than `fraction` of its
// range. Compared are the unknowns the global stage searches (`compared`, the indices of
// Subspace::free): two minima that differ only in their nuisance parameters are one solution,
// refined and not.
bool distinct(const std::vector<double>& a, const std::vector<double>& b, const UnknownBox& box,
              const std::vector<int>& compared, double fraction) {
  for (int i : compared) {
    if (std::abs(a[i] - b[i]) > fraction * (box.upper[i] - box.lower[i])) return true;
  }
  return false;
}

std::optional<nlopt::algorithm> algorithm_by_name(const std::string& name) {
  static const std::pair<const char*, nlopt::algorithm> kAlgorithms[] = {
      {"LN_SBPLX", nlopt::LN_SBPLX},           {"LN_BOBYQA", nlopt::LN_BOBYQA},
      {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD}, {"LN_COBYLA", nlopt::LN_COBYLA},
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L},     {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
      {"GN_ISRES", nlopt::GN_ISRES},           {"GN_ESCH", nlopt::GN_ESCH},
  };
  for (const auto& [n, a] : kAlgorithms) {
    if (name == n) return a;
  }
  return std::nullopt;
}

// The seed of NLopt's stochastic algorithms for the search from start i (the refinements count
// on after the starts).
std::uint64_t start_seed(const FitOptions& options, int i) {
  return options.random_seed * 1000003ULL + i;
}

// Levenberg-Marquardt alone from every start (optimizer ceres).
std::vector<LocalMinimum> levenberg_marquardt_from_starts(CostMemory* memory,
                                                          const std::vector<LocalMinimum>& starts,
                                                          const FitOptions& options) {
  const int start_count = static_cast<int>(starts.size());
  std::vector<LocalMinimum> found(start_count);
  Progress progress(options.progress, start_count);
  parallel_for(start_count, options.threads, [&](int i) {
    found[i] = levenberg_marquardt(memory, starts[i].values, options.polish_iterations * 2, 1);
    // The covariance at each start's minimum is taken as well, and not used: its simulations
    // are counted in the run's evaluations, which the report gives.
    covariance_at_minimum(memory, found[i], 1);
    found[i].origin = starts[i].origin;
    progress.tick();
  });
  return found;
}

// One NLopt algorithm alone from every start, over all unknowns.
std::vector<LocalMinimum> nlopt_from_starts(CostMemory* memory, const UnknownBox& box,
                                            const std::vector<LocalMinimum>& starts,
                                            nlopt::algorithm algorithm, const FitOptions& options) {
  const int n = memory->parameters().size();
  const int start_count = static_cast<int>(starts.size());
  std::vector<LocalMinimum> found(start_count);
  Progress progress(options.progress, start_count);
  parallel_for(start_count, options.threads, [&](int i) {
    found[i] =
        nlopt_search(memory, box, algorithm, starts[i].values,
                     options.refine_evaluations_per_unknown * n, 1e-5, start_seed(options, i));
    found[i].origin = starts[i].origin;
    progress.tick();
  });
  return found;
}

// Global stage: a short derivative-free local search (Subplex) from every start, in the
// unknowns of the event; then the refinement of the best distinct basins over all unknowns.
std::vector<LocalMinimum> global_search_and_refinement(CostMemory* memory, const UnknownBox& box,
                                                       const Subspace& search,
                                                       const std::vector<LocalMinimum>& starts,
                                                       const FitOptions& options,
                                                       std::vector<std::string>* notes) {
  const int n = memory->parameters().size();
  const int searched = static_cast<int>(search.free.size());
  const int start_count = static_cast<int>(starts.size());
  std::vector<LocalMinimum> found(start_count);
  Progress progress(options.progress, start_count);
  parallel_for(start_count, options.threads, [&](int i) {
    found[i] = nlopt_search(memory, box, search, nlopt::LN_SBPLX, starts[i].values,
                            options.global_evaluations_per_unknown * searched, 1e-3,
                            start_seed(options, i));
    found[i].origin = starts[i].origin;
    progress.tick();
  });
  std::vector<LocalMinimum> basins =
      distinct_minima(found, box, search.free, options.distinct_fraction);
  const int refine = std::min<int>(options.basins, static_cast<int>(basins.size()));
  std::vector<LocalMinimum> refined(refine);
  const std::function<void(int, int)> refinement_progress = stage_callback(options, "refinement");
  Progress refinement(refinement_progress, refine);
  if (refinement_progress) refinement_progress(0, refine);  // the stage has begun: it is long
  parallel_for(refine, options.threads, [&](int i) {
    refined[i] = nlopt_search(memory, box, nlopt::LN_SBPLX, basins[i].values,
                              options.refine_evaluations_per_unknown * n, 1e-6,
                              start_seed(options, start_count + i));
    refined[i].origin = basins[i].origin;
    if (refined[i].cost > basins[i].cost) refined[i] = basins[i];
    refinement.tick();
  });
  std::ostringstream note;
  note << "NLopt Subplex from " << start_count << " starts";
  if (searched < n) {
    const bool drawn = std::any_of(starts.begin(), starts.end(), [](const LocalMinimum& s) {
      return s.origin.find("drawn from their priors") != std::string::npos;
    });
    note << " over the " << searched << " unknowns without a prior (the " << n - searched
         << " with a prior at their prior means"
         << (drawn ? ", the collision's regime drawn from its priors in every second quasi-random "
                     "start"
                   : "")
         << ")";
  }
  note << ", " << refine << (refine == 1 ? " distinct basin" : " distinct basins")
       << " refined over all " << n << " unknowns";
  notes->push_back(note.str());
  found.insert(found.end(), refined.begin(), refined.end());
  return found;
}

}  // namespace

Subspace event_subspace(const ParameterSet& set) {
  const int n = set.size();
  std::vector<double> nominal = set.start_values();
  Subspace search;
  for (int i = 0; i < n; ++i) {
    if (set.unknowns[i].prior) {
      nominal[i] =
          std::clamp(set.unknowns[i].prior->mean, set.unknowns[i].lower, set.unknowns[i].upper);
    } else {
      search.free.push_back(i);
    }
  }
  search.base = nominal;
  if (search.free.empty()) search = whole_space(nominal);
  return search;
}

namespace {

// `x` with the unknowns `drawn` set to a draw from their priors (normal, or log-normal for a
// factor), within their bounds.
void draw_from_priors(const ParameterSet& set, const std::vector<int>& drawn, std::mt19937_64* rng,
                      std::vector<double>* x) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const int i : drawn) {
    const Prior& prior = *set.unknowns[i].prior;
    const double g = normal(*rng);
    (*x)[i] = prior.log_normal ? prior.mean * std::exp(prior.sd * g) : prior.mean + prior.sd * g;
  }
  *x = set.clip(*x);
}

// The stream of the prior draws of the starts: apart from the quasi-random points' own.
constexpr std::uint64_t kRegimeDrawStream = 0x5eed'd0'a11ULL;

}  // namespace

std::vector<LocalMinimum> start_points(const ParameterSet& set, const UnknownBox& box,
                                       const Subspace& space, const FitOptions& options) {
  const int searched = static_cast<int>(space.free.size());
  std::vector<LocalMinimum> starts;
  for (std::size_t i = 0; i < options.seeds.size(); ++i) {
    starts.push_back({set.clip(options.seeds[i]), 0, false, options.seed_names[i]});
  }
  starts.push_back({space.base, 0, false, "case start values"});
  // Every second quasi-random start draws the inputs that decide the collision's regime from
  // their priors: held at the prior means, every start of a sideswipe began with the cars
  // locked together, and the search never saw the sliding contact of the truth.
  const std::vector<int> regime = regime_unknowns(set);
  std::mt19937_64 rng(options.random_seed ^ kRegimeDrawStream);
  int k = 0;
  for (const auto& z : quasi_random_points(options.starts, searched, options.random_seed)) {
    LocalMinimum start{space.full(box, z), 0, false, "quasi-random start"};
    if (k++ % 2 == 1 && !regime.empty()) {
      draw_from_priors(set, regime, &rng, &start.values);
      start.origin = "quasi-random start, collision inputs drawn from their priors";
    }
    starts.push_back(std::move(start));
  }
  return starts;
}

bool every_start_fails(CostMemory* memory, const std::vector<LocalMinimum>& starts, int threads) {
  const int start_count = static_cast<int>(starts.size());
  std::vector<char> start_failed(start_count, 0);
  parallel_for(start_count, threads,
               [&](int i) { start_failed[i] = memory->cost(starts[i].values) >= kFailedCost; });
  return std::all_of(start_failed.begin(), start_failed.end(), [](char f) { return f != 0; });
}

std::vector<LocalMinimum> search_from_starts(CostMemory* memory, const UnknownBox& box,
                                             const Subspace& space,
                                             const std::vector<LocalMinimum>& starts,
                                             const FitOptions& options,
                                             std::vector<std::string>* notes) {
  if (options.optimizer == "ceres") {
    notes->push_back("Ceres Levenberg-Marquardt from every start");
    return levenberg_marquardt_from_starts(memory, starts, options);
  }
  if (const std::optional<nlopt::algorithm> single = algorithm_by_name(options.optimizer)) {
    notes->push_back("NLopt " + options.optimizer + " from every start");
    return nlopt_from_starts(memory, box, starts, *single, options);
  }
  return global_search_and_refinement(memory, box, space, starts, options, notes);
}

// Keeps the best of each group of minima that are not distinct, sorted by cost.
std::vector<LocalMinimum> distinct_minima(std::vector<LocalMinimum> all, const UnknownBox& box,
                                          const std::vector<int>& compared, double fraction) {
  std::stable_sort(all.begin(), all.end(),
                   [](const LocalMinimum& a, const LocalMinimum& b) { return a.cost < b.cost; });
  std::vector<LocalMinimum> kept;
  for (const LocalMinimum& m : all) {
    const bool is_new = std::all_of(kept.begin(), kept.end(), [&](const LocalMinimum& k) {
      return distinct(m.values, k.values, box, compared, fraction);
    });
    if (is_new) kept.push_back(m);
  }
  return kept;
}

}  // namespace smacfit::fitting
