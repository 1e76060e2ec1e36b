#pragma once
/// \file
/// The survey grid of a region (AuF initialization, paper Fig. 2 g-h): the region's principal
/// axis by PCA of its cell coordinates (or, as an option, the axis of CGAL's minimum-area
/// enclosing rectangle), the covering rectangle in the region frame, a lattice of `spacing_m`
/// centred on it, the lattice points kept where the robot's centre may be, and boustrophedon
/// order: lanes along the principal axis, alternating direction.

#include <optional>
#include <vector>

#include "auf/core/types/coverage_path.hpp"
#include "auf/core/types/grid_layers.hpp"
#include "auf/robot/inflation/inflation.hpp"

namespace auf::robot {

enum class AxisMethod { kPca, kMinimumAreaRectangle, kAxisAligned };

struct GridLayoutParams {
  double spacing_m = 0.8;                 ///< The paper's survey grid.
  AxisMethod axis = AxisMethod::kPca;
  /// With PCA, regions whose principal variances differ by less than this factor (near squares)
  /// take the minimum-area rectangle's axis.
  double isotropy_ratio = 1.5;
  /// A lattice point in an obstacle or the inflated margin moves to the nearest free cell of its
  /// region within this distance (so narrow spots keep a point), else it is dropped.
  double snap_radius_m = 0.4;
  void Validate() const;
};

/// Lays out the survey grid of region `id`. Grid points are cells that are free in `free` and
/// labelled `id`. \throws EmptyCoverage if the region has no free cell.
RegionSurveyPlan LayOutRegionGrid(const RegionLabels& regions, std::int32_t id, const InflatedMap& free,
                                  const GridLayoutParams& params = {});

/// Every region of `regions` (ids 1..N in any order), regions without a free cell skipped.
std::vector<RegionSurveyPlan> LayOutGrids(const RegionLabels& regions, const InflatedMap& free,
                                          const GridLayoutParams& params = {});

}  // namespace auf::robot
