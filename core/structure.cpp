#include "core/structure.h"

#include "core/stiffness.h"

namespace smacfit {

// Crush depth (m) at which each side's Kv is matched to CRASH3 A, B: the mean measured crush of
// that side when the case's evidence has a profile of it (the crush the simulation must
// reproduce), else kDefaultMatchingDepth.
std::array<double, 4> matching_depths(const Scenario& scenario, int vehicle) {
  std::array<double, 4> depth_sum{};
  std::array<int, 4> items{};
  for (const CrushEvidence& crush : scenario.evidence.crush) {
    if (crush.vehicle != vehicle || crush.depths.size() < 2) continue;
    depth_sum[static_cast<int>(crush.side)] += average_crush(crush.depths);
    ++items[static_cast<int>(crush.side)];
  }
  std::array<double, 4> depths{};
  for (int side = 0; side < 4; ++side) {
    depths[side] = items[side] > 0 && depth_sum[side] > 0.01 ? depth_sum[side] / items[side]
                                                             : kDefaultMatchingDepth;
  }
  return depths;
}

void resolve_matching_depths(Scenario* scenario) {
  for (std::size_t i = 0; i < scenario->vehicles.size(); ++i) {
    std::optional<Structure>& structure = scenario->vehicles[i].structure;
    if (!structure) continue;
    const std::array<double, 4> depths = matching_depths(*scenario, static_cast<int>(i));
    for (int side = 0; side < 4; ++side) {
      if (!structure->matching_depth[side]) structure->matching_depth[side] = depths[side];
    }
  }
}

// The periphery of a body, and warnings on how the stiffness of each side was obtained.
Periphery prepare_periphery(const Vehicle& vehicle, int body, double vector_spacing,
                            Warnings* warnings) {
  std::array<double, 4> depths;
  depths.fill(kDefaultMatchingDepth);
  if (vehicle.structure) {
    for (int side = 0; side < 4; ++side) {
      depths[side] = vehicle.structure->matching_depth[side].value_or(kDefaultMatchingDepth);
    }
  }
  Periphery periphery = make_periphery(vehicle, vector_spacing, depths);
  if (!vehicle.structure) return periphery;
  const Structure& structure = *vehicle.structure;
  for (int side = 0; side < 4; ++side) {
    if (structure.kv[side]) continue;
    Warning warning;
    warning.body = body;
    warning.side = side;
    warning.stiffness = periphery.kv[side];
    if (structure.crash3[side]) {
      warning.kind = WarningKind::StiffnessFromCrash3;
      warning.crush_depth = depths[side];
    } else {
      warning.kind = WarningKind::StiffnessFromMean;
    }
    warnings->add(warning);
  }
  return periphery;
}

}  // namespace smacfit
