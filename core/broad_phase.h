// The broad phase of the engine's pair checks: which pairs of bodies are near enough for the
// narrow checks (outline_gap, collide, the approach test of the step choice) to be needed.
//
// Each body is enclosed in an axis-aligned box in earth axes (body_box: so that a pair whose
// boxes are apart is neither touching nor approaching within a step); the pairs whose boxes
// overlap are found by sort and sweep: the boxes sorted by their lower edge
// along one axis, each compared only with those that start before it ends. Over a run the order
// changes little from one step to the next, so the insertion sort that restores it is about
// linear, and so is the whole search for bodies spread over the road: the pair work of a step
// grows with the number of bodies and the pairs that are really near, not with all the pairs.
#pragma once

#include <utility>
#include <vector>

#include "core/scenario.h"

namespace smacfit {

// An axis-aligned box in earth axes (m), lo <= hi on both axes.
struct Box {
  double x_lo = 0;
  double x_hi = 0;
  double y_lo = 0;
  double y_hi = 0;
};

// The box of a body whose undeformed outline lies within `radius` of its CG (the radius of the
// rectangle's corners), moving at `velocity` and `yaw_rate`: its CG +- sqrt(2) (R + m), with
// m = (|v| + |r| R) horizon the most its outline can move towards another's in `horizon`.
//
// What it guarantees: the engine's pair checks (contact.cpp, simulate.cpp) judge contact and
// approach by outline_gap, the largest separation of the two rectangles along the axes of either.
// Along any unit axis a rectangle reaches at most R from its CG, so along each of a's two axes n
// the separation is at least |d . n| - R_a - R_b (d the CG-to-CG vector), and one of the two axes
// makes |d . n| >= |d| / sqrt(2). The closing speed the step choice bounds the approach with is
// at most (|v_a| + |r_a| R_a) + (|v_b| + |r_b| R_b) (triangle inequality). So two boxes apart
// (CGs more than sqrt(2) (R_a + m_a + R_b + m_b) apart along earth X or Y) have outline_gap >
// m_a + m_b: more than 0 and than the closing speed times the horizon. The box is widened by
// 1e-9 of the magnitudes involved, far beyond the round-off of these sums and of outline_gap
// (1e-16 of them), so that this holds for the numbers as computed, not only for exact ones.
Box body_box(const Vec2& position, const Vec2& velocity, double yaw_rate, double radius,
             double horizon);

// The boxes overlap or touch (closed intervals on both axes). Written so that a NaN makes two
// boxes overlap: a box that cannot be placed is never taken as far from anything.
inline bool boxes_overlap(const Box& a, const Box& b) {
  return !(a.x_lo > b.x_hi || b.x_lo > a.x_hi || a.y_lo > b.y_hi || b.y_lo > a.y_hi);
}

class SweepAndPrune {
 public:
  // Sizes the buffers for `bodies` boxes, so that find_pairs does not allocate.
  void reserve(int bodies);

  // Replaces `pairs` with every pair (i, j), i < j, of boxes that overlap (boxes_overlap), in no
  // particular order: exactly the pairs the test of every pair would find. When a coordinate is
  // not a finite number every pair is listed. Allocates only when `pairs` has less capacity
  // than the pairs found.
  void find_pairs(const std::vector<Box>& boxes, std::vector<std::pair<int, int>>* pairs);

 private:
  // The boxes by their lower edge along the sweep axis, as sorted by the last call.
  std::vector<int> order_;
};

}  // namespace smacfit
