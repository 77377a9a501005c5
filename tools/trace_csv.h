// `--trace OUT.csv`: the time history of a run, one row per step, for plotting. An articulated
// vehicle's columns are followed by its trailer's (`<id>.trailer.*`).
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "core/simulate.h"

namespace smacfit {

// Collects rows in memory; the caller writes text() to the file only when the run succeeded,
// so a failed run leaves no partial output.
class TraceCsv : public StepObserver {
 public:
  explicit TraceCsv(const Scenario& scenario);
  void record(const StepRecord& step) override;
  std::string text() const { return out_.str(); }

 private:
  void write_collision(const StepRecord& step, std::size_t body);
  void write_wheel(const WheelState& wheel);
  std::ostringstream out_;
  std::vector<bool> weight_transfer_;  // per vehicle: its tire loads are written
};

}  // namespace smacfit
