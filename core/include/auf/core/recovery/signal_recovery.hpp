#pragma once
/// \file
/// AuF's signal recovery, stages (a) to (d), on one survey's fingerprint database:
///  (a) lost-signal recovery (lost_recovery.hpp);
///  (b) abnormal-signal detection per (region, AP, band) (abnormal_detection.hpp) on the cells that
///      are not the weak fill;
///  (c) abnormal-signal recovery: with a previous database (maintenance), each scan is matched to
///      the nearest previous scan within match_radius_m and an abnormal cell takes the previous
///      value plus the (AP, band) day shift, the median of today - previous over matched normal
///      cells; otherwise (or unmatched) the final detection GP's prediction. Without a previous
///      database the abnormal scans' locations form the resurvey list (first survey, §V-B);
///  (d) the GP fingerprint map per (region, AP, band) at the map's grid points.
///
/// Rules (documented choices):
///  - The map's GP re-runs ML-II on the recovered cells, warm-started from stage (b)'s final
///    hyperparameters of the task, on blocks of map_max_fit_points cells: (b)'s hyperparameters
///    were fitted with the outliers in, so their noise is too large for the map (peer data, 1000
///    scans: map RMSE 0.73 / 0.93 dB against 0.81 / 0.99 reusing them). map_reoptimise = false
///    reuses them (one factorisation per task). The blocks are spatially compact: on the
///    simulated floors (static multipath decorrelating within 1 m) interleaved blocks, each at a
///    fraction of the density, made the maps 0.3-0.6 dB worse than one strided subsample of 300,
///    compact ones 0.3-0.4 dB better; on the peer's data both are equal.
///  - Each region's map fit also takes the cells within border_margin_m of its grid points, so
///    neighbouring regions' maps agree at their common border (0: the region's own cells only,
///    as the peer does). Those cells enter the posterior only: ML-II runs on the region's own
///    cells (all when fewer than min_map_readings), as stage (b) does. They are a fifth more
///    cells, so ML-II costs 1.7 times as much with them, and estimate the same three numbers
///    (peer data, 1000 scans: map RMSE 0.732 / 0.929 dB against 0.739 / 0.917 with them, map
///    time 0.35 -> 0.29 s).
///  - Tasks are independent; `threads` runs them in parallel with identical results.

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "auf/core/recovery/abnormal_detection.hpp"
#include "auf/core/recovery/lost_recovery.hpp"
#include "auf/core/types/access_point.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "auf/core/types/fingerprint_map.hpp"

namespace auf::recovery {

struct SignalRecoveryInput {
  FingerprintDatabase survey;                   ///< One location per scan.
  std::vector<int> region_of_location;
  ApTable aps;
  std::optional<FingerprintDatabase> previous;  ///< The previous, recovered database (maintenance).
  std::vector<Point2d> grid_m;                  ///< Map grid points...
  std::vector<int> region_of_grid;              ///< ...and their regions.
};

struct SignalRecoveryParams {
  LostRecoveryParams lost;
  AbnormalDetectionParams abnormal;
  double match_radius_m = 1.0;
  bool map_reoptimise = true;
  int map_max_fit_points = 100;  ///< With map_reoptimise: ML-II's likelihood blocks (gp::FitParams::max_fit_points).
  /// With map_reoptimise, for a map fit warm-started from (b)'s: ML-II's stopping rule
  /// (gp::FitParams::relative_tolerance; (b) and the cold fits keep theirs, 1e-4). The warm
  /// start lies near the optimum, and the map needs the hyperparameters to their statistical
  /// resolution only: 1e-3 of a task's log likelihood is some 0.7 nat at 250 readings, about one
  /// standard error of the hyperparameters. Peer data, one thread, stage (d) against 1e-4: 1000
  /// scans 102 -> 91 ms, maps 0.733 / 0.910 -> 0.734 / 0.905 dB (2.4 / 5 GHz); 300 scans (five
  /// seeds) within +-0.01 dB; 3000 scans 0.473 / 0.708 -> 0.474 / 0.709 dB. Default scenario
  /// (seed 1): AuF maps 3.270 -> 3.266 dB (3F), 2.935 -> 2.938 dB (6F); the authors' 3F_corridor
  /// walk, lost-recovered Bayes + PF, 3.41 / 6.98 -> 3.45 / 7.07 m mean / max. Applied to the cold
  /// fits as well it cost the baseline's 6F map 0.17 dB, which is why it is for warm starts only.
  double map_warm_relative_tolerance = 1e-3;
  double border_margin_m = 1.6;
  /// The map also fits the readings at the weak value (lost on both bands, or never recovered):
  /// off, they are left out (a lost reading says nothing of the signal there); on, they enter as
  /// -100 dBm, as a database without recovery holds them (the paper's no-sojourn database).
  bool map_weak_readings = false;
  /// With map_weak_readings: at most one weak reading per square of this side (the first in
  /// location order). "Not heard" is smooth in space, and where an AP is out of range every
  /// reading is weak: without thinning they multiplied the map's readings (3F ring corridor,
  /// 2 800 scans, map time 29 s -> 240 s). 0 = all.
  double map_weak_spacing_m = 1.6;
  int min_map_readings = 8;      ///< Fewer: the cells' mean and variance + 4 dB^2 (none: -100 dBm, 25 dB^2).
  /// A task with more readings than this (0 = never) computes its map's posterior in tiles:
  /// spatially compact groups of its grid points, ceil(readings / map_tile_readings) of them,
  /// each from the readings within max(border_margin_m, 3 l) of its points, under the task's
  /// hyperparameters and mean function, where that costs less than half the whole (n^3 / 3 + n^2 m
  /// for n readings and m grid points). The default scenario's 3F ring corridor is one region of
  /// 2 800 scans: map time per floor 70 s whole, 41 s at 800, 30 s at 400, maps equal to 0.001 dB.
  int map_tile_readings = 400;
  /// The map's variances by a single-precision triangular solve (gp::VariancePrecision); the
  /// means stay double. Peer data, 1000 scans, one thread: stage (d) 124 -> 102 ms; the written
  /// map (two decimals) differs from double's in one variance of 21 760, by 0.01 dB^2 (a
  /// rounding edge), and every quality figure is the same. Off: double throughout.
  bool map_variance_single = true;
  /// The mean function of (b)'s and (d)'s GPs for an AP whose position is known (the others keep
  /// the constant mean). kConstant: the readings' mean, as the paper and the peer (scikit-learn's
  /// normalize_y) have it. kLogDistance: a + b log10(d), the path loss. kMultiWall: that plus a
  /// loss per wall of `walls` between the AP and the reading (the log-distance mean without
  /// them). The GP then models only what the propagation model leaves; on the default scenario
  /// (`auf demo --recovery`, before its 2.4 GHz loss calibration) the multi-wall mean gave map
  /// RMSE 4.52 -> 4.00 dB (3F) and 3.68 -> 3.45 dB (6F), abnormal precision 0.37 -> 0.41 and
  /// 0.51 -> 0.56 at recall 0.58 -> 0.55 and 0.69 -> 0.61, the lost-recovered database's KNN
  /// error 1.87 -> 1.72 m and 1.82 -> 1.69 m (the log-distance mean alone: 4.18 / 3.53 dB, 1.77 /
  /// 1.73 m).
  gp::MeanFunction mean = gp::MeanFunction::kConstant;
  std::shared_ptr<const gp::WallCrossings> walls;  ///< The floor's walls, for kMultiWall.
  /// After (b): each lost reading recovered from the other band (and not flagged) takes (b)'s
  /// posterior mean there instead (AbnormalDetection::fitted_db), which weighs the band
  /// difference's estimate against what the same band's readings around it say. The SVR's value
  /// carries the heard band's fading and both bands' small-scale multipath, which no smooth
  /// band-difference model can remove (about 4 dB in the simulated world); the GP's neighbours
  /// share none of that. Off: the paper's recovery alone (and what the authors' recoverK.csv
  /// holds). The refined values replace the recovered ones in `after_lost` too. Measured, RMSE
  /// against the clean signal: peer data 2.97 -> 2.08 dB (300 scans, seed 1) and 2.52 -> 1.42 dB
  /// (1000 scans), flags unchanged, maps 0.01 dB better; default scenario (before its 2.4 GHz
  /// loss calibration) 4.52 -> 3.41 dB (3F) and 4.35 -> 3.23 dB (6F), maps within 0.02 dB,
  /// lost-recovered KNN within 0.02 m.
  bool refine_lost = false;
  /// (b) also tests the readings filled weak (lost on both bands, or recovered too weak): where
  /// its band's GP says a reading there would be heard (posterior mean above the band's floor by
  /// weak_in_range_z predictive deviations of a reading, where the readings support the GP:
  /// HeardQuery), "not heard" was a random loss, not the AP out of range, and the reading loses
  /// its weak value (provenance lost, no value; in after_lost too, as it is (a)'s both-lost rule
  /// it corrects): a -100 dBm among readings of -60 dBm pulls the map down around it. The floor
  /// is the band's sensitivity_quantile of the survey's heard readings (the simulated phones'
  /// sensitivity, -95 / -92 dBm, comes out at -94 / -90 dBm). Off: the paper's "both lost: -100
  /// dBm".
  bool weak_in_range = false;
  double weak_in_range_z = 1.96;
  double sensitivity_quantile = 0.01;
  int threads = 1;
  void Validate() const;
};

struct DetectionTask {
  int region = 0;
  int ap = 0;
  Band band = Band::k2G4;
  int readings = 0;
  AbnormalDetection detection;
  double seconds = 0;
};

struct DayShift {
  int ap = 0;
  Band band = Band::k2G4;
  double shift_db = 0;
  int pairs = 0;
};

struct StageTimes {
  double lost_s = 0, detect_s = 0, abnormal_recovery_s = 0, map_s = 0;  ///< Wall clock.
  double recovery_s() const { return lost_s + detect_s + abnormal_recovery_s; }
};

struct SignalRecoveryResult {
  FingerprintDatabase after_lost;              ///< After (a) (and refine_lost, weak_in_range).
  FingerprintDatabase recovered;               ///< After (c): the fingerprint database.
  LostRecoveryReport lost;
  std::size_t lost_refined = 0;                ///< Recovered lost readings refined by (b)'s GP.
  std::size_t weak_in_range = 0;               ///< Weak fills (b) found in range (weak_in_range).
  std::array<double, 2> heard_floor_dbm{};     ///< Per band, with weak_in_range (NaN: no readings).
  std::vector<DetectionTask> detection;
  std::vector<DayShift> shifts;                ///< With a previous database.
  std::vector<std::size_t> resurvey_locations; ///< Without one: locations with an abnormal cell.
  FingerprintMap map;
  StageTimes times;
};

/// Stage (d) alone: the GP map of a fingerprint database (after a resurvey merged into it, or of
/// the baseline survey's database). Each task's ML-II starts from the hyperparameters of the
/// same (region, AP, band) in `warm_start` when there are some (stage (b)'s), else from the
/// data with the fit's restarts. \throws InputError when the layout disagrees with `db`.
FingerprintMap FitFingerprintMap(const FingerprintDatabase& db, const std::vector<int>& region_of_location,
                                 const ApTable& aps, const std::vector<Point2d>& grid_m, const std::vector<int>& region_of_grid,
                                 const SignalRecoveryParams& params, const std::vector<DetectionTask>& warm_start = {});

/// Abnormal recovery of a first survey (§V-B), once the robot has re-surveyed the resurvey list
/// with sojourn: `stops` holds one location per stop (DatabaseFromStops) and
/// `location_of_stop[k]` the index into `recovered` that stop k re-surveyed. Each reading there
/// still holding the GP's prediction (predicted-by-gp) takes the stop's value, provenance
/// resurveyed; one not heard at the stop keeps the prediction and is counted.
struct ResurveyMerge {
  std::size_t replaced = 0, not_heard = 0;
};
ResurveyMerge MergeResurvey(FingerprintDatabase& recovered, const FingerprintDatabase& stops,
                            const std::vector<std::size_t>& location_of_stop);

/// Runs stages (a)-(d). \throws InputError when the input's parts disagree in size,
/// ConfigError for bad params.
SignalRecoveryResult RecoverSignals(const SignalRecoveryInput& input, const SignalRecoveryParams& params);

}  // namespace auf::recovery
