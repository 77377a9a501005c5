// Stages 1 to 3 of the fit (fit/fit.md, "The search"): the start points, the derivative-free
// searches from them with NLopt on the starts' threads, and the distinct minima they end in.
// Internal to fit/.
#pragma once

#include <string>
#include <vector>

#include "fit/cost_memory.h"

namespace smacfit::fitting {

// The unknowns a search moves (`free`, indices into the parameter set); the others stay at
// their values in `base` (SI).
struct Subspace {
  std::vector<int> free;
  std::vector<double> base;
  std::vector<double> full(const UnknownBox& box, const std::vector<double>& z) const {
    std::vector<double> unit = box.to_unit(base);
    for (std::size_t k = 0; k < free.size(); ++k) unit[free[k]] = z[k];
    return box.from_unit(unit);
  }
  std::vector<double> reduced(const UnknownBox& box, const std::vector<double>& x) const {
    const std::vector<double> unit = box.to_unit(x);
    std::vector<double> z(free.size());
    for (std::size_t k = 0; k < free.size(); ++k) z[k] = std::clamp(unit[free[k]], 0.0, 1.0);
    return z;
  }
};

inline Subspace whole_space(const std::vector<double>& x) {
  Subspace space;
  space.base = x;
  for (std::size_t i = 0; i < x.size(); ++i) space.free.push_back(static_cast<int>(i));
  return space;
}

// The subspace of the global stage: the unknowns without a prior; those with one (the nuisance
// parameters, a configuration known to within its prior) stay where each start puts them there
// (their prior means; start_points draws the collision's regime in every second quasi-random
// start), and are fitted from the refinement on. Its base is the search's nominal point: the case's
// start values with every unknown with a prior at its prior mean. All unknowns where every one has
// a prior.
Subspace event_subspace(const ParameterSet& set);

// Stage 1, the start points: the seeds, the case's own values (`space.base`), then
// FitOptions::starts quasi-random points over the unknowns of `space`, every second of them with
// the unknowns that decide the collision's regime (UnknownKindInfo::decides_regime) drawn from
// their priors.
std::vector<LocalMinimum> start_points(const ParameterSet& set, const UnknownBox& box,
                                       const Subspace& space, const FitOptions& options);

// Simulates every start point once, on the threads; true when the simulation failed at all of
// them (vehicles overlapping at the start, say): the searches would spend their whole budget on
// failures.
bool every_start_fails(CostMemory* memory, const std::vector<LocalMinimum>& starts, int threads);

// Stages 2 and 3: the minima the searches from `starts` end in, in start order, then those of
// the refined basins (optimizer auto), or Levenberg-Marquardt (ceres) or one NLopt algorithm
// alone from every start. `notes` receives what was done.
std::vector<LocalMinimum> search_from_starts(CostMemory* memory, const UnknownBox& box,
                                             const Subspace& space,
                                             const std::vector<LocalMinimum>& starts,
                                             const FitOptions& options,
                                             std::vector<std::string>* notes);

// Keeps the best of each group of minima that are not distinct, sorted by cost. Two minima are
// distinct when some compared unknown differs by more than `fraction` of its range. Compared are
// the unknowns the global stage searches (`compared`, the indices of Subspace::free): two minima
// that differ only in their nuisance parameters are one solution, refined and not.
std::vector<LocalMinimum> distinct_minima(std::vector<LocalMinimum> all, const UnknownBox& box,
                                          const std::vector<int>& compared, double fraction);

}  // namespace smacfit::fitting
