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
#include "auf/robot/map_discovery/pose_graph.hpp"
#include "auf/robot/map_discovery/scan_matcher.hpp"
#include "auf/robot/map_discovery/wall_lines.hpp"

namespace auf::robot {

/// How scans correct the odometry.
enum class ScanMatcher {
  kWallSegments,   ///< Point-to-line Gauss-Newton against the mapped wall segments, with an odometry prior (default).
  kPclIcp,         ///< PCL point-to-point ICP against wall surface points (drifts on long floors, kept to compare).
  kNone,           ///< Odometry only.
};

/// Pose-graph SLAM over the exploration's scans, after it ends (kWallSegments only). Every mapped
/// scan is a node. Consecutive scans are joined by their odometry (the motion model's covariance,
/// the learned scale). Each online scan-to-map match becomes edges from the scans that drew the
/// walls it matched (ScanMatch::sources), with the information of the end points on each one's
/// walls: firm across a corridor and in heading, weak along it; each edge's value is measured
/// again by matching the scan against that source's walls alone (rematch_online_edges), so that
/// the edges carry what the laser says and not the online map's distortion. The graph is built
/// scan by scan: every few scans the newest looks for a loop closure, a match against the neighbourhood of a
/// scan mapped at least min_travel_m of driving earlier within search_radius_m of the graph's
/// estimate, accepted only when the walls pin it in every direction; closures the graph disagrees
/// with are solved in soon after, so that later candidates are searched around corrected poses.
/// Closures the final solution still contradicts are dropped, and the optimised poses map every
/// scan once more.
///
/// Online scan-to-map matching pulls a robot that returns to a part of the map drawn while it was
/// off into that part's frame, and nothing undoes it later; the graph weighs each such return
/// against the odometry and every other closure. Default floors, exploration seeds 1-6, online
/// -> graph: walls right 0.82 -> 0.86 (3F; free cells 97.0 -> 97.3 %) and 0.71 -> 0.76 (6F;
/// 97.3 -> 97.4 %); before DiscoveryParams::unmatched_walls_after_m and backoff_m, 0.70 -> 0.76
/// and 0.64 -> 0.61. See the README.
struct LoopClosureParams {
  bool enabled = true;
  /// Scan-match Hessians (end points at ScanMatchParams::point_sigma_m) are scaled by this: the
  /// end points' errors are not independent (one wall, one range bias), so their information
  /// does not grow with their number.
  double match_information_scale = 0.1;
  /// The online scan-to-map matches enter as edges from the scans that drew the walls they
  /// matched (ScanMatch::sources, those with at least min_source_points end points), with their
  /// information times this. It sets how far closures may move what the online matches placed:
  /// on 3F seeds 1 and 6 (solves every 25 scans) 0.86 / 0.40 of walls right at 0.1, 0.95 / 0.81
  /// at 0.03 (online 0.77 / 0.35); on 6F seeds 1-6 (mostly with the gap below) 0.64 at 0.1 and
  /// 0.61 at 0.03 (online 0.64).
  double online_information_scale = 0.03;
  /// An edge from the previous scan instead, with the match's whole information, chains the
  /// matches: around the ring of the unit tests the graph then lost up to 26 % of the walls that
  /// the online map had right (at a scale of 0.1), and up to 45 % with scan-to-scan matches as
  /// extra edges (measured and dropped: on 3F seed 6 and 6F seed 3, at a scale of 0.1 with 3
  /// sources, they lowered the walls right from 0.70 to 0.66 and from 0.19 to 0.11).
  /// Fewer sources than 8 lost up to 48 % there (1), 7 % (2), 0.8 % (5).
  int min_source_points = 10;
  int max_sources_per_scan = 8;      ///< The sources with most end points.
  /// While the graph is built, a closure it disagrees with (Mahalanobis distance above
  /// closure_gate) is solved in at most this many scans later, or solve_gap_fraction of the
  /// scans so far when that is more (a solve costs more as the graph grows: with a fixed 25, the
  /// 12 800 scans of 3F seed 5 took over a quarter of an hour of solves). Solving more often
  /// corrects more: 3F seeds 1 and 6 had 0.95 / 0.81 of walls right with a fixed 25, 0.89 / 0.54
  /// with the gap; a cheaper solve (key frames, a supernodal factorisation) would allow both.
  int solve_every_scans = 25;
  double solve_gap_fraction = 0.1;
  double search_radius_m = 2.5;      ///< Loop closure candidates: within this of the scan (graph estimates)...
  double min_travel_m = 10.0;        ///< ...mapped at least this much driving earlier.
  int every_scans = 5;               ///< Every n-th scan looks for closures.
  int candidates_per_scan = 2;       ///< The nearest candidates from distinct earlier visits.
  int submap_scans = 5;              ///< A candidate's neighbourhood: this many scans either side.
  double search_xy_m = 0.5;          ///< Correlative search around the graph's estimate.
  double search_xy_step_m = 0.1;
  double search_yaw_rad = 0.05;
  double search_yaw_step_rad = 0.01;
  int search_point_stride = 4;       ///< The search scores every n-th matched end point.
  double min_inlier_fraction = 0.7;  ///< Acceptance: most end points on the neighbourhood's walls...
  double max_rms_m = 0.03;           ///< ...close to them...
  double min_points_weakest = 25.0;  ///< ...and pinned in every direction (ScanMatch::points_weakest).
  double huber = 3.0;                ///< Robust kernel of the match edges (Mahalanobis distance).
  /// After a first solve, closures farther than this from the solution (Mahalanobis distance)
  /// are dropped and the graph is solved again.
  double closure_gate = 5.0;
  /// The graph also estimates the odometry's scale (PoseGraph::EstimateScale) around the learned
  /// calibration (DiscoveryParams::calibrate_odometry), with this prior standard deviation
  /// (dimensionless; 0 = the learned scale is taken as exact). Default floors, 3F seeds 1-4:
  /// 0.98963-0.99030 against the truth of 1 / 1.01 = 0.99010, where the calibration learned
  /// 0.99077-0.99345. On its own it leaves the maps as they were (walls within 0.2 %): the
  /// online edges held the along-track geometry (online_weak_fraction).
  double odometry_scale_sigma = 0.01;
  /// An online edge's value along a direction its match barely pins (down a bare corridor) is
  /// not the laser's: it is where the online match's odometry prior put the scan, at the scale
  /// learned so far (1.0 at first, 1 % long), while its information there is the laser's alone,
  /// the prior counted twice. Its position information along the weaker direction is dropped
  /// when below this share of the stronger's (DropWeakDirection); 0 keeps it all. There the
  /// odometry (at the graph's scale) and the loop closures, pinned in every direction, hold the
  /// path. Default floors, exploration seeds 1-6, walls right before -> after (with the scale
  /// variable): 3F 98.6 -> 98.8 % (worst run 96.1 -> 97.5 %), 6F 98.0 -> 98.6 % (95.1 -> 96.9 %);
  /// seeds 7-10 on 3F 91.4 / 94.2 / 99.5 / 66.5 -> 93.0 / 93.2 / 99.3 / 97.5 %; the default run
  /// 3F 95.9 -> 97.1 %, 6F 94.0 -> 95.6 %. A fraction of 0.1 gave 6F of the default run 94.9 %.
  double online_weak_fraction = 0.5;
  /// Each online edge's value measured again by the laser alone: the scan matched against its
  /// source scan's own walls (drawn at the source's online pose) from its online estimate,
  /// without the odometry prior, and the edge takes that relative pose and that match's
  /// information. The online estimates are matches against the map that earlier estimates drew,
  /// and that map is distorted: on 3F seed 8 the online path was 0.27 % short along x, and the
  /// values of its 52 000 online edges 0.1 % short along x (in proportion to their length),
  /// which the graph inherited: its map was 0.16 % short along x (11 cm at the far end, 93.2 %
  /// of walls right) with its odometry scale within 0.02 % of the truth. (Without online edges
  /// the same graph was 0.16 % long along x, 97.8 % of walls right.) A match that ends more than
  /// 0.15 m or 0.03 rad from the online estimate keeps the online value (9 % of the edges). The
  /// match is made twice, the second time without the end points farther than
  /// rematch_outlier_m from the source's walls (discovery.cpp, MatchSourceWalls: at the matcher's
  /// 0.3 m the points past a corner the source did not see pull every match the same way).
  /// Exploration seeds 1-8 per default floor, walls right (mean, worst run): 3F 97.4 %, 93.0 % -> 99.7 %, 99.4 % (one pass:
  /// 99.1 %, 98.5 %); 6F 98.7 %, 96.9 % -> 99.7 %, 99.2 % (one pass: 98.9 %, 96.1 %). Free cells
  /// 97.8 -> 98.2 % and 98.2 -> 98.4 %; mean pose error 5.4 -> 2.1 cm and 4.9 -> 2.6 cm.
  bool rematch_online_edges = true;
  /// The second pass's outlier gate (metres; 0 = one pass at ScanMatchParams::outlier_m): 2 sigma
  /// of the range noise beyond 10 m. 0.04 and 0.1 m gave the same walls to 0.1 %.
  double rematch_outlier_m = 0.06;
  PoseGraphParams optimizer;
  void Validate() const;             ///< Throws ConfigError naming the field.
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
  /// After a blocked path the robot reverses this far (by its odometry, at half speed) before it
  /// turns away and replans. Turning in place alone left it wedged: in the 3F demo, against a
  /// door post it met 0.13 m off its estimate, path after path until the exploration ended.
  double backoff_m = 0.3;
  ScanMatcher matcher = ScanMatcher::kWallSegments;
  ScanMatchParams matching;             ///< For kWallSegments.
  LoopClosureParams loop_closure;       ///< For kWallSegments.
  /// With the pose graph: each scan's walls along the building's axes measure its heading
  /// (wall_lines.hpp), a unary edge on its node. Off by itself on a floor whose walls are mostly
  /// off two perpendicular axes. Default floors, seeds 1-6 (graph): walls right 86 -> 98.6 %
  /// (3F) and 76 -> 98.0 % (6F), free cells 97.3 -> 98.0 % and 97.4 -> 98.2 %; the maps turned
  /// by at most 0.04 degrees instead of up to 0.18 and 0.37.
  HeadingReferenceParams heading_reference;
  /// The match gate (ScanMatchParams::max_correction_*) widens by this per metre travelled since
  /// the last accepted match, as the odometry drifts; without it one rejection leads to the next.
  double gate_growth_m_per_m = 0.05;
  double gate_growth_rad_per_m = 0.02;
  /// A scan whose match was rejected (its pose the odometry's guess, off by more than the gate
  /// allows) adds no walls to the wall map that later scans match against, until the odometry
  /// has driven this far since the last accepted match (new space, where nothing can match and
  /// the map must grow from the odometry). Entering a corridor the laser had seen only at a
  /// grazing angle, the first scans draw its walls: on 6F seed 3 one rejected scan 2.2 degrees
  /// off drew them, the next scans matched them, and the map stayed 2.4 degrees rotated from
  /// then on (walls right 0.35 online). Default floors, seeds 1-6, online map (0 -> 3 m, before
  /// backoff_m): walls right 3F 0.70 -> 0.82 and 6F 0.64 -> 0.86; free cells 96.6 -> 97.1 % and
  /// 97.1 -> 97.8 %. 1 m gave 0.82 / 0.83, 6 m the same runs as 3 m but one.
  double unmatched_walls_after_m = 3.0;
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

/// The rigid motion (no scale) that best maps estimated positions onto the true ones, in the
/// least-squares sense (Umeyama 1991), as trajectory benchmarks align before they score: it
/// tells a consistent map placed off as a whole (a heading drift before the robot first came
/// back, which nothing absolute corrects) from a smeared one.
struct RigidAlignment {
  double rotation_rad = 0;
  Point2d translation_m = Point2d::Zero();
  Point2d Apply(const Point2d& p) const;
  RigidAlignment Inverse() const;
};
/// \throws InputError when the paths differ in length or have fewer than two poses.
RigidAlignment AlignTrajectory(const std::vector<TimedPose>& estimated, const std::vector<TimedPose>& truth);
/// `map` moved by `alignment`, on its own grid (each cell takes the cell it came from, nearest;
/// cells that came from outside are unknown).
OccupancyGrid TransformMap(const OccupancyGrid& map, const RigidAlignment& alignment);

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
  OccupancyGrid online_map;             ///< The map built online, before the pose graph (= map without it).
  MapAgreement online_agreement;        ///< Its agreement with the truth.
  int loop_closures = 0;                ///< Closure edges in the pose graph.
  int loop_closures_dropped = 0;        ///< Found, but dropped as false after the first solve.
  /// The heading reference (DiscoveryParams::heading_reference): the building's axes in the map
  /// frame, the share of the scans' wall length along them, and the scans it measured (0 when
  /// it was off or the floor is not along two axes).
  double heading_axes_rad = 0;
  double heading_axis_share = 0;
  int heading_measurements = 0;
  double pose_graph_shift_mean_m = 0;   ///< How far the graph moved the scans' poses, on average.
  double online_pose_error_mean_m = 0;  ///< Of the online estimates (= pose_error_mean_m without the graph).
  double pose_error_mean_m = 0;         ///< Estimated vs true position at mapped scans.
  /// The final path and map after the rigid alignment of the estimated path to the true one:
  /// the consistency of the map apart from its placement (beside the raw scores, not instead).
  RigidAlignment alignment;
  double aligned_pose_error_mean_m = 0;
  MapAgreement aligned_agreement;
  double pose_error_max_m = 0;
  double odometry_error_final_m = 0;    ///< Odometry alone, at the end.
  double odometry_scale = 1;            ///< Learned odometry translation scale (DiscoveryParams::calibrate_odometry).
  int calibration_stretches = 0;        ///< Stretches it was learned from.
  /// The odometry scale the pose graph settled on (LoopClosureParams::odometry_scale_sigma): the
  /// learned scale times the graph's factor; the learned scale when the graph does not estimate it.
  double graph_odometry_scale = 1;
  /// Mean position correction of the accepted matches (kWallSegments): how far the odometry's
  /// prediction was off, scan to scan.
  double match_correction_mean_m = 0;
};

/// What the pose graph keeps of each scan the exploration mapped.
struct MappedScan {
  LaserScan scan;
  Pose2d odometry;                 ///< The odometry's reading at the scan.
  double travel_m = 0;             ///< The odometry's distance driven so far.
  double moved_m = 0, turned_rad = 0;          ///< Its path length and turning since the previous scan.
  double variance_m2 = 0, variance_rad2 = 0;  ///< The motion model's noise over that motion.
  Pose2d online;                   ///< The online estimate (after its scan-to-map match, if accepted).
  std::vector<ScanMatch::Source> sources;  ///< That match's information by the scans that drew the walls matched.
};

/// The pose graph's solution over the mapped scans.
struct PoseGraphRefinement {
  std::vector<Pose2d> poses;       ///< One per mapped scan.
  int closures = 0, closures_dropped = 0;
  double axes_rad = 0, axis_share = 0;  ///< The heading reference (DiscoveryResult::heading_*).
  int headings = 0;
  double scale = 1;                ///< The graph's factor on the learned odometry scale.
};

/// The pose graph over the mapped scans (LoopClosureParams), as DiscoverMap runs it after the
/// exploration; `odometry_scale` is the learned calibration the odometry is read at. The graph
/// is built scan by scan from the first: each new scan is placed by its online estimate relative
/// to the one before, looks for closures around that estimate, and the graph is solved whenever
/// a closure disagrees with it. \throws ConfigError on bad params, InputError without scans or
/// with a non-positive or non-finite odometry_scale.
PoseGraphRefinement RefineWithPoseGraph(const std::vector<MappedScan>& scans, double odometry_scale,
                                        const DiscoveryParams& params);

/// Where the default floors' exploration starts: the centre of the plan's first corridor or
/// square (the lobby a robot is put down in), else the plan's centre.
Point2d ExplorationStart(const FloorPlan& plan);

/// Explores `truth` from `start` (which must be free). \throws ConfigError on bad params,
/// RegionUnreachable if the start is not free.
DiscoveryResult DiscoverMap(const OccupancyGrid& truth, const Pose2d& start, const DiscoveryParams& params, Rng& rng);

}  // namespace auf::robot
