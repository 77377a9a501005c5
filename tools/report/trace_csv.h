// `--trace OUT.csv`: the time history of a run, one row per step, for plotting. An articulated
// vehicle's columns are followed by its trailer's (`<id>.trailer.*`).
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "core/simulate.h"

namespace smacfit {

// Collects rows in memory; the caller writes text() to the file only when the run succeeded,
// so a failed run leaves no partial output. The rows stop at kMaxTraceBytes (many vehicles over
// a long run at a small step): the trace is then incomplete, and must not be written.
class TraceCsv : public StepObserver {
 public:
  static constexpr std::size_t kMaxTraceBytes = std::size_t{256} << 20;  // 256 MiB

  explicit TraceCsv(const Scenario& scenario);
  void record(const StepRecord& step) override;
  std::string text() const { return out_.str(); }
  bool overflowed() const { return overflowed_; }
  long rows() const { return rows_; }

 private:
  void write_collision(const StepRecord& step, std::size_t body);
  void write_wheel(const WheelState& wheel);
  std::ostringstream out_;
  std::vector<bool> weight_transfer_;  // per vehicle: its tire loads are written
  bool overflowed_ = false;
  long rows_ = 0;
};

}  // namespace smacfit
