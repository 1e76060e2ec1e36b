#include "auf/robot/map_discovery/scan_matcher.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <cstdlib>

#include "auf/core/error.hpp"
#include "auf/robot/map_discovery/laser.hpp"

namespace auf::robot {

void ScanMatchParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("ScanMatchParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(beam_stride >= 1, "beam_stride", beam_stride, "must be >= 1");
  require(max_range_m > 0, "max_range_m", max_range_m, "must be > 0");
  require(outlier_m > 0, "outlier_m", outlier_m, "must be > 0");
  require(huber_m > 0, "huber_m", huber_m, "must be > 0");
  require(point_sigma_m > 0, "point_sigma_m", point_sigma_m, "must be > 0");
  require(prior_sigma_m > 0, "prior_sigma_m", prior_sigma_m, "must be > 0");
  require(prior_sigma_rad > 0, "prior_sigma_rad", prior_sigma_rad, "must be > 0");
  require(search_xy_m >= 0 && search_xy_step_m > 0, "search_xy_m", search_xy_m, "must be >= 0 with a step > 0");
  require(search_yaw_rad >= 0 && search_yaw_step_rad > 0, "search_yaw_rad", search_yaw_rad,
          "must be >= 0 with a step > 0");
  require(search_point_stride >= 1, "search_point_stride", search_point_stride, "must be >= 1");
  require(iterations >= 1, "iterations", iterations, "must be >= 1");
  require(degenerate_min_points >= 0, "degenerate_min_points", degenerate_min_points, "must be >= 0");
  require(max_correction_m > 0, "max_correction_m", max_correction_m, "must be > 0");
  require(max_correction_rad > 0, "max_correction_rad", max_correction_rad, "must be > 0");
  require(relocalize_max_m >= 0, "relocalize_max_m", relocalize_max_m, "must be >= 0");
  require(relocalize_inlier_fraction >= 0 && relocalize_inlier_fraction <= 1, "relocalize_inlier_fraction",
          relocalize_inlier_fraction, "must be in [0, 1]");
  require(relocalize_rms_m > 0, "relocalize_rms_m", relocalize_rms_m, "must be > 0");
  require(relocalize_min_points_along >= 0, "relocalize_min_points_along", relocalize_min_points_along, "must be >= 0");
  require(min_inlier_fraction >= 0 && min_inlier_fraction <= 1, "min_inlier_fraction", min_inlier_fraction,
          "must be in [0, 1]");
}

WallMap::WallMap(const Point2d& origin_m, const Point2d& size_m, double bucket_m, int segments_per_bucket)
    : per_bucket_(segments_per_bucket), bucket_m_(bucket_m), origin_(origin_m) {
  AUF_CHECK(bucket_m > 0 && segments_per_bucket > 0) << "wall map: bucket " << bucket_m << " m, " << segments_per_bucket
                                                     << " segments per bucket";
  w_ = std::max(1, static_cast<int>(std::ceil(size_m.x() / bucket_m)));
  h_ = std::max(1, static_cast<int>(std::ceil(size_m.y() / bucket_m)));
  buckets_.assign(static_cast<std::size_t>(w_) * h_ * per_bucket_, -1);
}

void WallMap::Add(const Point2d& a, const Point2d& b, const Point2d& viewpoint, int source) {
  const Point2d t = b - a;
  if (t.norm() < 1e-6) return;
  Point2d n = Point2d(-t.y(), t.x()).normalized();
  if (n.dot(viewpoint - a) < 0) n = -n;
  const int c0 = static_cast<int>(std::floor((std::min(a.x(), b.x()) - origin_.x()) / bucket_m_));
  const int c1 = static_cast<int>(std::floor((std::max(a.x(), b.x()) - origin_.x()) / bucket_m_));
  const int r0 = static_cast<int>(std::floor((std::min(a.y(), b.y()) - origin_.y()) / bucket_m_));
  const int r1 = static_cast<int>(std::floor((std::max(a.y(), b.y()) - origin_.y()) / bucket_m_));
  int index = -1;
  for (int r = std::max(0, r0); r <= std::min(h_ - 1, r1); ++r) {
    for (int c = std::max(0, c0); c <= std::min(w_ - 1, c1); ++c) {
      int* slots = &buckets_[(static_cast<std::size_t>(r) * w_ + c) * per_bucket_];
      for (int k = 0; k < per_bucket_; ++k) {
        if (slots[k] >= 0) continue;
        if (index < 0) {
          index = static_cast<int>(segments_.size());
          segments_.push_back({a, b, n, source});
        }
        slots[k] = index;
        break;
      }
    }
  }
}

WallMap::Residual WallMap::ResidualAt(const Point2d& p, const Point2d& viewpoint) const {
  Residual out;
  const int c0 = static_cast<int>(std::floor((p.x() - origin_.x()) / bucket_m_));
  const int r0 = static_cast<int>(std::floor((p.y() - origin_.y()) / bucket_m_));
  double best = 1e300;
  const Segment* nearest = nullptr;
  for (int r = std::max(0, r0 - 1); r <= std::min(h_ - 1, r0 + 1); ++r) {
    for (int c = std::max(0, c0 - 1); c <= std::min(w_ - 1, c0 + 1); ++c) {
      const int* slots = &buckets_[(static_cast<std::size_t>(r) * w_ + c) * per_bucket_];
      for (int k = 0; k < per_bucket_ && slots[k] >= 0; ++k) {
        const Segment& s = segments_[static_cast<std::size_t>(slots[k])];
        if (s.normal.dot(viewpoint - p) <= 0) continue;  // the far face
        const Point2d t = s.b - s.a;
        const double u = std::clamp((p - s.a).dot(t) / t.squaredNorm(), 0.0, 1.0);
        const double d2 = (p - (s.a + u * t)).squaredNorm();
        if (d2 < best) {
          best = d2;
          nearest = &s;
        }
      }
    }
  }
  if (!nearest) return out;
  out.valid = true;
  out.distance_m = std::sqrt(best);
  out.value_m = nearest->normal.dot(p - nearest->a);
  out.direction = nearest->normal;
  out.source = nearest->source;
  return out;
}

void AddScanToWallMap(WallMap& walls, const std::vector<float>& ranges_m, const Pose2d& pose, double first_angle_rad,
                      double angle_step_rad, int beam_stride, double max_gap_m, int source) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  auto end_point = [&](std::size_t k) {
    const double angle = first_angle_rad + static_cast<double>(k) * angle_step_rad;
    const Point2d q(ranges_m[k] * std::cos(angle), ranges_m[k] * std::sin(angle));
    return Point2d(pose.position_m + Point2d(c * q.x() - s * q.y(), s * q.x() + c * q.y()));
  };
  const auto stride = static_cast<std::size_t>(beam_stride);
  for (std::size_t k = 0; k + stride < ranges_m.size(); k += stride) {
    const double r0 = ranges_m[k], r1 = ranges_m[k + stride];
    if (r0 <= 0 || r1 <= 0) continue;
    const Point2d a = end_point(k), b = end_point(k + stride);
    const double spacing = std::max(r0, r1) * angle_step_rad * beam_stride;
    const double length = (b - a).norm();
    if (length > max_gap_m + 2 * spacing) continue;  // a depth step: two surfaces
    // Grazing views (the segment nearly along the beam) place a wall badly.
    const Point2d beam = (0.5 * (a + b) - pose.position_m).normalized();
    if (length > 0 && std::abs(beam.dot((b - a) / length)) > 0.97) continue;
    walls.Add(a, b, pose.position_m, source);
  }
}

namespace {

// Correlative score of a pose: a Gaussian of the wall distance, summed over the points.
double Score(const WallMap& walls, const std::vector<Point2d>& points, const Pose2d& pose, double sigma_m, int stride) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  double score = 0;
  for (std::size_t k = 0; k < points.size(); k += static_cast<std::size_t>(stride)) {
    const Point2d& q = points[k];
    const Point2d p = pose.position_m + Point2d(c * q.x() - s * q.y(), s * q.x() + c * q.y());
    const WallMap::Residual residual = walls.ResidualAt(p, pose.position_m);
    if (!residual.valid) continue;
    const double r = residual.distance_m;
    score += std::exp(-0.5 * r * r / (sigma_m * sigma_m));
  }
  return score;
}

}  // namespace

ScanMatch MatchScan(const WallMap& walls, const std::vector<Point2d>& points_robot, const Pose2d& guess,
                    const ScanMatchParams& params) {
  ScanMatch out;
  out.pose = guess;
  if (walls.empty() || points_robot.empty()) return out;
  // 1. Correlative search on a coarse lattice around the guess.
  // Strictly better scores only, so ties keep the guess.
  Pose2d best = guess;
  double best_score = Score(walls, points_robot, guess, params.outlier_m / 3, params.search_point_stride);
  const int nyaw = static_cast<int>(std::floor(params.search_yaw_rad / params.search_yaw_step_rad));
  const int nxy = static_cast<int>(std::floor(params.search_xy_m / params.search_xy_step_m));
  for (int k = -nyaw; k <= nyaw; ++k) {
    for (int i = -nxy; i <= nxy; ++i) {
      for (int j = -nxy; j <= nxy; ++j) {
        const Pose2d candidate{guess.position_m + params.search_xy_step_m * Point2d(i, j),
                               WrapAngle(guess.yaw_rad + k * params.search_yaw_step_rad)};
        const double score = Score(walls, points_robot, candidate, params.outlier_m / 3, params.search_point_stride);
        if (score > best_score) {
          best_score = score;
          best = candidate;
        }
      }
    }
  }
  // 2. Robust Gauss-Newton on the surface distance, with the odometry prior.
  Eigen::Vector3d x(best.position_m.x(), best.position_m.y(), best.yaw_rad);
  const Eigen::Vector3d prior(guess.position_m.x(), guess.position_m.y(), guess.yaw_rad);
  const double wp = 1.0 / (params.point_sigma_m * params.point_sigma_m);
  const Eigen::Vector3d prior_weight(1.0 / (params.prior_sigma_m * params.prior_sigma_m),
                                     1.0 / (params.prior_sigma_m * params.prior_sigma_m),
                                     1.0 / (params.prior_sigma_rad * params.prior_sigma_rad));
  int inliers = 0;
  double squared_sum = 0;
  Eigen::Matrix3d data_information = Eigen::Matrix3d::Zero();  // of the last iteration, without the prior
  for (int iteration = 0; iteration < params.iterations; ++iteration) {
    Eigen::Matrix3d H = prior_weight.asDiagonal();
    Eigen::Vector3d prior_error = x - prior;
    prior_error(2) = WrapAngle(prior_error(2));
    Eigen::Vector3d b = prior_weight.cwiseProduct(prior_error);
    const double c = std::cos(x(2)), s = std::sin(x(2));
    inliers = 0;
    squared_sum = 0;
    for (const Point2d& q : points_robot) {
      const Point2d rotated(c * q.x() - s * q.y(), s * q.x() + c * q.y());
      const WallMap::Residual residual = walls.ResidualAt(Point2d(x(0), x(1)) + rotated, Point2d(x(0), x(1)));
      if (!residual.valid || residual.distance_m > params.outlier_m) continue;
      const double r = residual.value_m;
      const Point2d& gradient = residual.direction;
      ++inliers;
      squared_sum += r * r;
      const double w = wp * std::min(1.0, params.huber_m / std::max(std::abs(r), 1e-12));
      // d p / d yaw = (-rotated.y, rotated.x).
      const Eigen::Vector3d J(gradient.x(), gradient.y(), -gradient.x() * rotated.y() + gradient.y() * rotated.x());
      H += w * J * J.transpose();
      b += w * J * r;
    }
    data_information = H;
    data_information.diagonal() -= prior_weight;
    const Eigen::Vector3d step = -H.ldlt().solve(b);
    if (!step.allFinite()) break;
    x += step;
    x(2) = WrapAngle(x(2));
    out.iterations = iteration + 1;
    if (step.head<2>().norm() < 1e-4 && std::abs(step(2)) < 1e-5) break;
  }
  if (params.information_by_source) {
    // The information at the result, by the matched segments' sources.
    const double c = std::cos(x(2)), s = std::sin(x(2));
    for (const Point2d& q : points_robot) {
      const Point2d rotated(c * q.x() - s * q.y(), s * q.x() + c * q.y());
      const WallMap::Residual residual = walls.ResidualAt(Point2d(x(0), x(1)) + rotated, Point2d(x(0), x(1)));
      if (!residual.valid || residual.distance_m > params.outlier_m) continue;
      const double w = wp * std::min(1.0, params.huber_m / std::max(std::abs(residual.value_m), 1e-12));
      const Point2d& g = residual.direction;
      const Eigen::Vector3d J(g.x(), g.y(), -g.x() * rotated.y() + g.y() * rotated.x());
      auto it = std::find_if(out.sources.begin(), out.sources.end(),
                             [&](const ScanMatch::Source& e) { return e.source == residual.source; });
      if (it == out.sources.end()) it = out.sources.insert(out.sources.end(), ScanMatch::Source{residual.source, 0, Eigen::Matrix3d::Zero()});
      ++it->points;
      it->information += w * J * J.transpose();
    }
    std::stable_sort(out.sources.begin(), out.sources.end(),
                     [](const ScanMatch::Source& a, const ScanMatch::Source& b) { return a.points > b.points; });
  }
  out.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(points_robot.size());
  out.rms_m = inliers ? std::sqrt(squared_sum / inliers) : 0.0;
  out.information = data_information;
  Point2d correction = Point2d(x(0), x(1)) - guess.position_m;
  // How firmly the walls pin the position along the correction, in end points (the data's
  // information along it, the heading marginalised out, times point_sigma_m^2): a bare corridor
  // pins the position across it firmly but along it only by its few door frames.
  Eigen::Matrix2d position = Eigen::Matrix2d::Zero();
  if (data_information(2, 2) > 0) {
    position = data_information.topLeftCorner<2, 2>() -
               data_information.topRightCorner<2, 1>() * data_information.bottomLeftCorner<1, 2>() / data_information(2, 2);
    // The smaller eigenvalue of the symmetric 2 x 2 information, and its direction.
    const double mean = 0.5 * (position(0, 0) + position(1, 1)), half = 0.5 * (position(0, 0) - position(1, 1));
    const double root = std::sqrt(half * half + position(0, 1) * position(0, 1));
    out.points_weakest = (mean - root) / wp;
    // Degenerate direction (Zhang et al., ICRA 2016): where the walls pin the position by fewer
    // than degenerate_min_points, the correction along it is dropped and the odometry kept.
    if (out.points_weakest < params.degenerate_min_points) {
      Eigen::Vector2d weak = std::abs(position(0, 1)) > 1e-12 * (std::abs(mean) + 1)
                                 ? Eigen::Vector2d(position(0, 1), mean - root - position(0, 0))
                                 : (position(0, 0) <= position(1, 1) ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1));
      weak.normalize();
      correction -= weak * weak.dot(correction);
      x(0) = guess.position_m.x() + correction.x();
      x(1) = guess.position_m.y() + correction.y();
    }
  }
  const double shift = correction.norm();
  if (shift > 0) {
    const Eigen::Vector2d u(correction.x() / shift, correction.y() / shift);
    out.points_along_correction = u.dot(position * u) / wp;
  }
  const double turn = std::abs(WrapAngle(x(2) - guess.yaw_rad));
  // Small corrections need a plausible match; large ones (a revisit after drift) a clear one.
  const bool small = shift <= params.max_correction_m && turn <= params.max_correction_rad;
  const bool clear = out.inlier_fraction >= params.relocalize_inlier_fraction && out.rms_m <= params.relocalize_rms_m &&
                     out.points_along_correction >= params.relocalize_min_points_along &&
                     shift <= params.relocalize_max_m && turn <= params.max_correction_rad;
  if (out.inlier_fraction >= params.min_inlier_fraction && (small || clear)) {
    out.pose = Pose2d{Point2d(x(0), x(1)), x(2)};
    out.accepted = true;
  }
  return out;
}

}  // namespace auf::robot
