#pragma once
/// \file
/// The pipeline's signal-recovery stage on a generated floor (paper §IV-C, §V-B, Figs. 9-10):
/// the AuF survey of the floor's corridors and squares without sojourn on day 0, stages (a)-(d),
/// the resurvey of the abnormal points with sojourn merged into the database, the baseline survey
/// (a sojourn at every grid point) and its map, and the maintenance surveys of the later days,
/// each recovering from the previous day's database; all scored against the radio world.

#include <vector>

#include "auf/core/localization/fingerprint_localizer.hpp"
#include "auf/core/localization/particle_filter.hpp"
#include "auf/core/rng.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/core/types/grid_layers.hpp"
#include "auf/robot/inflation/inflation.hpp"
#include "auf/robot/motion/test_walk.hpp"
#include "auf/core/types/floor_plan.hpp"

namespace auf::gui {

struct RecoveryStageParams {
  /// The maintenance re-surveys after day 0 (the paper re-surveys every 3 days), in order.
  std::vector<int> maintenance_days = {3, 6, 9, 12};
  bool baseline = true;  ///< Also the baseline survey of the same area and its map.
  int threads = 2;       ///< Recovery and map tasks in parallel (identical results).
  bool localize = true;  ///< Test walks localized on each database's map (day 0).
  robot::TestWalkParams walks;
  /// The test walks' phone is another model than the survey's (TestWalkParams::phone_gain_db):
  /// each walk's offset is estimated from the walk against each map and taken off its readings.
  localization::LocalizerParams localizer = [] {
    localization::LocalizerParams p;
    p.calibrate_walk_offset = true;
    return p;
  }();
  localization::ParticleFilterParams particle_filter;
};

/// Runs the stage on floor `name`: metrics recovery.NAME.*, gpmap.NAME.*, survey.NAME.resurvey.*,
/// compute.NAME.{recovery_s, gpmap_s}; the surveys and fingerprint databases into run.sqlite
/// (raw, lost_recovered, abnormal_recovered, auf, baseline, auf-dayD); the maps of the AP and
/// band with the most abnormal readings into floors/NAME_recovery_maps.json for the figures.
void RecoverFloor(RunWriter& writer, const std::string& name, const Floor& floor, const robot::InflatedMap& inflated,
                  const RegionLabels& regions, const RecoveryStageParams& params, Rng rng);

}  // namespace auf::gui
