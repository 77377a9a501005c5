#include "core/broad_phase.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smacfit {

Box body_box(const Vec2& position, const Vec2& velocity, double yaw_rate, double radius,
             double horizon) {
  const double margin = (velocity.norm() + std::abs(yaw_rate) * radius) * horizon;
  const double reach = std::sqrt(2.0) * (radius + margin);
  const double x = position.x();
  const double y = position.y();
  const double half = reach + 1e-9 * (1.0 + std::abs(x) + std::abs(y) + reach);
  return {x - half, x + half, y - half, y + half};
}

void SweepAndPrune::reserve(int bodies) { order_.reserve(static_cast<std::size_t>(bodies)); }

void SweepAndPrune::find_pairs(const std::vector<Box>& boxes,
                               std::vector<std::pair<int, int>>* pairs) {
  pairs->clear();
  const int n = static_cast<int>(boxes.size());
  // The sort needs numbers it can order; a NaN or an infinity gets the test of every pair.
  bool finite = true;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  double x_min = kInfinity, x_max = -kInfinity, y_min = kInfinity, y_max = -kInfinity;
  for (const Box& box : boxes) {
    finite = finite && std::isfinite(box.x_lo) && std::isfinite(box.x_hi) &&
             std::isfinite(box.y_lo) && std::isfinite(box.y_hi);
    const double x = 0.5 * (box.x_lo + box.x_hi);
    const double y = 0.5 * (box.y_lo + box.y_hi);
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
  }
  if (!finite) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) pairs->emplace_back(i, j);
    }
    return;
  }
  // Sweep along the axis the bodies are spread the more along (vehicles in a row along a road
  // would all overlap across it); the other axis is then one comparison per pair swept.
  const bool along_x = x_max - x_min >= y_max - y_min;
  const auto lo = [&](int i) { return along_x ? boxes[i].x_lo : boxes[i].y_lo; };
  const auto hi = [&](int i) { return along_x ? boxes[i].x_hi : boxes[i].y_hi; };
  if (static_cast<int>(order_.size()) != n) {
    order_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order_[i] = i;
  }
  // Insertion sort: linear when the order of the last call still (nearly) holds.
  for (int k = 1; k < n; ++k) {
    const int body = order_[k];
    const double key = lo(body);
    int m = k;
    for (; m > 0 && lo(order_[m - 1]) > key; --m) order_[m] = order_[m - 1];
    order_[m] = body;
  }
  // Every box that starts before box a ends, in the sweep order, overlaps it along the axis; the
  // first that starts after it ends, and all the later ones, do not.
  for (int k = 0; k < n; ++k) {
    const int a = order_[k];
    const double end = hi(a);
    for (int m = k + 1; m < n && lo(order_[m]) <= end; ++m) {
      const int b = order_[m];
      if (!boxes_overlap(boxes[a], boxes[b])) continue;
      pairs->emplace_back(std::min(a, b), std::max(a, b));
    }
  }
}

}  // namespace smacfit
