#pragma once
/// \file
/// Scan-to-map matching, point to line: the scan's end points are moved onto the mapped wall
/// segments by robust Gauss-Newton, after a correlative search in heading (Olson 2009). A weak prior towards
/// the odometry guess decides the directions the walls leave free (along a bare corridor), where
/// point-to-point ICP would stick to wherever its nearest neighbours happen to pull.

#include <Eigen/Core>
#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf::robot {

struct ScanMatchParams {
  int beam_stride = 2;                  ///< Every n-th beam is matched (3 drifted more on the default floors).
  double max_range_m = 30.0;            ///< Longer beams are not matched.
  double outlier_m = 0.30;              ///< End points farther than this from a mapped wall are ignored (new space).
  double huber_m = 0.03;                ///< Robust kernel: quadratic inside, linear beyond.
  double point_sigma_m = 0.03;          ///< End point uncertainty, weighs the points against the prior.
  /// Odometry guess uncertainty per scan (0.4 m of travel: about 2 cm and 0.01 rad for the
  /// P3-DX model), position and heading. Looser (0.1 m) lets a corridor's doors pull scans.
  double prior_sigma_m = 0.03;
  double prior_sigma_rad = 0.02;
  /// Correlative search half-width in heading, and in x and y, before Gauss-Newton. The heading
  /// search is on: the odometry's heading after a 0.4 rad turn is off by up to 0.065 rad (3.5
  /// sigma of the P3-DX model), which puts far end points beyond outlier_m, and Gauss-Newton then
  /// either rejects the scan or settles in a wrong minimum that the map inherits. Heading is
  /// defined by any two walls, so the search cannot wander. The x/y search stays off: it scores
  /// without the prior, so along a bare corridor it picks a lattice point by noise.
  double search_yaw_rad = 0.12;
  double search_yaw_step_rad = 0.005;
  double search_xy_m = 0.0;
  double search_xy_step_m = 0.05;
  int search_point_stride = 1;          ///< The correlative search scores every n-th end point.
  bool information_by_source = false;   ///< Fill ScanMatch::sources.
  int iterations = 15;                  ///< Gauss-Newton iterations at most.
  double min_inlier_fraction = 0.35;    ///< Fewer matched points: the match is rejected.
  /// A position direction the walls pin by fewer end points than this (information times
  /// point_sigma_m^2, the heading marginalised) is degenerate: the correction along it is
  /// dropped and the odometry's guess kept there (solution remapping, Zhang, Kaess and Singh,
  /// ICRA 2016). Off by default. On 6F seed 2 a corridor into the open square, pinned along by
  /// 3-10 points, took 5-12 cm along-track corrections scan after scan and slid the estimate
  /// 0.9 m in 10 m; at 15 points that slide and another went (6F walls right 0.64 -> 0.69 over
  /// seeds 1-6), but 3F's corridors lost their door frames' along-track pull (3F 0.70 -> 0.55).
  double degenerate_min_points = 0.0;
  /// Corrections beyond these are rejected as false matches (a corridor's repeated doors can pull
  /// a scan by a door pitch). One scan's odometry error is about 1.5 cm and 0.02 rad (1 sigma):
  /// 0.06 m is 4 sigma; the heading gate matches the search.
  double max_correction_m = 0.06;
  double max_correction_rad = 0.12;
  /// Larger shifts, up to relocalize_max_m, are taken only from a clear match: most points on
  /// mapped walls and close to them (a return to mapped space after drift). With a single
  /// 0.15 m gate the default floors took false 0.1-0.2 m corrections near corners.
  double relocalize_max_m = 0.4;
  double relocalize_inlier_fraction = 0.8;
  double relocalize_rms_m = 0.03;
  /// ...and pinned along its own direction by at least this many end points' worth of wall (the
  /// information along the correction, heading marginalised, times point_sigma_m^2). A bare
  /// corridor pins the position across it but only by a few door frames along it: on 3F three
  /// clear-looking matches in a row slid the estimate 0.5 m along a corridor with 5.5-6.9 points
  /// along their corrections, while the large corrections that helped had 19-190. Over fresh
  /// seeds 1-6 per default floor it acted on 2 of 12 runs (6F: walls right 37 -> 54 % and
  /// 37.5 -> 40 %), and on 3F seed 11 it stopped that slide (walls 50 -> 70 %).
  double relocalize_min_points_along = 10.0;
  void Validate() const;                ///< Throws ConfigError naming the field.
};

/// The mapped walls as short line segments between neighbouring beam end points of the scans
/// mapped so far, bucketed on a coarse grid. Matching a point against the segment nearest to it is
/// point-to-line matching (PL-ICP, Censi 2008) against the map rather than the last scan: it
/// neither snaps a scan's beams onto the beams that mapped a wall (the bias of point-to-point
/// matching to sparse end points, a fraction of the beam step in heading on every scan) nor
/// inherits the occupancy grid's half-cell quantisation, which ratchets a map built from its own
/// matches towards the robot.
class WallMap {
 public:
  /// Covers [origin, origin + size]; each bucket keeps its first `segments_per_bucket` segments
  /// (the map is anchored by the early, well-localised views).
  WallMap(const Point2d& origin_m, const Point2d& size_m, double bucket_m = 0.25, int segments_per_bucket = 6);

  /// Adds the segment a-b (map frame), seen from `viewpoint`, to the buckets it crosses that are
  /// not yet full. `source` names the scan it came from (ScanMatch::sources).
  void Add(const Point2d& a, const Point2d& b, const Point2d& viewpoint, int source = -1);

  /// How far a point, seen from `viewpoint`, lies from the nearest segment within reach that faces
  /// the viewpoint (the two faces of a thin wall are a few centimetres apart, and matching a point
  /// to the face it cannot see pulls the scan by the wall's thickness): the signed distance to its
  /// line (the segment's normal as the derivative), and the Euclidean distance to the segment.
  struct Residual {
    bool valid = false;     ///< False when no segment lies within a bucket of the point.
    double value_m = 0;
    Point2d direction;
    double distance_m = 0;
    int source = -1;        ///< The nearest segment's source.
  };
  Residual ResidualAt(const Point2d& p, const Point2d& viewpoint) const;
  std::size_t segment_count() const { return segments_.size(); }
  bool empty() const { return segments_.empty(); }

 private:
  struct Segment {
    Point2d a, b, normal;  ///< The normal points to the side the segment was seen from.
    int source = -1;
  };
  int w_ = 0, h_ = 0, per_bucket_ = 0;
  double bucket_m_ = 0;
  Point2d origin_;
  std::vector<Segment> segments_;
  std::vector<int> buckets_;        ///< per_bucket_ slots per bucket, -1 when free.
};

/// The segments a scan adds to a wall map: between consecutive returns (every `beam_stride`-th
/// beam) that lie on one surface, i.e. closer than `max_gap_m` plus the beam spacing at their
/// range and not viewed at a grazing angle.
void AddScanToWallMap(WallMap& walls, const std::vector<float>& ranges_m, const Pose2d& pose, double first_angle_rad,
                      double angle_step_rad, int beam_stride, double max_gap_m = 0.1, int source = -1);

struct ScanMatch {
  Pose2d pose;                   ///< The corrected pose (the guess when rejected).
  bool accepted = false;
  double inlier_fraction = 0;    ///< Matched end points within outlier_m of a wall.
  double rms_m = 0;              ///< RMS distance of the inliers to the wall surfaces.
  double points_along_correction = 0;  ///< How firmly the walls pin the correction's direction, in end points.
  double points_weakest = 0;     ///< ...and the position's least pinned direction, in end points.
  /// The end points' information on (x, y, yaw) in the map frame at the result, without the
  /// prior (Huber-weighted Gauss-Newton Hessian, end points at point_sigma_m).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  /// With ScanMatchParams::information_by_source: that information split by the source of the
  /// segments the end points matched (WallMap::Add), most points first. A pose graph turns each
  /// into an edge from the scan that drew those walls.
  struct Source {
    int source = -1;
    int points = 0;
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  };
  std::vector<Source> sources;
  int iterations = 0;
};

/// Matches end points given in the robot frame (metres) against `walls`, starting from `guess`.
ScanMatch MatchScan(const WallMap& walls, const std::vector<Point2d>& points_robot, const Pose2d& guess,
                    const ScanMatchParams& params);

}  // namespace auf::robot
