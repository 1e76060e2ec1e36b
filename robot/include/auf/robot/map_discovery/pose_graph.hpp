#pragma once
/// \file
/// A 2-D pose graph (Lu and Milios 1997, in the formulation of Grisetti, Kuemmerle, Stachniss and
/// Burgard, "A tutorial on graph-based SLAM", 2010): nodes are robot poses, edges relative-pose
/// measurements with their information matrices, and the poses that explain every edge best are
/// found by Levenberg-Marquardt on the sparse normal equations (Eigen's sparse Cholesky). Edges
/// may be robust (Huber on the Mahalanobis distance), so that a false loop closure pulls with a
/// bounded force. Heading priors are unary: an absolute measurement of one node's heading (a wall
/// along a known axis of the building). The first node is held fixed (the gauge).
///
/// Optionally the graph also estimates one odometry scale s: the translations of the edges marked
/// `scaled` (wheel odometry) are measured as s times their recorded value, s with a Gaussian
/// prior. A wheel radius error is one systematic factor on every step; as independent noise per
/// edge it would be averaged away over a long drive, and the graph would hold the whole path to
/// a length that no scan match can pull back.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf::robot {

/// X_a^-1 X_b, and X_a X_b, for poses as rigid motions of the plane.
Pose2d RelativePose(const Pose2d& a, const Pose2d& b);
Pose2d ComposePoses(const Pose2d& a, const Pose2d& b);

/// `information` on (x, y, yaw) without what it says along the position direction it pins least,
/// when that direction's information (the heading free) is below `weak_fraction` of the
/// strongest's: Omega - Omega w w^T Omega / (w^T Omega w) for w that direction, which holds no
/// information along w and all the rest. Otherwise, or for fraction 0, `information` unchanged.
Eigen::Matrix3d DropWeakPositionDirection(const Eigen::Matrix3d& information, double weak_fraction);

struct PoseGraphEdge {
  int from = 0, to = 0;
  Pose2d measured;                 ///< The pose of `to` in the frame of `from`.
  /// Inverse covariance of the measurement, on (x, y, yaw) in the frame of the measured pose
  /// (the error is t2v(Z^-1 X_from^-1 X_to)). Must be symmetric positive semi-definite.
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  /// Huber threshold on the Mahalanobis distance sqrt(e^T Omega e); 0: quadratic.
  double huber = 0;
  /// The measured translation is the graph's odometry scale times `measured.position_m`
  /// (PoseGraph::EstimateScale; without it the scale is 1).
  bool scaled = false;
};

/// An absolute measurement of a node's heading; the error is the wrapped difference.
struct PoseGraphHeading {
  int node = 0;
  double yaw_rad = 0;
  double information = 1;          ///< Inverse variance, 1 / rad^2.
  double huber = 0;                ///< As PoseGraphEdge::huber.
};

struct PoseGraphParams {
  int max_iterations = 50;
  double relative_tolerance = 1e-9;     ///< Stop when the cost falls by less than this share.
  double initial_damping = 1e-4;        ///< Levenberg-Marquardt lambda, relative to H's diagonal.
  void Validate() const;                ///< Throws ConfigError naming the field.
};

struct PoseGraphSummary {
  int iterations = 0;
  double initial_cost = 0;              ///< Sum of the edges' (robust) squared Mahalanobis distances, halved.
  double final_cost = 0;
  bool converged = false;
};

class PoseGraph {
 public:
  /// Returns the node's index.
  int AddNode(const Pose2d& initial);
  /// \throws InputError for an edge naming a missing node or a non-finite value.
  void AddEdge(const PoseGraphEdge& edge);
  /// \throws InputError for a missing node or a non-finite or negative value.
  void AddHeading(const PoseGraphHeading& heading);
  /// Estimates the scale of the `scaled` edges as a variable, with prior mean `prior` and standard
  /// deviation `sigma` (both dimensionless), starting at `start` (the prior when not given).
  /// \throws InputError unless all are finite and > 0.
  void EstimateScale(double prior, double sigma, std::optional<double> start = std::nullopt);
  bool estimates_scale() const { return scale_sigma_ > 0; }
  double scale() const { return scale_; }  ///< The scale of the `scaled` edges (1 unless estimated).
  double scale_prior() const { return scale_prior_; }
  double scale_sigma() const { return scale_sigma_; }  ///< 0: the scale is not estimated.
  PoseGraphSummary Optimize(const PoseGraphParams& params = {});
  double Cost() const;
  const std::vector<Pose2d>& poses() const { return poses_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  const std::vector<PoseGraphHeading>& headings() const { return headings_; }
  /// The edge's error, t2v(Z^-1 X_from^-1 X_to), at the current poses.
  Eigen::Vector3d Error(const PoseGraphEdge& edge) const;

 private:
  double CostAt(const std::vector<Pose2d>& poses, double scale) const;
  std::vector<Pose2d> poses_;
  double scale_ = 1, scale_prior_ = 1, scale_sigma_ = 0;
  std::vector<PoseGraphEdge> edges_;
  std::vector<PoseGraphHeading> headings_;
};

}  // namespace auf::robot
