#pragma once
// Private to the composition root: the recovery, GP-map and localization stages on an imported
// real survey (`auf import ...`), as on a simulated floor but without a truth to score against
// and without a robot to re-survey: abnormal readings keep the GP's prediction.

#include <string>
#include <vector>

#include "auf/core/io/scan_logs.hpp"
#include "auf/core/localization/fingerprint_localizer.hpp"
#include "auf/core/localization/particle_filter.hpp"
#include "auf/core/recovery/signal_recovery.hpp"
#include "auf/core/rng.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf::gui {

/// One floor of an import: its survey (cleaned and paired) and the test sets to localize.
struct ImportedFloor {
  struct TestSet {
    std::string label;         ///< Names the metrics' floor key when there are several.
    std::vector<Scan> scans;   ///< On the survey's AP table; pose_in_map is the truth.
  };
  std::string name;
  ScanLog survey;
  std::vector<TestSet> tests;
  /// The test scans follow walks in time (the particle filter applies), rather than standing at
  /// reference points in no particular order.
  bool tests_are_walks = false;
  OccupancyGrid map;           ///< May be empty; its walls then constrain the filter.
  /// With a map: the survey plan's grid points and their regions (the MAORIS segmentation and
  /// the 0.8 m PCA grid, as on a simulated floor); each survey location then takes the region of
  /// its nearest grid point. Empty: tiles and a grid near the locations (RealDataStageParams).
  std::vector<Point2d> plan_grid_m;
  std::vector<int> plan_region_of_grid;
};

struct RealDataStageParams {
  double grid_spacing_m = 0.8;   ///< The paper's fingerprint grid.
  /// Grid points within this distance of a survey location (without a map the surveyed area
  /// is all that is known; with one, points must also be free).
  double grid_reach_m = 1.6;
  /// The survey area is cut into square tiles of this side as the GP regions (a real log comes
  /// without the robot's segmentation); it bounds each GP's size, as the paper's regions do.
  double region_size_m = 30.0;
  /// Radios heard in fewer survey scans than this are left out of recovery and the maps (counted
  /// as "rare_radio"): a handful of readings gives no GP, and they cost memory per grid point.
  std::size_t min_radio_scans = 5;
  /// A survey wider than this is refused as a coordinate error (a building, not a city).
  double max_extent_m = 3000.0;
  /// The particle filter follows each test walk's own displacements between scans (its logged
  /// poses, as the robot's odometry gives them) instead of the pedestrian model.
  bool pf_odometry = false;
  bool weak_in_range = false;  ///< SignalRecoveryParams::weak_in_range.
  int threads = 2;
  localization::LocalizerParams localizer;
  localization::ParticleFilterParams particle_filter;
};

/// Leaves out the radios heard in fewer than `min_scans` survey scans (params.min_radio_scans),
/// from the survey's AP table and every test set, counted as "rare_radio.radios".
void PruneRareRadios(ImportedFloor* floor, std::size_t min_scans, ImportDiagnostics* diagnostics);

/// Runs the stages on one imported floor (pruned): databases raw, lost_recovered and
/// abnormal_recovered with their GP maps into run.sqlite; metrics recovery.F.*, gpmap.F.*,
/// localization.K.D.A.* (K = F, or F-LABEL with several test sets), compute.F.*.
/// \throws InputError when the floor has no radio left.
void RecoverImportedFloor(RunWriter& writer, ImportedFloor floor, const RealDataStageParams& params, Rng rng);

}  // namespace auf::gui
