#pragma once
/// \file
/// The MAORIS free-space image (Mielle et al. 2018, the first step of AuF's segmentation, paper
/// Fig. 2c): each free pixel gets the radius of the largest inscribed circle that covers it.
///
/// The naive construction paints a disc for every pixel: O(pixels * r^2). Here a pixel's value
/// is the largest r such that it lies within r of a centre whose clearance is at least r (that
/// centre's disc covers it, and no larger disc does); radii are processed from the largest down
/// with exact distance transforms. Each level only visits the blocks that still have cells
/// without a value and a large-enough centre within reach (mostly room corners and passages),
/// so the cost is far below O(pixels * levels) on real maps (see the segmentation benchmark).

#include <vector>

#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf::robot {

struct FreeSpaceParams {
  double level_step_m = 0.05;  ///< Radius quantisation; the map resolution is a natural choice.
  void Validate() const;
};

/// Free-space image of a map: metres per cell, 0 outside free space. Values are multiples of
/// level_step_m (rounded down). \throws ConfigError on bad params.
ScalarField ComputeFreeSpaceImage(const OccupancyGrid& map, const FreeSpaceParams& params = {});

}  // namespace auf::robot
