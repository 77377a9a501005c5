#include "fit/cost_memory.h"

#include <bit>
#include <sstream>

namespace smacfit::fitting {

bool RunGuard::stops(long requests) {
  if (stopped_.load()) return true;
  std::string reason;
  if (cancel_ != nullptr && cancel_->load()) {
    reason = "the run was interrupted";
  } else if (max_evaluations_ > 0 && requests > max_evaluations_) {
    reason = "the run reached its limit of " + std::to_string(max_evaluations_) +
             " evaluations (fit.max_evaluations)";
  } else if (max_wall_seconds_ > 0 && elapsed_seconds() > max_wall_seconds_) {
    std::ostringstream text;
    text << "the run reached its limit of " << max_wall_seconds_ << " s of wall-clock time ("
         << wall_source_ << ")";
    reason = text.str();
  }
  if (reason.empty()) return false;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!stopped_.load()) {
    reason_ = std::move(reason);
    stopped_.store(true);
  }
  return true;
}

std::shared_ptr<const CostMemory::Point> CostMemory::evaluate(const std::vector<double>& x) {
  // Once a guard has stopped the run, nothing more is counted: the run's evaluations stay at
  // the figure that stopped it.
  const bool counted = guard_ == nullptr || !guard_->stopped();
  if (counted) ++requests_;
  // Keyed by the bit patterns: -0.0 and 0.0 are different inputs to the simulation.
  std::vector<std::uint64_t> key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) key[i] = std::bit_cast<std::uint64_t>(x[i]);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto found = points_.find(key);
    if (found != points_.end()) return found->second;
  }
  // A point the guards stop is answered as a failed simulation, neither remembered nor counted:
  // the searches then run out their budgets at once.
  if (guard_ != nullptr && guard_->stops(requests_)) {
    if (counted) --requests_;
    return stopped_;
  }
  const Evaluation e = model_.evaluate(x);
  auto point = std::make_shared<Point>();
  point->ok = e.ok;
  if (e.ok) {
    point->cost = e.cost;
    point->residuals = e.residuals;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  // Two threads may have simulated the same point at once: both got the same bits.
  return points_.emplace(std::move(key), std::move(point)).first->second;
}

}  // namespace smacfit::fitting
