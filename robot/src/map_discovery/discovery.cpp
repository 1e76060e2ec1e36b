#include "auf/robot/map_discovery/discovery.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

void LoopClosureParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("LoopClosureParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(match_information_scale > 0, "match_information_scale", match_information_scale, "must be > 0");
  require(online_information_scale > 0, "online_information_scale", online_information_scale, "must be > 0");
  require(min_source_points >= 1, "min_source_points", min_source_points, "must be >= 1");
  require(max_sources_per_scan >= 0, "max_sources_per_scan", max_sources_per_scan, "must be >= 0");
  require(solve_every_scans >= 1, "solve_every_scans", solve_every_scans, "must be >= 1");
  require(solve_gap_fraction >= 0, "solve_gap_fraction", solve_gap_fraction, "must be >= 0");
  require(search_radius_m >= 0, "search_radius_m", search_radius_m, "must be >= 0");
  require(min_travel_m >= 0, "min_travel_m", min_travel_m, "must be >= 0");
  require(every_scans >= 1, "every_scans", every_scans, "must be >= 1");
  require(odometry_scale_sigma >= 0 && std::isfinite(odometry_scale_sigma), "odometry_scale_sigma", odometry_scale_sigma,
          "must be finite and >= 0");
  require(online_weak_fraction >= 0 && online_weak_fraction <= 1, "online_weak_fraction", online_weak_fraction,
          "must be in [0, 1]");
  require(rematch_outlier_m >= 0 && rematch_outlier_m <= 1, "rematch_outlier_m", rematch_outlier_m, "must be in [0, 1]");
  require(candidates_per_scan >= 0, "candidates_per_scan", candidates_per_scan, "must be >= 0");
  require(submap_scans >= 0, "submap_scans", submap_scans, "must be >= 0");
  require(search_xy_m >= 0 && search_xy_step_m > 0, "search_xy_m", search_xy_m, "must be >= 0 with a step > 0");
  require(search_yaw_rad >= 0 && search_yaw_step_rad > 0, "search_yaw_rad", search_yaw_rad,
          "must be >= 0 with a step > 0");
  require(search_point_stride >= 1, "search_point_stride", search_point_stride, "must be >= 1");
  require(min_inlier_fraction >= 0 && min_inlier_fraction <= 1, "min_inlier_fraction", min_inlier_fraction,
          "must be in [0, 1]");
  require(max_rms_m > 0, "max_rms_m", max_rms_m, "must be > 0");
  require(min_points_weakest >= 0, "min_points_weakest", min_points_weakest, "must be >= 0");
  require(huber >= 0, "huber", huber, "must be >= 0");
  require(closure_gate > 0, "closure_gate", closure_gate, "must be > 0");
  optimizer.Validate();
}

void DiscoveryParams::Validate() const {
  laser.Validate();
  odometry.Validate();
  loop_closure.Validate();
  heading_reference.Validate();
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("DiscoveryParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(speed_mps > 0 && speed_mps <= 3, "speed_mps", speed_mps, "must be in (0, 3]");
  require(turn_rate_radps > 0 && turn_rate_radps <= 6, "turn_rate_radps", turn_rate_radps, "must be in (0, 6]");
  require(control_period_s > 0 && control_period_s <= 1, "control_period_s", control_period_s, "must be in (0, 1]");
  require(scan_every_m > 0, "scan_every_m", scan_every_m, "must be > 0");
  require(scan_every_rad > 0, "scan_every_rad", scan_every_rad, "must be > 0");
  require(mapping_beam_stride >= 1, "mapping_beam_stride", mapping_beam_stride, "must be >= 1");
  require(log_odds_hit > 0 && log_odds_miss < 0 && log_odds_limit > 1, "log_odds_hit", log_odds_hit,
          "hit must be > 0, miss < 0, limit > 1");
  require(robot_radius_m >= 0 && clearance_margin_m >= 0, "robot_radius_m", robot_radius_m, "must be >= 0");
  require(planning_cell_m > 0 && planning_cell_m <= 1, "planning_cell_m", planning_cell_m, "must be in (0, 1]");
  require(min_frontier_m >= 0, "min_frontier_m", min_frontier_m, "must be >= 0");
  require(frontier_visited_radius_m >= 0, "frontier_visited_radius_m", frontier_visited_radius_m, "must be >= 0");
  require(replan_every_m > 0, "replan_every_m", replan_every_m, "must be > 0");
  require(max_consecutive_failures >= 1, "max_consecutive_failures", max_consecutive_failures, "must be >= 1");
  require(abandon_frontier_after_failures >= 1, "abandon_frontier_after_failures", abandon_frontier_after_failures,
          "must be >= 1");
  require(std::isfinite(backoff_m) && backoff_m >= 0, "backoff_m", backoff_m, "must be finite and >= 0");
  require(max_time_s > 0, "max_time_s", max_time_s, "must be > 0");
  require(icp_max_correspondence_m > 0, "icp_max_correspondence_m", icp_max_correspondence_m, "must be > 0");
  require(icp_iterations >= 1, "icp_iterations", icp_iterations, "must be >= 1");
  require(icp_max_shift_m > 0, "icp_max_shift_m", icp_max_shift_m, "must be > 0");
  require(icp_max_turn_rad > 0, "icp_max_turn_rad", icp_max_turn_rad, "must be > 0");
  matching.Validate();
  require(calibration_min_stretch_m > 0, "calibration_min_stretch_m", calibration_min_stretch_m, "must be > 0");
  require(calibration_min_points >= 0, "calibration_min_points", calibration_min_points, "must be >= 0");
  require(calibration_prior_m > 0, "calibration_prior_m", calibration_prior_m, "must be > 0");
  require(gate_growth_m_per_m >= 0 && gate_growth_rad_per_m >= 0, "gate_growth_m_per_m", gate_growth_m_per_m,
          "gate growth must be >= 0");
  require(std::isfinite(unmatched_walls_after_m) && unmatched_walls_after_m >= 0, "unmatched_walls_after_m",
          unmatched_walls_after_m, "must be finite and >= 0");
}

Point2d RigidAlignment::Apply(const Point2d& p) const { return Eigen::Rotation2Dd(rotation_rad) * p + translation_m; }

RigidAlignment RigidAlignment::Inverse() const {
  return {-rotation_rad, -(Eigen::Rotation2Dd(-rotation_rad) * translation_m)};
}

RigidAlignment AlignTrajectory(const std::vector<TimedPose>& estimated, const std::vector<TimedPose>& truth) {
  if (estimated.size() != truth.size() || estimated.size() < 2) {
    throw InputError("<trajectory alignment>", 0, "poses",
                     std::to_string(estimated.size()) + " estimated and " + std::to_string(truth.size()) +
                         " true: must be equal in number and at least 2");
  }
  // The 2-D case of Umeyama's least squares in closed form: the rotation that turns the centred
  // estimated positions best onto the centred true ones, then the centroids' offset. (Eigen's
  // umeyama() trips GCC 12's -Wstringop-overread and -Wuse-after-free false positives.)
  Point2d mean_from = Point2d::Zero(), mean_to = Point2d::Zero();
  for (std::size_t k = 0; k < estimated.size(); ++k) {
    mean_from += estimated[k].pose.position_m;
    mean_to += truth[k].pose.position_m;
  }
  mean_from /= static_cast<double>(estimated.size());
  mean_to /= static_cast<double>(truth.size());
  double dot = 0, cross = 0;
  for (std::size_t k = 0; k < estimated.size(); ++k) {
    const Point2d a = estimated[k].pose.position_m - mean_from, b = truth[k].pose.position_m - mean_to;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
  }
  RigidAlignment out;
  out.rotation_rad = std::atan2(cross, dot);
  out.translation_m = mean_to - Eigen::Rotation2Dd(out.rotation_rad) * mean_from;
  return out;
}

OccupancyGrid TransformMap(const OccupancyGrid& map, const RigidAlignment& alignment) {
  OccupancyGrid out(map.width_cells(), map.height_cells(), map.resolution_m(), map.origin(), OccupancyGrid::kUnknown);
  // Each cell of the result takes the cell that the inverse motion brings its centre to.
  const RigidAlignment inverse = alignment.Inverse();
  for (int r = 0; r < map.height_cells(); ++r) {
    for (int c = 0; c < map.width_cells(); ++c) {
      if (const auto from = map.CellAt(inverse.Apply(map.CellCenter({c, r})))) out.at({c, r}) = map.at(*from);
    }
  }
  return out;
}

MapAgreement CompareMaps(const OccupancyGrid& discovered, const OccupancyGrid& truth) {
  AUF_CHECK(discovered.width_cells() == truth.width_cells() && discovered.height_cells() == truth.height_cells())
      << "maps differ in size";
  const int w = truth.width_cells(), h = truth.height_cells();
  MapAgreement out;
  std::size_t free_right = 0, wall_right = 0;
  auto truth_at = [&](int c, int r) { return truth.cells()[static_cast<std::size_t>(r) * w + c]; };
  auto found_at = [&](int c, int r) { return discovered.cells()[static_cast<std::size_t>(r) * w + c]; };
  for (int r = 1; r + 1 < h; ++r) {
    for (int c = 1; c + 1 < w; ++c) {
      const std::int8_t t = truth_at(c, r);
      if (t == OccupancyGrid::kFree) {
        ++out.free_cells;
        if (found_at(c, r) == OccupancyGrid::kFree) ++free_right;
        continue;
      }
      if (t != OccupancyGrid::kOccupied) continue;
      bool faces_free = false;
      for (int dr = -1; dr <= 1 && !faces_free; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if ((dr != 0 || dc != 0) && truth_at(c + dc, r + dr) == OccupancyGrid::kFree) faces_free = true;
        }
      }
      if (!faces_free) continue;
      ++out.wall_cells;
      bool seen = false;
      for (int dr = -1; dr <= 1 && !seen; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (found_at(c + dc, r + dr) == OccupancyGrid::kOccupied) seen = true;
        }
      }
      if (seen) ++wall_right;
    }
  }
  out.free_cell_accuracy = out.free_cells ? static_cast<double>(free_right) / static_cast<double>(out.free_cells) : 0.0;
  out.wall_cell_accuracy = out.wall_cells ? static_cast<double>(wall_right) / static_cast<double>(out.wall_cells) : 0.0;
  return out;
}

namespace {

// Log-odds occupancy grid over the truth's geometry.
class LogOddsGrid {
 public:
  LogOddsGrid(const OccupancyGrid& like, const DiscoveryParams& params)
      : w_(like.width_cells()), h_(like.height_cells()), res_(like.resolution_m()),
        origin_(like.origin().position_m), params_(params), cells_(static_cast<std::size_t>(w_) * h_, 0.0f),
        hit_sum_(cells_.size(), Point2d::Zero()), hits_(cells_.size(), 0) {}

  /// Records, per `cell_m` cell, the index of the first scan whose beams crossed or ended in it
  /// (Integrate's `scan_index`).
  void TrackFirstSeen(double cell_m) {
    const int factor = std::max(1, static_cast<int>(std::lround(cell_m / res_)));
    const int seen_w = (w_ + factor - 1) / factor;
    // Per fine column and row, its part of the coarse index (Add runs for every traced cell).
    seen_column_.resize(static_cast<std::size_t>(w_));
    seen_row_.resize(static_cast<std::size_t>(h_));
    for (int c = 0; c < w_; ++c) seen_column_[static_cast<std::size_t>(c)] = c / factor;
    for (int r = 0; r < h_; ++r) seen_row_[static_cast<std::size_t>(r)] = (r / factor) * seen_w;
    first_seen_.assign(static_cast<std::size_t>(seen_w) * ((h_ + factor - 1) / factor), -1);
  }
  /// The first scan that saw the cell around `p`, or -1 (never seen, outside, or not tracked).
  int FirstSeen(const Point2d& p) const {
    if (first_seen_.empty()) return -1;
    const int c = static_cast<int>(std::floor((p.x() - origin_.x()) / res_));
    const int r = static_cast<int>(std::floor((p.y() - origin_.y()) / res_));
    if (c < 0 || r < 0 || c >= w_ || r >= h_) return -1;
    return first_seen_[SeenIndex(c, r)];
  }

  // Beams of `scan` from `pose`; returns nothing, updates the cells each beam crosses.
  void Integrate(const LaserScan& scan, const Pose2d& pose, int scan_index = 0) {
    scan_index_ = scan_index;
    const double x0 = (pose.position_m.x() - origin_.x()) / res_, y0 = (pose.position_m.y() - origin_.y()) / res_;
    const double step = params_.laser.AngleStepRad();
    for (std::size_t k = 0; k < scan.ranges_m.size(); k += static_cast<std::size_t>(params_.mapping_beam_stride)) {
      const double range = scan.ranges_m[k];
      if (range <= 0) continue;  // no return: nothing known along it
      const double angle = pose.yaw_rad - params_.laser.fov_rad / 2 + static_cast<double>(k) * step;
      const double x1 = x0 + std::cos(angle) * range / res_, y1 = y0 + std::sin(angle) * range / res_;
      const int c1 = static_cast<int>(std::floor(x1)), r1 = static_cast<int>(std::floor(y1));
      Trace(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)), c1, r1);
      if (c1 >= 0 && r1 >= 0 && c1 < w_ && r1 < h_) {
        const std::size_t at = static_cast<std::size_t>(r1) * w_ + c1;
        hit_sum_[at] += origin_ + res_ * Point2d(x1, y1);
        ++hits_[at];
      }
    }
  }

  std::int8_t State(std::size_t at) const {
    const float v = cells_[at];
    if (v > 1.0f) return OccupancyGrid::kOccupied;
    if (v < -1.0f) return OccupancyGrid::kFree;
    return OccupancyGrid::kUnknown;
  }

  OccupancyGrid ToMap(const OccupancyGrid& like) const {
    OccupancyGrid map(w_, h_, res_, like.origin(), OccupancyGrid::kUnknown);
    for (std::size_t i = 0; i < cells_.size(); ++i) map.cells()[i] = State(i);
    return map;
  }

  int width() const { return w_; }
  int height() const { return h_; }
  /// Where the beams ending in a cell ended, on average: the wall surface, not the cell centre
  /// (matching against cell centres biases ICP by up to half a cell towards the visible walls).
  Point2d SurfacePoint(std::size_t at) const { return hit_sum_[at] / static_cast<double>(std::max<std::uint32_t>(1, hits_[at])); }
  bool HasHits(std::size_t at) const { return hits_[at] > 0; }

 private:
  void Add(int c, int r, float delta) {
    if (c < 0 || r < 0 || c >= w_ || r >= h_) return;
    if (!first_seen_.empty()) {
      int& seen = first_seen_[SeenIndex(c, r)];
      if (seen < 0) seen = scan_index_;
    }
    float& v = cells_[static_cast<std::size_t>(r) * w_ + c];
    v = std::clamp(v + delta, -static_cast<float>(params_.log_odds_limit), static_cast<float>(params_.log_odds_limit));
  }
  std::size_t SeenIndex(int c, int r) const {
    return static_cast<std::size_t>(seen_row_[static_cast<std::size_t>(r)] + seen_column_[static_cast<std::size_t>(c)]);
  }
  // Bresenham from (c0, r0) to (c1, r1): misses along, a hit at the end.
  void Trace(int c0, int r0, int c1, int r1) {
    const int dc = std::abs(c1 - c0), dr = -std::abs(r1 - r0);
    const int sc = c0 < c1 ? 1 : -1, sr = r0 < r1 ? 1 : -1;
    int error = dc + dr;
    int c = c0, r = r0;
    while (c != c1 || r != r1) {
      Add(c, r, static_cast<float>(params_.log_odds_miss));
      const int e2 = 2 * error;
      if (e2 >= dr) {
        error += dr;
        c += sc;
      }
      if (e2 <= dc) {
        error += dc;
        r += sr;
      }
    }
    Add(c1, r1, static_cast<float>(params_.log_odds_hit));
  }

  int w_, h_;
  double res_;
  Point2d origin_;
  const DiscoveryParams& params_;
  std::vector<float> cells_;
  std::vector<Point2d> hit_sum_;
  std::vector<std::uint32_t> hits_;
  std::vector<int> first_seen_, seen_column_, seen_row_;
  int scan_index_ = 0;
};

// Scan endpoints in the map frame for a pose.
pcl::PointCloud<pcl::PointXYZ>::Ptr ScanCloud(const LaserScan& scan, const Pose2d& pose, const LaserParams& laser, int stride) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const double step = laser.AngleStepRad();
  for (std::size_t k = 0; k < scan.ranges_m.size(); k += static_cast<std::size_t>(stride)) {
    const double range = scan.ranges_m[k];
    if (range <= 0) continue;
    const double angle = pose.yaw_rad - laser.fov_rad / 2 + static_cast<double>(k) * step;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(pose.position_m.x() + range * std::cos(angle)),
                                   static_cast<float>(pose.position_m.y() + range * std::sin(angle)), 0.0f));
  }
  return cloud;
}

// End points of every `stride`-th beam with a return up to `max_range_m`, in the robot frame.
std::vector<Point2d> RobotFramePoints(const LaserScan& scan, const LaserParams& laser, int stride, double max_range_m) {
  std::vector<Point2d> points;
  const double step = laser.AngleStepRad();
  for (std::size_t k = 0; k < scan.ranges_m.size(); k += static_cast<std::size_t>(stride)) {
    const double range = scan.ranges_m[k];
    if (range <= 0 || range > max_range_m) continue;
    const double angle = -laser.fov_rad / 2 + static_cast<double>(k) * step;
    points.emplace_back(range * std::cos(angle), range * std::sin(angle));
  }
  return points;
}

// The map-frame information of a match on (x, y, yaw) in the frame of the matched pose (the pose
// graph's error frame): J^T Omega J with J = diag(R(yaw), 1).
Eigen::Matrix3d InPoseFrame(const Eigen::Matrix3d& information, double yaw_rad) {
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  j.topLeftCorner<2, 2>() << std::cos(yaw_rad), -std::sin(yaw_rad), std::sin(yaw_rad), std::cos(yaw_rad);
  return j.transpose() * information * j;
}

// An online edge measured again by the laser alone (LoopClosureParams::rematch_online_edges):
// `points` (the scan's end points, robot frame) matched against the walls of `source` alone,
// drawn at its online pose, from the scan's online estimate `guess`. The prior only keeps the
// directions the source's walls leave free where the guess has them (1 m: a hundredth of one
// end point's pull). Rejected beyond 0.15 m or 0.03 rad from the guess (the online matches' own
// gate is 0.06 m).
//
// Then once more from there with end points farther than rematch_outlier_m from a wall left out.
// At the matcher's 0.3 m, the end points just past a corner that the source did not see match the
// nearest face it did see, 0.1-0.3 m away, and all pull the same way: two scans of the 3F
// corridors 4 m apart, matched from their true relative pose, came out 9 mm too close (0.23 %;
// 7.5 mm at 8 m apart), and with that gate 0.8 mm (0.1 mm at 8 m). Over
// exploration seeds 1-8 the second pass took the walls right from 99.1 to 99.7 % (3F) and from
// 98.9 to 99.7 % (6F); with 0.04 or 0.1 m instead 99.7 % as well.
ScanMatch MatchSourceWalls(const MappedScan& source, const std::vector<Point2d>& points, const Pose2d& guess,
                           int source_index, const DiscoveryParams& params) {
  const double first_angle = -params.laser.fov_rad / 2, angle_step = params.laser.AngleStepRad();
  // The wall map covers the source's returns, with a margin for the scan's points beyond them
  // (those match nothing).
  const double c = std::cos(source.online.yaw_rad), s = std::sin(source.online.yaw_rad);
  Point2d lo = source.online.position_m, hi = lo;
  for (const Point2d& q : RobotFramePoints(source.scan, params.laser, params.mapping_beam_stride, params.matching.max_range_m)) {
    const Point2d p = source.online.position_m + Point2d(c * q.x() - s * q.y(), s * q.x() + c * q.y());
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Point2d margin(0.5, 0.5);
  WallMap walls(lo - margin, hi - lo + 2 * margin);
  AddScanToWallMap(walls, source.scan.ranges_m, source.online, first_angle, angle_step, params.mapping_beam_stride, 0.1,
                   source_index);
  ScanMatchParams m = params.matching;
  m.prior_sigma_m = 1.0;
  m.prior_sigma_rad = 0.05;
  m.search_yaw_rad = 0;  // the guess is the online match's
  m.search_xy_m = 0;
  m.degenerate_min_points = 0;
  m.min_inlier_fraction = 0;  // the source sees a part of what the scan sees
  m.max_correction_m = 0.15;
  m.max_correction_rad = 0.03;
  m.relocalize_max_m = 0;
  m.information_by_source = false;
  const ScanMatch coarse = MatchScan(walls, points, guess, m);
  if (!coarse.accepted || params.loop_closure.rematch_outlier_m <= 0) return coarse;
  m.outlier_m = params.loop_closure.rematch_outlier_m;
  const ScanMatch fine = MatchScan(walls, points, coarse.pose, m);
  return fine.accepted ? fine : coarse;
}

}  // namespace

PoseGraphRefinement RefineWithPoseGraph(const std::vector<MappedScan>& scans, double odometry_scale,
                                        const DiscoveryParams& params) {
  params.Validate();
  if (scans.empty()) throw InputError("<pose graph>", 0, "scans", "= 0: the graph needs at least one mapped scan");
  if (!(std::isfinite(odometry_scale) && odometry_scale > 0)) {
    throw InputError("<pose graph>", 0, "odometry_scale", "= " + std::to_string(odometry_scale) + ": must be finite and > 0");
  }
  const LoopClosureParams& lc = params.loop_closure;
  const OdometryParams& od = params.odometry;
  const double first_angle = -params.laser.fov_rad / 2, angle_step = params.laser.AngleStepRad();
  const int n = static_cast<int>(scans.size());
  const double reach = params.matching.max_range_m;
  auto walls_around = [&](const Point2d& centre) {
    return WallMap(centre - Point2d(reach, reach), Point2d(2 * reach, 2 * reach));
  };
  auto at = [](auto& v, int k) -> auto& { return v[static_cast<std::size_t>(k)]; };
  PoseGraphRefinement out;
  // The heading reference: each scan's walls, the axes from the start scan's (the first scans'
  // when it sees too little), and whether the floor's walls run along them.
  const HeadingReferenceParams& hr = params.heading_reference;
  std::vector<HeadingMeasurement> headings(scans.size());
  if (hr.enabled) {
    std::vector<ScanWalls> walls(scans.size());
    std::vector<double> yaws(scans.size());
    for (std::size_t k = 0; k < scans.size(); ++k) {
      walls[k] = ExtractWallLines(scans[k].scan.ranges_m, first_angle, angle_step, hr.lines);
      yaws[k] = scans[k].online.yaw_rad;
    }
    std::size_t first = 0;
    for (double length = 0; first < scans.size() && length < hr.axis_min_length_m; ++first) {
      for (const WallLine& line : walls[first].lines) length += line.length_m;
    }
    if (EstimateAxes({walls.begin(), walls.begin() + static_cast<std::ptrdiff_t>(first)},
                     {yaws.begin(), yaws.begin() + static_cast<std::ptrdiff_t>(first)}, hr, out.axes_rad)) {
      double along = 0, total = 0;
      for (std::size_t k = 0; k < scans.size(); ++k) {
        headings[k] = MeasureHeading(walls[k], yaws[k], out.axes_rad, hr);
        along += headings[k].axis_length_m;
        total += headings[k].total_length_m;
      }
      out.axis_share = total > 0 ? along / total : 0.0;
    }
    if (out.axis_share < hr.min_axis_share) headings.assign(scans.size(), HeadingMeasurement{});
  }
  PoseGraph graph;
  if (lc.odometry_scale_sigma > 0) graph.EstimateScale(1.0, lc.odometry_scale_sigma);
  graph.AddNode(scans.front().online);
  std::vector<std::size_t> closure_edges;  // indices into graph.edges()
  ScanMatchParams closing = params.matching;
  closing.search_xy_m = lc.search_xy_m;
  closing.search_xy_step_m = lc.search_xy_step_m;
  closing.search_yaw_rad = lc.search_yaw_rad;
  closing.search_yaw_step_rad = lc.search_yaw_step_rad;
  closing.search_point_stride = lc.search_point_stride;
  closing.prior_sigma_m = 10.0;  // no pull towards the estimate
  closing.prior_sigma_rad = 10.0;
  closing.degenerate_min_points = 0;
  closing.min_inlier_fraction = lc.min_inlier_fraction;
  closing.max_correction_m = 1.5 * lc.search_xy_m + 0.05;
  closing.max_correction_rad = 1.5 * lc.search_yaw_rad + 0.02;
  // Solved while it is built, when a closure disagreed: at most every solve_every_scans scans,
  // or solve_gap_fraction of the scans so far.
  bool pending = false;
  int solved_at = 0;
  PoseGraphParams intermediate = lc.optimizer;
  intermediate.max_iterations = std::min(intermediate.max_iterations, 10);
  for (int k = 1; k < n; ++k) {
    const MappedScan& s = at(scans, k);
    Pose2d odometry = RelativePose(at(scans, k - 1).odometry, s.odometry);
    odometry.position_m *= odometry_scale;
    // The motion model's noise, the calibration's residual scale error, the turns' uncalibrated
    // scale error, and the heading noise's sideways effect along the way.
    const double var_yaw = s.variance_rad2 + std::pow(od.rotation_scale_error * s.turned_rad, 2) + 1e-6;
    const double var_xy = s.variance_m2 + std::pow(od.translation_scale_error * s.moved_m, 2) +
                          s.moved_m * s.moved_m * var_yaw / 3 + 1e-6;
    // The new node starts where the online estimate puts it from the previous scan.
    graph.AddNode(ComposePoses(at(graph.poses(), k - 1), RelativePose(at(scans, k - 1).online, s.online)));
    PoseGraphEdge wheels{k - 1, k, odometry, Eigen::Vector3d(1 / var_xy, 1 / var_xy, 1 / var_yaw).asDiagonal(), 0.0};
    wheels.scaled = true;  // the graph's odometry scale applies (LoopClosureParams::odometry_scale_sigma)
    graph.AddEdge(wheels);
    if (const HeadingMeasurement& h = at(headings, k); h.valid) {
      graph.AddHeading({k, h.yaw_rad, 1 / h.variance_rad2, hr.huber});
      ++out.headings;
    }
    // Each scan whose walls the online match used: an edge from it, with the information of the
    // end points that matched its walls (firm across a corridor and in heading, weak along it).
    int sources = 0;
    std::vector<Point2d> points_k;  // the scan's end points, for the edges' rematches
    if (lc.rematch_online_edges && !s.sources.empty()) {
      points_k = RobotFramePoints(s.scan, params.laser, params.matching.beam_stride, params.matching.max_range_m);
    }
    for (const ScanMatch::Source& source : s.sources) {  // most points first
      if (sources >= lc.max_sources_per_scan) break;
      if (source.source < 0 || source.source >= k || source.points < lc.min_source_points) continue;
      ++sources;
      const MappedScan& from = at(scans, source.source);
      PoseGraphEdge edge{source.source, k, RelativePose(from.online, s.online),
                         lc.online_information_scale * InPoseFrame(source.information, s.online.yaw_rad), lc.huber};
      if (lc.rematch_online_edges) {
        if (const ScanMatch own = MatchSourceWalls(from, points_k, s.online, source.source, params); own.accepted) {
          edge.measured = RelativePose(from.online, own.pose);
          edge.information = lc.online_information_scale * InPoseFrame(own.information, own.pose.yaw_rad);
        }
      }
      if (lc.online_weak_fraction > 0) edge.information = DropWeakPositionDirection(edge.information, lc.online_weak_fraction);
      graph.AddEdge(edge);
    }
    if (k % lc.every_scans != 0) continue;
    const std::vector<Point2d> points =
        RobotFramePoints(s.scan, params.laser, params.matching.beam_stride, params.matching.max_range_m);
    // Loop closures around the current estimate.
    const Pose2d here = at(graph.poses(), k);
    std::vector<std::pair<double, int>> near;
    for (int i = 0; i < k && at(scans, i).travel_m <= s.travel_m - lc.min_travel_m; ++i) {
      const double d = (at(graph.poses(), i).position_m - here.position_m).norm();
      if (d <= lc.search_radius_m) near.emplace_back(d, i);
    }
    std::sort(near.begin(), near.end());
    std::vector<int> chosen;
    for (const auto& [d, i] : near) {
      if (static_cast<int>(chosen.size()) >= lc.candidates_per_scan) break;
      bool distinct = true;
      for (int c : chosen) distinct = distinct && std::abs(at(scans, c).travel_m - at(scans, i).travel_m) >= lc.min_travel_m;
      if (distinct) chosen.push_back(i);
    }
    bool disagrees = false;
    for (int i : chosen) {
      const Pose2d anchor = at(graph.poses(), i);
      WallMap neighbourhood = walls_around(anchor.position_m);
      for (int q = std::max(0, i - lc.submap_scans); q <= std::min(k - 1, i + lc.submap_scans); ++q) {
        // The neighbourhood as the online estimates drew it, placed at the graph's anchor.
        const Pose2d pose = ComposePoses(anchor, RelativePose(at(scans, i).online, at(scans, q).online));
        AddScanToWallMap(neighbourhood, at(scans, q).scan.ranges_m, pose, first_angle, angle_step, params.mapping_beam_stride);
      }
      const ScanMatch closure = MatchScan(neighbourhood, points, here, closing);
      if (!closure.accepted || closure.inlier_fraction < lc.min_inlier_fraction || closure.rms_m > lc.max_rms_m ||
          closure.points_weakest < lc.min_points_weakest) {
        continue;
      }
      const PoseGraphEdge edge{i, k, RelativePose(anchor, closure.pose),
                               lc.match_information_scale * InPoseFrame(closure.information, closure.pose.yaw_rad), lc.huber};
      const Eigen::Vector3d error = graph.Error(edge);
      disagrees = disagrees || std::sqrt(error.dot(edge.information * error)) > lc.closure_gate;
      graph.AddEdge(edge);
      closure_edges.push_back(graph.edges().size() - 1);
    }
    pending = pending || disagrees;
    // The gap grows with the graph, whose solves grow dearer: a bounded number of them per run.
    const int gap = std::max(lc.solve_every_scans, static_cast<int>(lc.solve_gap_fraction * k));
    if (pending && k - solved_at >= gap) {
      graph.Optimize(intermediate);
      pending = false;
      solved_at = k;
    }
  }
  graph.Optimize(lc.optimizer);
  // Closures that the solution explains badly were false (a corridor's repeated doors): dropped,
  // and the graph solved once more without them.
  std::vector<bool> drop(graph.edges().size(), false);
  for (std::size_t e : closure_edges) {
    const PoseGraphEdge& edge = graph.edges()[e];
    const Eigen::Vector3d error = graph.Error(edge);
    if (std::sqrt(error.dot(edge.information * error)) > lc.closure_gate) {
      drop[e] = true;
      ++out.closures_dropped;
    }
  }
  out.closures = static_cast<int>(closure_edges.size()) - out.closures_dropped;
  if (out.closures_dropped > 0) {
    PoseGraph pruned;
    if (graph.estimates_scale()) pruned.EstimateScale(graph.scale_prior(), graph.scale_sigma(), graph.scale());
    for (const Pose2d& p : graph.poses()) pruned.AddNode(p);
    for (std::size_t e = 0; e < graph.edges().size(); ++e) {
      if (!drop[e]) pruned.AddEdge(graph.edges()[e]);
    }
    for (const PoseGraphHeading& h : graph.headings()) pruned.AddHeading(h);
    pruned.Optimize(lc.optimizer);
    graph = std::move(pruned);
  }
  out.poses = graph.poses();
  out.scale = graph.scale();
  return out;
}

namespace {

// The exploration planner's coarse lattice over the map: `factor` x `factor` map cells each.
struct CoarseLattice {
  int factor = 1, w = 0, h = 0;
  double cell_m = 0;
  Point2d origin;

  CoarseLattice() = default;
  CoarseLattice(const OccupancyGrid& like, double planning_cell_m)
      : factor(std::max(1, static_cast<int>(std::lround(planning_cell_m / like.resolution_m())))),
        w((like.width_cells() + factor - 1) / factor), h((like.height_cells() + factor - 1) / factor),
        cell_m(factor * like.resolution_m()), origin(like.origin().position_m) {}
  std::size_t size() const { return static_cast<std::size_t>(w) * h; }
  std::optional<int> IndexAt(const Point2d& p) const {
    const int c = static_cast<int>(std::floor((p.x() - origin.x()) / cell_m));
    const int r = static_cast<int>(std::floor((p.y() - origin.y()) / cell_m));
    if (c < 0 || r < 0 || c >= w || r >= h) return std::nullopt;
    return r * w + c;
  }
  Point2d Center(int index) const {
    return origin + Point2d((index % w + 0.5) * cell_m, (index / w + 0.5) * cell_m);
  }
};

// The exploration planner's grid: traversable cells (known free, clear of obstacles) and
// frontier cells (traversable, next to unknown fine cells).
struct PlanningGrid : CoarseLattice {
  std::vector<std::uint8_t> traversable, frontier;
  std::vector<int> frontier_weight;  // fine frontier cells in the coarse cell
};

// `visited`: coarse cells the robot has passed within frontier_visited_radius_m of; frontiers
// there are not goals any more. `bumped`: coarse cells where the bumper met an obstacle the laser
// has not mapped (a wall end no beam hit); they count as obstacles.
PlanningGrid BuildPlanningGrid(const LogOddsGrid& grid, const OccupancyGrid& like, const DiscoveryParams& params,
                               const std::vector<std::uint8_t>& visited, const std::vector<std::uint8_t>& bumped) {
  PlanningGrid out;
  static_cast<CoarseLattice&>(out) = CoarseLattice(like, params.planning_cell_m);
  const double res = like.resolution_m();
  const int factor = out.factor;
  const std::size_t n = out.size();
  std::vector<int> free_count(n, 0), blocked(n, 0), unknown_count(n, 0);
  out.frontier_weight.assign(n, 0);
  const int fw = grid.width(), fh = grid.height();
  for (int r = 0; r < fh; ++r) {
    for (int c = 0; c < fw; ++c) {
      const std::size_t at = static_cast<std::size_t>(r) * fw + c;
      const std::size_t coarse = static_cast<std::size_t>(r / factor) * out.w + c / factor;
      const std::int8_t s = grid.State(at);
      if (s == OccupancyGrid::kOccupied) {
        blocked[coarse] = 1;
      } else if (s == OccupancyGrid::kFree) {
        ++free_count[coarse];
        // A free cell with an unknown 4-neighbour is a frontier cell.
        const bool frontier = (c > 0 && grid.State(at - 1) == OccupancyGrid::kUnknown) ||
                              (c + 1 < fw && grid.State(at + 1) == OccupancyGrid::kUnknown) ||
                              (r > 0 && grid.State(at - fw) == OccupancyGrid::kUnknown) ||
                              (r + 1 < fh && grid.State(at + fw) == OccupancyGrid::kUnknown);
        if (frontier) ++out.frontier_weight[coarse];
      } else {
        ++unknown_count[coarse];
      }
    }
  }
  // Clearance on the fine grid: the distance of each coarse cell's centre to the nearest mapped
  // obstacle. (A coarse blocked-cell transform loses up to a coarse cell per side, which closes
  // 1 m doors to a 0.5 m robot.)
  cv::Mat open(fh, fw, CV_8U);
  for (int r = 0; r < fh; ++r) {
    for (int c = 0; c < fw; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * fw + c;
      const bool bump = bumped[static_cast<std::size_t>(r / factor) * out.w + c / factor] != 0;
      open.data[i] = bump || grid.State(i) == OccupancyGrid::kOccupied ? 0 : 255;
    }
  }
  for (std::size_t i = 0; i < n; ++i) blocked[i] = blocked[i] || bumped[i];
  cv::Mat distance;
  cv::distanceTransform(open, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const double need_m = params.robot_radius_m + params.clearance_margin_m;
  out.traversable.assign(n, 0);
  out.frontier.assign(n, 0);
  for (int r = 0; r < out.h; ++r) {
    for (int c = 0; c < out.w; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * out.w + c;
      const int fr = std::min(fh - 1, r * factor + factor / 2), fc = std::min(fw - 1, c * factor + factor / 2);
      const double clearance_m = distance.at<float>(fr, fc) * res;
      // Seen free and never hit: sparse laser rays are enough to drive in and look closer.
      const bool known_free = free_count[i] > 0 && !blocked[i];
      out.traversable[i] = known_free && clearance_m >= need_m ? 1 : 0;
    }
  }
  const int min_weight = std::max(1, static_cast<int>(std::lround(params.min_frontier_m / res)));
  for (int r = 0; r < out.h; ++r) {
    for (int c = 0; c < out.w; ++c) {
      const int i = r * out.w + c;
      if (!out.traversable[static_cast<std::size_t>(i)]) continue;
      int weight = 0;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr >= 0 && cc >= 0 && rr < out.h && cc < out.w) weight += out.frontier_weight[static_cast<std::size_t>(rr * out.w + cc)];
        }
      }
      out.frontier[static_cast<std::size_t>(i)] = weight >= min_weight && !visited[static_cast<std::size_t>(i)] ? 1 : 0;
    }
  }
  return out;
}

// Dijkstra from `start` over traversable cells to the nearest frontier; the path's cell centres.
std::vector<Point2d> PathToNearestFrontier(const PlanningGrid& grid, int start) {
  const std::size_t n = grid.traversable.size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  cost[static_cast<std::size_t>(start)] = 0;
  queue.push({0.0, start});
  int goal = -1;
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > cost[static_cast<std::size_t>(i)]) continue;
    if (grid.frontier[static_cast<std::size_t>(i)] && d > 0) {
      goal = i;
      break;
    }
    const int r = i / grid.w, c = i % grid.w;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const int rr = r + dr, cc = c + dc;
        if (rr < 0 || cc < 0 || rr >= grid.h || cc >= grid.w) continue;
        const int j = rr * grid.w + cc;
        if (!grid.traversable[static_cast<std::size_t>(j)]) continue;
        const double step = (dr != 0 && dc != 0) ? M_SQRT2 : 1.0;
        if (d + step < cost[static_cast<std::size_t>(j)]) {
          cost[static_cast<std::size_t>(j)] = d + step;
          parent[static_cast<std::size_t>(j)] = i;
          queue.push({d + step, j});
        }
      }
    }
  }
  std::vector<Point2d> path;
  for (int i = goal; i >= 0; i = parent[static_cast<std::size_t>(i)]) path.push_back(grid.Center(i));
  std::reverse(path.begin(), path.end());
  return path;
}

// The traversable cell nearest to `p` (the robot may stand closer to a wall than the planner
// allows, e.g. at the start).
std::optional<int> NearestTraversable(const PlanningGrid& grid, const Point2d& p) {
  const auto at = grid.IndexAt(p);
  if (!at) return std::nullopt;
  if (grid.traversable[static_cast<std::size_t>(*at)]) return *at;
  const int r0 = *at / grid.w, c0 = *at % grid.w;
  for (int radius = 1; radius <= 5; ++radius) {
    std::optional<int> best;
    double best_d = 1e300;
    for (int r = r0 - radius; r <= r0 + radius; ++r) {
      for (int c = c0 - radius; c <= c0 + radius; ++c) {
        if (r < 0 || c < 0 || r >= grid.h || c >= grid.w) continue;
        const int i = r * grid.w + c;
        if (!grid.traversable[static_cast<std::size_t>(i)]) continue;
        const double d = (grid.Center(i) - p).norm();
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

// Points of the robot's footprint (centre and eight rim points) that lie outside free cells.
int Contacts(const OccupancyGrid& truth, const Point2d& p, double radius_m) {
  int contacts = 0;
  for (int k = -1; k < 8; ++k) {
    const Point2d q = k < 0 ? p : p + radius_m * Point2d(std::cos(k * M_PI / 4), std::sin(k * M_PI / 4));
    const auto cell = truth.CellAt(q);
    if (!cell || truth.at(*cell) != OccupancyGrid::kFree) ++contacts;
  }
  return contacts;
}

bool TrulyFree(const OccupancyGrid& truth, const Point2d& p, double radius_m) { return Contacts(truth, p, radius_m) == 0; }

}  // namespace

Point2d ExplorationStart(const FloorPlan& plan) {
  for (const Room& room : plan.rooms) {
    if (room.kind == "corridor" || room.kind == "square") return (room.min_m + room.max_m) / 2;
  }
  return Point2d(plan.width_m / 2, plan.height_m / 2);
}

DiscoveryResult DiscoverMap(const OccupancyGrid& truth, const Pose2d& start, const DiscoveryParams& params, Rng& rng) {
  params.Validate();
  AUF_CHECK(!truth.empty()) << "empty map";
  if (!TrulyFree(truth, start.position_m, 0.0)) {
    throw RegionUnreachable("map discovery: the start point is not in free space");
  }
  Rng laser_rng = rng.Fork("discovery/laser");
  Rng odometry_rng = rng.Fork("discovery/odometry");
  LogOddsGrid grid(truth, params);
  WallMap walls(truth.origin().position_m,
                truth.resolution_m() * Point2d(truth.width_cells(), truth.height_cells()));
  DiscoveryResult result;
  Pose2d true_pose = start, estimate = start, odometry = start;
  Pose2d last_scan_odometry = start;  // the robot's own reading of where it last scanned
  double odometry_travel_m = 0;       // its own reading of the distance it has driven
  double t = 0;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setMaxCorrespondenceDistance(params.icp_max_correspondence_m);
  icp.setMaximumIterations(params.icp_iterations);
  icp.setTransformationEpsilon(1e-8);
  icp.setEuclideanFitnessEpsilon(1e-8);
  // Planar motion: a 2-D rigid estimate (the points' z is 0, where a 3-D SVD may mirror).
  icp.setTransformationEstimation(
      pcl::make_shared<pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>>());
  const double res = truth.resolution_m();
  double pose_error_sum = 0;
  double correction_sum_m = 0;  // position corrections of the accepted wall-segment matches
  double unmatched_m = 0;  // travel since the last accepted scan match (by the odometry)
  // Planning cells the robot has come close to (in its own estimate), and where it bumped.
  const CoarseLattice lattice(truth, params.planning_cell_m);
  std::vector<std::uint8_t> visited(lattice.size(), 0);
  std::vector<std::uint8_t> bumped(lattice.size(), 0);
  auto mark_bump = [&](const Point2d& p) {
    // Where the laser has seen free space, the bump came from the robot's own pose error (it is
    // off its planned line): marking it would close doors for good.
    if (const auto fine = truth.CellAt(p);
        fine && grid.State(static_cast<std::size_t>(fine->row) * truth.width_cells() + fine->col) == OccupancyGrid::kFree) {
      return;
    }
    if (const auto at = lattice.IndexAt(p)) bumped[static_cast<std::size_t>(*at)] = 1;
  };
  auto mark_visited = [&](const Point2d& p) {
    const auto at = lattice.IndexAt(p);
    if (!at) return;
    const int reach = static_cast<int>(std::ceil(params.frontier_visited_radius_m / lattice.cell_m));
    const int r0 = *at / lattice.w, c0 = *at % lattice.w;
    for (int r = std::max(0, r0 - reach); r <= std::min(lattice.h - 1, r0 + reach); ++r) {
      for (int c = std::max(0, c0 - reach); c <= std::min(lattice.w - 1, c0 + reach); ++c) {
        const int i = r * lattice.w + c;
        if ((lattice.Center(i) - p).norm() <= params.frontier_visited_radius_m) visited[static_cast<std::size_t>(i)] = 1;
      }
    }
  };

  // Odometry calibration (DiscoveryParams::calibrate_odometry): the last match that pinned the
  // position in every direction, and the scan at which each 1 m cell was first seen.
  double odometry_scale = 1, stretch_map_m = 0, stretch_odometry_m = 0;
  bool pinned = false;
  Pose2d pinned_estimate, pinned_odometry;
  double pinned_travel_m = 0;
  int pinned_scan = 0;
  if (params.calibrate_odometry) grid.TrackFirstSeen(1.0);
  auto learn_scale = [&]() {
    if (pinned) {
      const double odometry_m = (odometry.position_m - pinned_odometry.position_m).norm();
      const double path_m = odometry_travel_m - pinned_travel_m;
      // Where the stretch ends was in the laser's view before it began: the walls there were
      // placed by the laser's ranges from the start, not by this stretch's odometry.
      const int first = grid.FirstSeen(estimate.position_m);
      if (odometry_m >= params.calibration_min_stretch_m && odometry_m >= 0.98 * path_m && first >= 0 &&
          first < pinned_scan) {
        stretch_map_m += (estimate.position_m - pinned_estimate.position_m).norm();
        stretch_odometry_m += odometry_m;
        ++result.calibration_stretches;
        odometry_scale = (stretch_map_m + params.calibration_prior_m) / (stretch_odometry_m + params.calibration_prior_m);
      }
    }
    pinned = true;
    pinned_estimate = estimate;
    pinned_odometry = odometry;
    pinned_travel_m = odometry_travel_m;
    pinned_scan = result.scans_mapped;
  };

  // The pose graph's record of every mapped scan, and the odometry's motion since the last one.
  const bool refine = params.loop_closure.enabled && params.matcher == ScanMatcher::kWallSegments;
  std::vector<MappedScan> mapped;
  MappedScan since_scan;

  auto map_scan = [&]() {
    const LaserScan scan = SimulateLaserScan(truth, true_pose, params.laser, laser_rng);
    bool matched = params.matcher != ScanMatcher::kWallSegments || result.scans_mapped == 0;
    if (params.matcher == ScanMatcher::kWallSegments && result.scans_mapped > 0) {
      // The matched end points in the robot frame.
      ScanMatchParams m = params.matching;
      m.information_by_source = refine;
      const std::vector<Point2d> points = RobotFramePoints(scan, params.laser, m.beam_stride, m.max_range_m);
      // The gate widens with the travel since the last accepted match (odometry drifts meanwhile).
      m.max_correction_m += params.gate_growth_m_per_m * unmatched_m;
      m.max_correction_rad += params.gate_growth_rad_per_m * unmatched_m;
      const ScanMatch match = MatchScan(walls, points, estimate, m);
      if (match.accepted) {
        matched = true;
        since_scan.sources = match.sources;
        correction_sum_m += (match.pose.position_m - estimate.position_m).norm();
        estimate = match.pose;
        ++result.matches_accepted;
        unmatched_m = 0;
        if (params.calibrate_odometry && match.points_weakest >= params.calibration_min_points) learn_scale();
      }
    }
    if (params.matcher == ScanMatcher::kPclIcp && result.scans_mapped > 0) {
      // Scan-to-map ICP: the scan placed at the estimate against the wall surfaces mapped within
      // laser range, one surface point per 2 x 2 cells (surface points, not cell centres, so the
      // thinning adds no bias).
      auto target = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      const int radius_cells = static_cast<int>(params.icp_target_radius_m / res);
      if (const auto centre = truth.CellAt(estimate.position_m)) {
        const int r0 = std::max(0, centre->row - radius_cells) & ~1, c0 = std::max(0, centre->col - radius_cells) & ~1;
        const int r1 = std::min(grid.height(), centre->row + radius_cells), c1 = std::min(grid.width(), centre->col + radius_cells);
        for (int r = r0; r < r1; r += 2) {
          for (int c = c0; c < c1; c += 2) {
            for (int k = 0; k < 4; ++k) {
              const int rr = r + k / 2, cc = c + k % 2;
              if (rr >= grid.height() || cc >= grid.width()) continue;
              const std::size_t at = static_cast<std::size_t>(rr) * grid.width() + cc;
              if (grid.State(at) == OccupancyGrid::kOccupied && grid.HasHits(at)) {
                const Point2d p = grid.SurfacePoint(at);
                target->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
                break;
              }
            }
          }
        }
      }
      auto source = ScanCloud(scan, estimate, params.laser, 2);
      if (target->size() > 100 && source->size() > 50) {
        icp.setInputSource(source);
        icp.setInputTarget(target);
        // Coarse to fine: wide correspondences absorb the odometry error, narrow ones keep
        // points that found no wall of theirs out of the fit.
        pcl::PointCloud<pcl::PointXYZ> aligned;
        icp.setMaxCorrespondenceDistance(params.icp_max_correspondence_m);
        icp.align(aligned);
        Eigen::Matrix4f guess = icp.getFinalTransformation();
        icp.setMaxCorrespondenceDistance(params.icp_max_correspondence_m / 4);
        icp.align(aligned, guess);
        if (icp.hasConverged()) {
          const Eigen::Matrix4f m = icp.getFinalTransformation();
          const double yaw = std::atan2(m(1, 0), m(0, 0));
          const Point2d shift(m(0, 3), m(1, 3));
          // A 2-D rigid correction about the map origin, applied to the estimate.
          const double cy = std::cos(yaw), sy = std::sin(yaw);
          const Point2d p = estimate.position_m;
          const Point2d corrected(cy * p.x() - sy * p.y() + shift.x(), sy * p.x() + cy * p.y() + shift.y());
          // Mean squared distance of the scan points that found a wall within 0.3 m.
          const double fitness = icp.getFitnessScore(0.09);
          if ((corrected - p).norm() < params.icp_max_shift_m && std::abs(yaw) < params.icp_max_turn_rad && fitness < 0.01) {
            estimate.position_m = corrected;
            estimate.yaw_rad = WrapAngle(estimate.yaw_rad + yaw);
            ++result.matches_accepted;
          }
        }
      }
    }
    grid.Integrate(scan, estimate, result.scans_mapped);
    if (refine) {
      since_scan.scan = scan;
      since_scan.odometry = odometry;
      since_scan.travel_m = odometry_travel_m;
      since_scan.online = estimate;
      mapped.push_back(std::move(since_scan));
      since_scan = MappedScan{};
    }
    // A scan whose match was rejected draws no walls to match against (DiscoveryParams::
    // unmatched_walls_after_m), until the robot has driven that far without a match.
    if (matched || unmatched_m >= params.unmatched_walls_after_m) {
      AddScanToWallMap(walls, scan.ranges_m, estimate, -params.laser.fov_rad / 2, params.laser.AngleStepRad(),
                       params.mapping_beam_stride, 0.1, result.scans_mapped);
    }
    ++result.scans_mapped;
    mark_visited(estimate.position_m);
    result.true_path.push_back({t, true_pose});
    result.estimated_path.push_back({t, estimate});
    result.odometry_path.push_back({t, odometry});
    const double error = (estimate.position_m - true_pose.position_m).norm();
    pose_error_sum += error;
    result.pose_error_max_m = std::max(result.pose_error_max_m, error);
    last_scan_odometry = odometry;
  };

  // One control step at speed v (negative: reversing) and turn rate omega.
  auto drive = [&](double v, double omega) -> bool {
    const double dt = params.control_period_s;
    Pose2d next = true_pose;
    next.yaw_rad = WrapAngle(true_pose.yaw_rad + omega * dt);
    next.position_m += v * dt * Point2d(std::cos(true_pose.yaw_rad + omega * dt / 2), std::sin(true_pose.yaw_rad + omega * dt / 2));
    // Bumper: a move into contact stops; turning in place, and moving out of a contact, are allowed.
    const double bumper_m = params.robot_radius_m * 0.8;
    const int contacts = Contacts(truth, next.position_m, bumper_m);
    if (contacts > 0 && v != 0 && contacts >= Contacts(truth, true_pose.position_m, bumper_m)) {
      // The obstacle is just ahead of the bumper (behind it, reversing), in the robot's own estimate.
      mark_bump(estimate.position_m + std::copysign(params.robot_radius_m + 0.5 * params.planning_cell_m, v) *
                                          Point2d(std::cos(estimate.yaw_rad), std::sin(estimate.yaw_rad)));
      return false;
    }
    const Pose2d odometry_next = SampleOdometry(true_pose, next, odometry, params.odometry, odometry_rng);
    Pose2d moved = RelativePose(odometry, odometry_next);
    moved.position_m *= odometry_scale;
    estimate = ComposePoses(estimate, moved);
    // What the robot decides from (the gate's growth, when to scan, when to replan) is its own
    // odometry's reading of the motion, never the true one.
    const double moved_m = (odometry_next.position_m - odometry.position_m).norm();
    {
      // The motion model's variance of this step (OdometryParams' alphas).
      const double turned = std::abs(WrapAngle(odometry_next.yaw_rad - odometry.yaw_rad));
      const OdometryParams& od = params.odometry;
      since_scan.moved_m += moved_m;
      since_scan.turned_rad += turned;
      since_scan.variance_m2 += od.translation_from_translation * moved_m * moved_m +
                                od.translation_from_rotation * turned * turned;
      since_scan.variance_rad2 += od.rotation_from_rotation * turned * turned +
                                  od.rotation_from_translation * moved_m * moved_m;
    }
    odometry = odometry_next;
    result.path_length_m += (next.position_m - true_pose.position_m).norm();
    odometry_travel_m += moved_m;
    unmatched_m += moved_m;
    true_pose = next;
    t += dt;
    if ((odometry.position_m - last_scan_odometry.position_m).norm() >= params.scan_every_m ||
        std::abs(WrapAngle(odometry.yaw_rad - last_scan_odometry.yaw_rad)) >= params.scan_every_rad) {
      map_scan();
    }
    return true;
  };
  // One control step toward `goal` (map frame, estimated): turn in place when far off heading.
  auto step_towards = [&](const Point2d& goal) -> bool {
    const Point2d to = goal - estimate.position_m;
    const double heading_error = WrapAngle(std::atan2(to.y(), to.x()) - estimate.yaw_rad);
    const double omega = std::clamp(2.0 * heading_error, -params.turn_rate_radps, params.turn_rate_radps);
    const double v = std::abs(heading_error) < 0.35 ? std::min(params.speed_mps, to.norm() / params.control_period_s) : 0.0;
    return drive(v, omega);
  };

  map_scan();
  // A first look around: one full turn in place.
  for (double turned = 0; turned < 2 * M_PI; turned += params.turn_rate_radps * params.control_period_s) {
    step_towards(estimate.position_m + Point2d(std::cos(estimate.yaw_rad + 1.0), std::sin(estimate.yaw_rad + 1.0)));
  }
  int failures = 0;
  while (t < params.max_time_s) {
    PlanningGrid planning = BuildPlanningGrid(grid, truth, params, visited, bumped);
    auto from = NearestTraversable(planning, estimate.position_m);
    std::vector<Point2d> path;
    if (from) path = PathToNearestFrontier(planning, *from);
    if (path.empty()) {
      // Trapped (a door narrowed by a stray hit, or entered at the clearance's edge): try again
      // without the margin before calling the floor explored.
      DiscoveryParams tight = params;
      tight.clearance_margin_m = 0;
      planning = BuildPlanningGrid(grid, truth, tight, visited, bumped);
      from = NearestTraversable(planning, estimate.position_m);
      if (from) path = PathToNearestFrontier(planning, *from);
    }
    if (path.empty()) {
      result.complete = true;
      break;
    }
    // Follow the path for replan_every_m, or to its end.
    const double travelled_at_start = odometry_travel_m;
    bool blocked = false;
    for (std::size_t k = path.size() > 1 ? 1 : 0; k < path.size() && !blocked; ++k) {
      int steps = 0;
      while ((path[k] - estimate.position_m).norm() > 0.5 * planning.cell_m && t < params.max_time_s) {
        if (!step_towards(path[k]) || ++steps > 400) {
          blocked = true;
          break;
        }
      }
      if (odometry_travel_m - travelled_at_start >= params.replan_every_m) break;
    }
    if (!blocked) {
      failures = 0;
    } else {
      // Back off, turn away a little and replan; the map fills in meanwhile. After a few failures
      // in a row the frontier the path led to is given up (marked as visited); many end the
      // exploration (the robot cannot get anywhere).
      if (++failures > params.max_consecutive_failures) break;
      if (failures >= params.abandon_frontier_after_failures) mark_visited(path.back());
      // By the odometry's reading of the distance; at most twice the steps it needs, as a guard.
      const double reversed_at = odometry_travel_m;
      const double reverse_mps = 0.5 * params.speed_mps;
      const int max_steps = 2 * static_cast<int>(std::ceil(params.backoff_m / (reverse_mps * params.control_period_s)));
      for (int k = 0; k < max_steps && odometry_travel_m - reversed_at < params.backoff_m; ++k) {
        if (!drive(-reverse_mps, 0.0)) break;
      }
      const Point2d back = estimate.position_m - 0.3 * Point2d(std::cos(estimate.yaw_rad), std::sin(estimate.yaw_rad));
      for (int k = 0; k < 10; ++k) step_towards(back);
    }
  }
  result.time_s = t;
  result.map = grid.ToMap(truth);
  result.online_map = result.map;
  result.agreement = result.online_agreement = CompareMaps(result.map, truth);
  result.online_pose_error_mean_m = result.scans_mapped ? pose_error_sum / result.scans_mapped : 0.0;
  result.graph_odometry_scale = odometry_scale;  // unless the graph estimates it
  if (refine && mapped.size() > 1) {
    const PoseGraphRefinement refined = RefineWithPoseGraph(mapped, odometry_scale, params);
    result.loop_closures = refined.closures;
    result.loop_closures_dropped = refined.closures_dropped;
    result.heading_axes_rad = refined.axes_rad;
    result.heading_axis_share = refined.axis_share;
    result.heading_measurements = refined.headings;
    result.graph_odometry_scale = odometry_scale * refined.scale;
    // Every scan mapped once more, at its optimised pose.
    LogOddsGrid remapped(truth, params);
    pose_error_sum = 0;
    result.pose_error_max_m = 0;
    double shift_sum = 0;
    for (std::size_t k = 0; k < mapped.size(); ++k) {
      remapped.Integrate(mapped[k].scan, refined.poses[k], static_cast<int>(k));
      shift_sum += (refined.poses[k].position_m - mapped[k].online.position_m).norm();
      result.estimated_path[k].pose = refined.poses[k];
      const double error = (refined.poses[k].position_m - result.true_path[k].pose.position_m).norm();
      pose_error_sum += error;
      result.pose_error_max_m = std::max(result.pose_error_max_m, error);
    }
    result.pose_graph_shift_mean_m = shift_sum / static_cast<double>(mapped.size());
    result.map = remapped.ToMap(truth);
    result.agreement = CompareMaps(result.map, truth);
  }
  result.pose_error_mean_m = result.scans_mapped ? pose_error_sum / result.scans_mapped : 0.0;
  if (result.true_path.size() >= 2) {
    result.alignment = AlignTrajectory(result.estimated_path, result.true_path);
    double aligned_sum = 0;
    for (std::size_t k = 0; k < result.true_path.size(); ++k) {
      aligned_sum += (result.alignment.Apply(result.estimated_path[k].pose.position_m) -
                      result.true_path[k].pose.position_m).norm();
    }
    result.aligned_pose_error_mean_m = aligned_sum / static_cast<double>(result.true_path.size());
    result.aligned_agreement = CompareMaps(TransformMap(result.map, result.alignment), truth);
  } else {
    result.aligned_agreement = result.agreement;
  }
  result.odometry_error_final_m = (odometry.position_m - true_pose.position_m).norm();
  result.odometry_scale = odometry_scale;
  result.match_correction_mean_m = result.matches_accepted ? correction_sum_m / result.matches_accepted : 0.0;
  return result;
}

}  // namespace auf::robot
