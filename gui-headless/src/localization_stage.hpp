#pragma once
// Private to the composition root: localizing test walks on fingerprint maps (paper §VI-D), for
// the pipeline's simulated walks and for the AuF authors' real test walks.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "auf/core/localization/fingerprint_localizer.hpp"
#include "auf/core/localization/particle_filter.hpp"
#include "auf/core/rng.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/core/types/fingerprint_map.hpp"
#include "auf/core/types/occupancy_grid.hpp"
#include "auf/robot/motion/test_walk.hpp"

namespace auf::gui {

/// One (database, algorithm): the estimate and the truth of every test scan, walks concatenated.
struct Localized {
  std::string database, algorithm;  ///< algorithm: knn, bayes, knn_pf, bayes_pf.
  std::vector<Point2d> estimate_m, truth_m;
  std::vector<double> errors_m;
  /// Per walk, with LocalizerParams::calibrate_walk_offset: the phone's offset the walk's scans
  /// were corrected by (DeviceOffsetDb against this database's map).
  std::vector<double> device_offset_db;
};

/// KNN and Bayes on each map, each alone and (with `filter`) refined by the particle filter
/// (walls may be null). The truth of a scan is its pose_in_map; the localizers never read it.
/// Without `filter` (test scans taken standing at reference points, in no walking order) only
/// knn and bayes are returned. With `odometry` the filter moves its particles by the walk's own
/// displacements between scans (a robot's logged poses, as its odometry would give them) instead
/// of the pedestrian model. With LocalizerParams::calibrate_walk_offset each walk's scans are
/// first corrected by the phone offset estimated from that walk against each map.
std::vector<Localized> LocalizeWalks(const OccupancyGrid* walls, const std::vector<robot::TestWalk>& walks,
                                     const std::vector<std::pair<std::string, const FingerprintMap*>>& maps,
                                     std::size_t ap_count, const localization::LocalizerParams& localizer,
                                     const localization::ParticleFilterParams& particle_filter, Rng rng,
                                     bool filter = true, bool odometry = false);

/// localization.FLOOR.DB.ALGO.{mean_m, median_m, p75_m, p80_m, p95_m, max_m} and the error
/// samples; with calibrated walks also localization.FLOOR.DB.device_offset_db (the walks' mean).
void RecordLocalization(RunWriter& writer, const std::string& floor, const Localized& localized);

/// {database, algorithm, truth_m, estimate_m} for the report's error map.
nlohmann::json ErrorMapJson(const Localized& localized);

}  // namespace auf::gui
