#pragma once
/// \file
/// Access-point placement as an installer would do it: ceiling mounts in corridors and open
/// areas (never inside walls or private offices), spread to minimise the largest distance
/// from any point of the floor to its nearest AP (greedy k-centre), with a small random offset.

#include <cstdint>

#include "auf/core/rng.hpp"
#include "auf/core/types/access_point.hpp"
#include "auf/core/types/floor_plan.hpp"
#include "auf/robot/world/floor_generator.hpp"

namespace auf::robot {

struct ApPlacementParams {
  double mount_height_m = 2.8;          ///< Ceiling mount height above the floor.
  double candidate_step_m = 1.0;        ///< Spacing of candidate mount points. Range [0.25, 5].
  double coverage_step_m = 2.0;         ///< Spacing of the free points to cover. Range [0.5, 5].
  double jitter_m = 0.4;                ///< Uniform offset along the corridor. Range [0, 2].
  std::string ssid = "auf-dept";        ///< Network name of every AP.
  std::uint32_t oui = 0xd494e8;         ///< Vendor prefix (Huawei, as in the AuF authors' data).
  /// Offset of the 5 GHz BSSID's last octet from the 2.4 GHz one (the authors' APs use +0x10).
  int bssid_5g_offset = 0x10;
  void Validate() const;
};

/// Places `count` dual-band APs on the plan; `floor_index` makes BSSIDs unique across floors.
/// \pre count >= 1. \throws PlanningError if the plan has no corridor or square to mount in.
ApTable PlaceAccessPoints(const FloorPlan& plan, int count, int floor_index,
                          const ApPlacementParams& params, Rng& rng);

/// A whole generated floor: plan, map and APs, from the scenario's floor spec.
Floor GenerateFloor(const FloorSpec& spec, int floor_index, Rng& rng,
                    const FloorGeneratorParams& generator = {},
                    const ApPlacementParams& placement = {});

}  // namespace auf::robot
