#include "auf/robot/map_discovery/pose_graph.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <string>

#include "auf/core/error.hpp"
#include "auf/robot/map_discovery/laser.hpp"

namespace auf::robot {

Pose2d ComposePoses(const Pose2d& a, const Pose2d& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.position_m + Point2d(c * b.position_m.x() - s * b.position_m.y(), s * b.position_m.x() + c * b.position_m.y()),
          WrapAngle(a.yaw_rad + b.yaw_rad)};
}

Pose2d RelativePose(const Pose2d& a, const Pose2d& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  const Point2d d = b.position_m - a.position_m;
  return {Point2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y()), WrapAngle(b.yaw_rad - a.yaw_rad)};
}

Eigen::Matrix3d DropWeakPositionDirection(const Eigen::Matrix3d& information, double weak_fraction) {
  const double yaw = information(2, 2);
  if (!(yaw > 0)) return information;
  // The position's information with the heading marginalised out.
  const Eigen::Matrix2d position =
      information.topLeftCorner<2, 2>() - information.topRightCorner<2, 1>() * information.bottomLeftCorner<1, 2>() / yaw;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(position);
  const double weak = eigen.eigenvalues()(0), strong = eigen.eigenvalues()(1);
  if (!(strong > 0) || weak >= weak_fraction * strong) return information;
  const Eigen::Vector3d w(eigen.eigenvectors()(0, 0), eigen.eigenvectors()(1, 0), 0.0);
  const Eigen::Vector3d omega_w = information * w;
  const double along = w.dot(omega_w);
  if (!(along > 0)) return information;
  return information - omega_w * omega_w.transpose() / along;
}

void PoseGraphParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("PoseGraphParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  require(relative_tolerance >= 0, "relative_tolerance", relative_tolerance, "must be >= 0");
  require(initial_damping > 0, "initial_damping", initial_damping, "must be > 0");
}

int PoseGraph::AddNode(const Pose2d& initial) {
  if (!initial.position_m.allFinite() || !std::isfinite(initial.yaw_rad)) {
    throw InputError("<pose graph>", 0, "node " + std::to_string(poses_.size()), "is not finite");
  }
  poses_.push_back(initial);
  return static_cast<int>(poses_.size()) - 1;
}

void PoseGraph::AddEdge(const PoseGraphEdge& edge) {
  const std::string name = "edge " + std::to_string(edges_.size());
  const int n = static_cast<int>(poses_.size());
  if (edge.from < 0 || edge.to < 0 || edge.from >= n || edge.to >= n || edge.from == edge.to) {
    throw InputError("<pose graph>", 0, name,
                     "joins nodes " + std::to_string(edge.from) + " and " + std::to_string(edge.to) + " of " +
                         std::to_string(n) + ": must be two different existing nodes");
  }
  if (!edge.measured.position_m.allFinite() || !std::isfinite(edge.measured.yaw_rad) || !edge.information.allFinite() ||
      !std::isfinite(edge.huber) || edge.huber < 0) {
    throw InputError("<pose graph>", 0, name, "has a non-finite measurement, information or Huber threshold");
  }
  edges_.push_back(edge);
}

void PoseGraph::AddHeading(const PoseGraphHeading& heading) {
  const std::string name = "heading " + std::to_string(headings_.size());
  if (heading.node < 0 || heading.node >= static_cast<int>(poses_.size())) {
    throw InputError("<pose graph>", 0, name,
                     "names node " + std::to_string(heading.node) + " of " + std::to_string(poses_.size()));
  }
  if (!std::isfinite(heading.yaw_rad) || !std::isfinite(heading.information) || heading.information < 0 ||
      !std::isfinite(heading.huber) || heading.huber < 0) {
    throw InputError("<pose graph>", 0, name, "has a non-finite or negative measurement, information or Huber threshold");
  }
  headings_.push_back(heading);
}

void PoseGraph::EstimateScale(double prior, double sigma, std::optional<double> start) {
  const double from = start.value_or(prior);
  if (!std::isfinite(prior) || !std::isfinite(sigma) || !std::isfinite(from) || prior <= 0 || sigma <= 0 || from <= 0) {
    throw InputError("<pose graph>", 0, "scale prior",
                     "= " + std::to_string(prior) + " +- " + std::to_string(sigma) + " from " + std::to_string(from) +
                         ": all must be finite and > 0");
  }
  scale_prior_ = prior;
  scale_sigma_ = sigma;
  scale_ = from;
}

namespace {

// Error and Jacobians of an edge (Grisetti et al. 2010, eq. 30-31, the yaw wrapped).
struct Linearised {
  Eigen::Vector3d error;
  Eigen::Matrix3d a, b;  // d error / d x_from, d error / d x_to
};

Linearised Linearise(const Pose2d& xi, const Pose2d& xj, const Pose2d& z) {
  const double ci = std::cos(xi.yaw_rad), si = std::sin(xi.yaw_rad);
  const double cz = std::cos(z.yaw_rad), sz = std::sin(z.yaw_rad);
  Eigen::Matrix2d ri_t, rz_t, dri_t;
  ri_t << ci, si, -si, ci;
  rz_t << cz, sz, -sz, cz;
  dri_t << -si, ci, -ci, -si;
  const Eigen::Vector2d d = xj.position_m - xi.position_m;
  Linearised out;
  out.error.head<2>() = rz_t * (ri_t * d - z.position_m);
  out.error(2) = WrapAngle(xj.yaw_rad - xi.yaw_rad - z.yaw_rad);
  out.a.setZero();
  out.b.setZero();
  out.a.topLeftCorner<2, 2>() = -rz_t * ri_t;
  out.a.topRightCorner<2, 1>() = rz_t * dri_t * d;
  out.a(2, 2) = -1;
  out.b.topLeftCorner<2, 2>() = rz_t * ri_t;
  out.b(2, 2) = 1;
  return out;
}

// The edge's measurement at odometry scale `scale`.
Pose2d Measured(const PoseGraphEdge& edge, double scale) {
  if (!edge.scaled) return edge.measured;
  return {edge.measured.position_m * scale, edge.measured.yaw_rad};
}

// d error / d scale of a scaled edge: the translation's part, -Rz^T t (Rz from the yaw, which
// the scale leaves alone).
Eigen::Vector3d ScaleJacobian(const PoseGraphEdge& edge) {
  const double cz = std::cos(edge.measured.yaw_rad), sz = std::sin(edge.measured.yaw_rad);
  const Eigen::Vector2d& t = edge.measured.position_m;
  return {-(cz * t.x() + sz * t.y()), -(-sz * t.x() + cz * t.y()), 0.0};
}

// A heading prior's error at `poses`.
double HeadingError(const std::vector<Pose2d>& poses, const PoseGraphHeading& heading) {
  return WrapAngle(poses[static_cast<std::size_t>(heading.node)].yaw_rad - heading.yaw_rad);
}

// Robust cost of a squared Mahalanobis distance s, halved, and its IRLS weight.
double RobustCost(double s, double huber, double* weight) {
  if (huber <= 0 || s <= huber * huber) {
    if (weight) *weight = 1;
    return 0.5 * s;
  }
  const double d = std::sqrt(s);
  if (weight) *weight = huber / d;
  return 0.5 * (2 * huber * d - huber * huber);
}

}  // namespace

Eigen::Vector3d PoseGraph::Error(const PoseGraphEdge& edge) const {
  return Linearise(poses_[static_cast<std::size_t>(edge.from)], poses_[static_cast<std::size_t>(edge.to)],
                   Measured(edge, scale_))
      .error;
}

double PoseGraph::CostAt(const std::vector<Pose2d>& poses, double scale) const {
  double cost = 0;
  for (const PoseGraphEdge& e : edges_) {
    const Eigen::Vector3d error =
        Linearise(poses[static_cast<std::size_t>(e.from)], poses[static_cast<std::size_t>(e.to)], Measured(e, scale)).error;
    cost += RobustCost(error.dot(e.information * error), e.huber, nullptr);
  }
  if (estimates_scale()) cost += 0.5 * std::pow((scale - scale_prior_) / scale_sigma_, 2);
  for (const PoseGraphHeading& h : headings_) {
    const double error = HeadingError(poses, h);
    cost += RobustCost(error * error * h.information, h.huber, nullptr);
  }
  return cost;
}

double PoseGraph::Cost() const { return CostAt(poses_, scale_); }

PoseGraphSummary PoseGraph::Optimize(const PoseGraphParams& params) {
  params.Validate();
  PoseGraphSummary summary;
  summary.initial_cost = summary.final_cost = Cost();
  const int n = static_cast<int>(poses_.size());
  if (n < 2 || (edges_.empty() && headings_.empty())) {
    summary.converged = true;
    return summary;
  }
  // Node 0 is the gauge: its variables are left out, node k > 0 owns rows 3 (k - 1) ...; the
  // scale, when estimated, the last row.
  const int scale_row = 3 * (n - 1);
  const int size = scale_row + (estimates_scale() ? 1 : 0);
  auto offset = [](int node) { return 3 * (node - 1); };
  Eigen::SparseMatrix<double> h(size, size);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analysed = false;
  double lambda = params.initial_damping;
  double cost = summary.initial_cost;
  std::vector<Eigen::Triplet<double>> triplets;
  for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
    // Normal equations at the current poses, with each edge's IRLS weight.
    triplets.clear();
    Eigen::VectorXd b = Eigen::VectorXd::Zero(size);
    for (const PoseGraphEdge& e : edges_) {
      const Linearised l = Linearise(poses_[static_cast<std::size_t>(e.from)], poses_[static_cast<std::size_t>(e.to)],
                                     Measured(e, scale_));
      double weight = 1;
      RobustCost(l.error.dot(e.information * l.error), e.huber, &weight);
      const Eigen::Matrix3d omega = weight * e.information;
      const int nodes[2] = {e.from, e.to};
      const Eigen::Matrix3d* jacobians[2] = {&l.a, &l.b};
      for (int p = 0; p < 2; ++p) {
        if (nodes[p] == 0) continue;
        b.segment<3>(offset(nodes[p])) += jacobians[p]->transpose() * omega * l.error;
        for (int q = 0; q < 2; ++q) {
          if (nodes[q] == 0) continue;
          const Eigen::Matrix3d block = jacobians[p]->transpose() * omega * *jacobians[q];
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) triplets.emplace_back(offset(nodes[p]) + r, offset(nodes[q]) + c, block(r, c));
          }
        }
      }
      if (!e.scaled || !estimates_scale()) continue;
      const Eigen::Vector3d js = ScaleJacobian(e);
      const Eigen::Vector3d omega_js = omega * js;
      b(scale_row) += omega_js.dot(l.error);
      triplets.emplace_back(scale_row, scale_row, js.dot(omega_js));
      for (int p = 0; p < 2; ++p) {
        if (nodes[p] == 0) continue;
        const Eigen::Vector3d cross = jacobians[p]->transpose() * omega_js;
        for (int r = 0; r < 3; ++r) {
          triplets.emplace_back(offset(nodes[p]) + r, scale_row, cross(r));
          triplets.emplace_back(scale_row, offset(nodes[p]) + r, cross(r));
        }
      }
    }
    if (estimates_scale()) {
      const double information = 1 / (scale_sigma_ * scale_sigma_);
      b(scale_row) += information * (scale_ - scale_prior_);
      triplets.emplace_back(scale_row, scale_row, information);
    }
    for (const PoseGraphHeading& heading : headings_) {
      if (heading.node == 0) continue;  // the gauge
      const double error = HeadingError(poses_, heading);
      double weight = 1;
      RobustCost(error * error * heading.information, heading.huber, &weight);
      const int row = offset(heading.node) + 2;
      b(row) += weight * heading.information * error;
      triplets.emplace_back(row, row, weight * heading.information);
    }
    // A node that no edge reaches (other than through node 0) still needs a pivot.
    for (int k = 0; k < size; ++k) triplets.emplace_back(k, k, 0.0);
    h.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::VectorXd diagonal = h.diagonal();
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::SparseMatrix<double> damped = h;
      for (int k = 0; k < size; ++k) damped.coeffRef(k, k) += lambda * std::max(diagonal(k), 1e-9);
      if (!analysed) {
        solver.analyzePattern(damped);
        analysed = true;
      }
      solver.factorize(damped);
      if (solver.info() != Eigen::Success) {
        lambda *= 10;
        continue;
      }
      const Eigen::VectorXd step = -solver.solve(b);
      if (!step.allFinite()) {
        lambda *= 10;
        continue;
      }
      std::vector<Pose2d> trial = poses_;
      for (int k = 1; k < n; ++k) {
        trial[static_cast<std::size_t>(k)].position_m += step.segment<2>(offset(k));
        trial[static_cast<std::size_t>(k)].yaw_rad = WrapAngle(trial[static_cast<std::size_t>(k)].yaw_rad + step(offset(k) + 2));
      }
      const double trial_scale = estimates_scale() ? scale_ + step(scale_row) : scale_;
      if (!(trial_scale > 0)) {  // a step through zero: a damped step is shorter
        lambda *= 10;
        continue;
      }
      const double trial_cost = CostAt(trial, trial_scale);
      if (trial_cost <= cost) {
        const double fall = cost - trial_cost;
        poses_ = std::move(trial);
        scale_ = trial_scale;
        improved = true;
        lambda = std::max(lambda / 10, 1e-12);
        const bool small = fall <= params.relative_tolerance * std::max(cost, 1e-300);
        cost = trial_cost;
        summary.iterations = iteration + 1;
        if (small) {
          summary.converged = true;
          summary.final_cost = cost;
          return summary;
        }
      } else {
        lambda *= 10;
      }
    }
    summary.iterations = iteration + 1;
    if (!improved) {
      summary.converged = true;  // no step lowers the cost: a (local) minimum
      break;
    }
  }
  summary.final_cost = cost;
  return summary;
}

}  // namespace auf::robot
