#pragma once
/// \file
/// The MAORIS free-space image (Mielle et al. 2018, the first step of AuF's segmentation, paper
/// Fig. 2c): each free pixel gets the radius of the largest inscribed circle that covers it.
///
/// The naive construction paints a disc for every pixel: O(pixels * r^2). Here a pixel's value
/// is the largest r such that it lies within r of a centre whose clearance is at least r (that
/// centre's disc covers it, and no larger disc does). Only the centres whose disc no neighbour's
/// disc holds are painted (a neighbour one cell away holds it when its radius is a cell larger:
/// what is left lies about the medial axis, some 1-3 % of the cells), largest discs first, and a
/// disc's row spans skip the cells painted already (per row, a union-find of the next cell
/// without a value), so each cell is written once and a disc costs its rows, not its area. The
/// result equals the naive painting exactly (tested). office_g (4.7 Mpx): 0.3 s, against 1.6 s
/// with the distance transform per radius that came before (see the segmentation benchmark).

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
