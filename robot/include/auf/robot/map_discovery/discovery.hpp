#pragma once
/// \file
/// Autonomous map discovery (AuF initialization, before inflation and segmentation): the robot
/// explores an unknown floor by frontier exploration (Yamauchi 1997), builds a log-odds occupancy
/// grid from its laser scans, and corrects its odometry by scan-to-map matching: point to line
/// against the mapped wall segments (scan_matcher.hpp), or PCL's ICP for comparison.
///
/// Frontier exploration rather than spanning-tree coverage (Gabriely and Rimon 2001): STC sweeps
/// every tool-sized cell, which a 30 m laser does not need; frontiers end the exploration as soon
/// as every reachable free cell has been seen, with a path a fraction of the coverage path's.
///
/// The grid has the ground truth's extent and resolution (the floor's bounding box is assumed
/// known); the robot knows only its start pose.

#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/types/floor_plan.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/occupancy_grid.hpp"
#include "auf/robot/map_discovery/laser.hpp"
#include "auf/robot/map_discovery/scan_matcher.hpp"

namespace auf::robot {

/// How scans correct the odometry.
enum class ScanMatcher {
  kWallSegments,   ///< Point-to-line Gauss-Newton against the mapped wall segments, with an odometry prior (default).
  kPclIcp,         ///< PCL point-to-point ICP against wall surface points (drifts on long floors, kept to compare).
  kNone,           ///< Odometry only.
};

struct DiscoveryParams {
  LaserParams laser;
  OdometryParams odometry;
  double speed_mps = 0.5;               ///< Cruise speed (the survey speed of the paper).
  double turn_rate_radps = 0.8;         ///< Turning in place and steering limit.
  double control_period_s = 0.1;        ///< Motion, odometry and control step.
  double scan_every_m = 0.4;            ///< A scan is mapped after this much travel...
  double scan_every_rad = 0.4;          ///< ...or this much turning.
  int mapping_beam_stride = 2;          ///< Every n-th beam updates the grid.
  double log_odds_hit = 1.5;            ///< Added at a beam end cell (one hit marks a wall).
  double log_odds_miss = -0.6;          ///< Added along a beam (two misses mark free).
  double log_odds_limit = 6.0;          ///< Clamp of the log odds.
  double robot_radius_m = 0.25;         ///< Pioneer 3-DX.
  double clearance_margin_m = 0.15;     ///< Planning keeps this much more from mapped obstacles.
  double planning_cell_m = 0.2;         ///< Cell of the exploration planner's grid.
  double min_frontier_m = 0.6;          ///< Frontiers shorter than this are ignored.
  /// A frontier that stays open after the robot came this close (a laser shadow, a speckle of
  /// cells no beam happened to cross) is no goal any more, so that exploration ends. Over three
  /// seeds per default floor, 2 m against 1 m: walls right 62 / 80 % against 42 / 66 % (3F / 6F),
  /// free cells 95.2 / 97.3 % against 95.7 / 97.4 %, paths 1.4-2.7 km against 1.6-5 km (before
  /// abandon_frontier_after_failures, which then made every run end complete).
  double frontier_visited_radius_m = 2.0;
  double replan_every_m = 2.0;          ///< Replanning interval while following a path.
  double max_time_s = 4 * 3600.0;       ///< Exploration gives up after this long.
  int max_consecutive_failures = 20;    ///< Blocked paths in a row (bumper or no progress) that end it.
  int abandon_frontier_after_failures = 3;  ///< Blocked paths in a row after which their frontier is given up.
  ScanMatcher matcher = ScanMatcher::kWallSegments;
  ScanMatchParams matching;             ///< For kWallSegments.
  /// The match gate (ScanMatchParams::max_correction_*) widens by this per metre travelled since
  /// the last accepted match, as the odometry drifts; without it one rejection leads to the next.
  double gate_growth_m_per_m = 0.05;
  double gate_growth_rad_per_m = 0.02;
  /// Odometry calibration: the robot learns how long its odometry reads (the P3-DX model's 1 %
  /// scale error is the drift a bare corridor cannot correct, as its walls pin the position
  /// across it but not along it). A sample is a straight stretch (chord >= 98 % of the odometry's
  /// path) of at least calibration_min_stretch_m between two matches that pin the position in
  /// every direction (ScanMatch::points_weakest >= calibration_min_points), ending where the
  /// laser had looked before the stretch began (so the walls that pin its end were placed by the
  /// laser's ranges, not by the stretch's own odometry, which would tell nothing):
  /// scale = (map length + prior) / (odometry length + prior), the prior calibration_prior_m of
  /// stretch at scale 1. The estimate then moves by the odometry's translation times the scale
  /// (kWallSegments). Default floors, seeds 1-10: learned 0.984-0.999 (truth 1 / 1.01) from
  /// 21-42 stretches per run. Seeds 1-6 each: walls right 0.45 -> 0.70 (3F) and 0.63 -> 0.64
  /// (6F), and on the 3F runs without a slide the mean pose error fell to 0.03-0.12 m
  /// (0.11-0.15 m without).
  bool calibrate_odometry = true;
  double calibration_min_stretch_m = 3.0;
  double calibration_min_points = 40.0;
  double calibration_prior_m = 20.0;
  // For kPclIcp:
  double icp_max_correspondence_m = 0.5;
  int icp_iterations = 25;
  /// ICP corrections beyond these are rejected as false matches. (Tighter bounds, 0.15 m and
  /// 0.06 rad, made the default floors drift more: ICP then cannot catch up with odometry.)
  double icp_max_shift_m = 0.5;
  double icp_max_turn_rad = 0.2;
  double icp_target_radius_m = 30.0;    ///< Map points within this of the robot (laser range) are matched.
  void Validate() const;
};

/// How a discovered map agrees with the ground truth: free cells of the truth seen as free, and
/// wall cells (truth obstacles next to free space, the surfaces a laser can see) seen as
/// occupied within one cell.
struct MapAgreement {
  double free_cell_accuracy = 0;
  double wall_cell_accuracy = 0;
  std::size_t free_cells = 0, wall_cells = 0;
};
MapAgreement CompareMaps(const OccupancyGrid& discovered, const OccupancyGrid& truth);

struct DiscoveryResult {
  OccupancyGrid map;                    ///< Trinary, the truth's geometry.
  std::vector<TimedPose> true_path;     ///< At every mapped scan.
  std::vector<TimedPose> estimated_path;
  std::vector<TimedPose> odometry_path;
  double time_s = 0;
  double path_length_m = 0;
  int scans_mapped = 0;
  int matches_accepted = 0;            ///< Scans whose match corrected the pose.
  bool complete = false;                ///< No reachable frontier left (else: max_time_s hit).
  MapAgreement agreement;
  double pose_error_mean_m = 0;         ///< Estimated vs true position at mapped scans.
  double pose_error_max_m = 0;
  double odometry_error_final_m = 0;    ///< Odometry alone, at the end.
  double odometry_scale = 1;            ///< Learned odometry translation scale (DiscoveryParams::calibrate_odometry).
  int calibration_stretches = 0;        ///< Stretches it was learned from.
  /// Mean position correction of the accepted matches (kWallSegments): how far the odometry's
  /// prediction was off, scan to scan.
  double match_correction_mean_m = 0;
};

/// Where the default floors' exploration starts: the centre of the plan's first corridor or
/// square (the lobby a robot is put down in), else the plan's centre.
Point2d ExplorationStart(const FloorPlan& plan);

/// Explores `truth` from `start` (which must be free). \throws ConfigError on bad params,
/// RegionUnreachable if the start is not free.
DiscoveryResult DiscoverMap(const OccupancyGrid& truth, const Pose2d& start, const DiscoveryParams& params, Rng& rng);

}  // namespace auf::robot
