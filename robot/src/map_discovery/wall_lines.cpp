#include "auf/robot/map_discovery/wall_lines.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "auf/core/error.hpp"

namespace auf::robot {

void WallLineParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("WallLineParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(max_gap_m > 0 && std::isfinite(max_gap_m), "max_gap_m", max_gap_m, "must be finite and > 0");
  require(max_deviation_m > 0 && std::isfinite(max_deviation_m), "max_deviation_m", max_deviation_m, "must be finite and > 0");
  require(min_length_m > 0 && std::isfinite(min_length_m), "min_length_m", min_length_m, "must be finite and > 0");
  require(min_points >= 3, "min_points", min_points, "must be >= 3");
  require(max_range_m > 0 && std::isfinite(max_range_m), "max_range_m", max_range_m, "must be finite and > 0");
  require(range_sigma_m > 0 && std::isfinite(range_sigma_m), "range_sigma_m", range_sigma_m, "must be finite and > 0");
}

void HeadingReferenceParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("HeadingReferenceParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  lines.Validate();
  require(axis_min_length_m > 0 && std::isfinite(axis_min_length_m), "axis_min_length_m", axis_min_length_m,
          "must be finite and > 0");
  require(axis_window_rad > 0 && axis_window_rad < M_PI / 4, "axis_window_rad", axis_window_rad, "must be in (0, pi/4)");
  require(wall_sigma_rad >= 0 && std::isfinite(wall_sigma_rad), "wall_sigma_rad", wall_sigma_rad, "must be finite and >= 0");
  require(min_sigma_rad > 0 && std::isfinite(min_sigma_rad), "min_sigma_rad", min_sigma_rad, "must be finite and > 0");
  require(min_axis_share >= 0 && min_axis_share <= 1, "min_axis_share", min_axis_share, "must be in [0, 1]");
  require(huber >= 0 && std::isfinite(huber), "huber", huber, "must be finite and >= 0 (0: quadratic)");
}

namespace {

// Total least squares over points[begin, end): the line through their centroid along the
// scatter matrix's major axis (its eigenvalues ascending: across the line, then along it).
struct TotalLeastSquares {
  Point2d mean;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
  Point2d Along() const { return eigen.eigenvectors().col(1); }
  Point2d Normal() const { return eigen.eigenvectors().col(0); }
};

TotalLeastSquares FitTotalLeastSquares(const std::vector<Point2d>& points, std::size_t begin, std::size_t end) {
  Point2d mean = Point2d::Zero();
  for (std::size_t i = begin; i < end; ++i) mean += points[i];
  mean /= static_cast<double>(end - begin);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (std::size_t i = begin; i < end; ++i) scatter += (points[i] - mean) * (points[i] - mean).transpose();
  return {mean, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter)};
}

std::optional<WallLine> FitLine(const std::vector<Point2d>& points, std::size_t begin, std::size_t end,
                                const WallLineParams& params) {
  const auto n = static_cast<int>(end - begin);
  if (n < params.min_points) return std::nullopt;
  const TotalLeastSquares fit = FitTotalLeastSquares(points, begin, end);
  const Point2d along = fit.Along();
  double t_min = 0, t_max = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double t = (points[i] - fit.mean).dot(along);
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
  }
  WallLine line;
  line.length_m = t_max - t_min;
  if (line.length_m < params.min_length_m) return std::nullopt;
  line.points = n;
  // Perpendicular scatter (n - 2 degrees of freedom), at least the laser's; the direction's
  // variance is that over the points' spread along the line.
  const double sigma2 = std::max(fit.eigen.eigenvalues()(0) / (n - 2), params.range_sigma_m * params.range_sigma_m);
  line.variance_rad2 = sigma2 / std::max(fit.eigen.eigenvalues()(1), 1e-12);
  double direction = std::atan2(along.y(), along.x());
  if (direction <= -M_PI / 2) direction += M_PI;
  if (direction > M_PI / 2) direction -= M_PI;
  line.direction_rad = direction;
  return line;
}

// The largest distance of points(begin, end - 1) from the chord points[begin] - points[end - 1],
// and where it is.
std::pair<double, std::size_t> FarthestFromChord(const std::vector<Point2d>& points, std::size_t begin, std::size_t end) {
  const Point2d a = points[begin], b = points[end - 1];
  const double chord = (b - a).norm();
  std::pair<double, std::size_t> worst{0.0, begin};
  if (chord <= 0) return worst;
  const Point2d normal = Point2d(a.y() - b.y(), b.x() - a.x()) / chord;
  for (std::size_t i = begin + 1; i + 1 < end; ++i) {
    const double d = std::abs((points[i] - a).dot(normal));
    if (d > worst.first) worst = {d, i};
  }
  return worst;
}

// The largest distance of points[begin, end) from their total least squares line.
double LargestResidual(const std::vector<Point2d>& points, std::size_t begin, std::size_t end) {
  const TotalLeastSquares fit = FitTotalLeastSquares(points, begin, end);
  const Point2d normal = fit.Normal();
  double worst = 0;
  for (std::size_t i = begin; i < end; ++i) worst = std::max(worst, std::abs((points[i] - fit.mean).dot(normal)));
  return worst;
}

// Split and merge: a run splits at the point farthest from its chord while that is farther than
// max_deviation_m (iterative end-point fit), then neighbouring pieces merge again while every
// point of the two lies within it of their joint least-squares line. (The split points are the
// noise's extremes, and a chord from one tilts: at 1 cm of range noise a straight 6 m wall came
// out as eight pieces before the merge.) The straight pieces are fitted; every piece's chord
// counts as surface seen.
void SplitAndFit(const std::vector<Point2d>& points, const WallLineParams& params, ScanWalls& out) {
  if (points.size() < 2) return;
  std::vector<std::size_t> breaks{0, points.size() - 1};  // piece i: points[breaks[i] .. breaks[i + 1]]
  for (std::size_t i = 0; i + 1 < breaks.size();) {
    const auto [distance, at] = FarthestFromChord(points, breaks[i], breaks[i + 1] + 1);
    if (distance > params.max_deviation_m) {
      breaks.insert(breaks.begin() + static_cast<std::ptrdiff_t>(i) + 1, at);
    } else {
      ++i;
    }
  }
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i + 2 < breaks.size(); ++i) {
      if (LargestResidual(points, breaks[i], breaks[i + 2] + 1) <= params.max_deviation_m) {
        breaks.erase(breaks.begin() + static_cast<std::ptrdiff_t>(i) + 1);
        merged = true;
      }
    }
  }
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const std::size_t begin = breaks[i], end = breaks[i + 1] + 1;
    out.surface_length_m += (points[end - 1] - points[begin]).norm();
    if (const std::optional<WallLine> line = FitLine(points, begin, end, params)) out.lines.push_back(*line);
  }
}

}  // namespace

ScanWalls ExtractWallLines(const std::vector<float>& ranges_m, double first_angle_rad, double angle_step_rad,
                           const WallLineParams& params) {
  params.Validate();
  ScanWalls walls;
  std::vector<Point2d> run;
  double last_range = 0;
  int beams_since = 0;  // since the run's last return
  for (std::size_t k = 0; k < ranges_m.size(); ++k) {
    ++beams_since;
    const double r = ranges_m[k];
    if (!(r > 0)) continue;  // no return: a dropout does not end the surface
    if (r > params.max_range_m) {  // a return from beyond: a depth step does
      SplitAndFit(run, params, walls);
      run.clear();
      continue;
    }
    const double angle = first_angle_rad + static_cast<double>(k) * angle_step_rad;
    const Point2d p(r * std::cos(angle), r * std::sin(angle));
    if (!run.empty()) {
      const double spacing = std::max(r, last_range) * angle_step_rad * beams_since;
      if ((p - run.back()).norm() > params.max_gap_m + 2 * spacing) {
        SplitAndFit(run, params, walls);
        run.clear();
      }
    }
    run.push_back(p);
    last_range = r;
    beams_since = 0;
  }
  SplitAndFit(run, params, walls);
  return walls;
}

double FoldToAxes(double angle_rad) {
  const double quarter = M_PI / 2;
  double folded = angle_rad - quarter * std::round(angle_rad / quarter);
  if (folded <= -M_PI / 4) folded += quarter;
  return folded;
}

bool EstimateAxes(const std::vector<ScanWalls>& walls, const std::vector<double>& yaw_rad,
                  const HeadingReferenceParams& params, double& axes_rad) {
  // Coarse: the length-weighted mean direction on the circle of four times the angle (period
  // pi/2), every line. Fine: the precision-weighted mean offset of the lines near that.
  double c = 0, s = 0;
  for (std::size_t i = 0; i < walls.size() && i < yaw_rad.size(); ++i) {
    for (const WallLine& line : walls[i].lines) {
      const double a = 4 * FoldToAxes(line.direction_rad + yaw_rad[i]);
      c += line.length_m * std::cos(a);
      s += line.length_m * std::sin(a);
    }
  }
  if (c == 0 && s == 0) return false;
  const double coarse = FoldToAxes(std::atan2(s, c) / 4);
  double weight_sum = 0, weighted = 0;
  for (std::size_t i = 0; i < walls.size() && i < yaw_rad.size(); ++i) {
    for (const WallLine& line : walls[i].lines) {
      const double off = FoldToAxes(line.direction_rad + yaw_rad[i] - coarse);
      if (std::abs(off) > params.axis_window_rad) continue;
      const double w = 1 / (line.variance_rad2 + params.wall_sigma_rad * params.wall_sigma_rad);
      weight_sum += w;
      weighted += w * off;
    }
  }
  axes_rad = FoldToAxes(coarse + (weight_sum > 0 ? weighted / weight_sum : 0.0));
  return true;
}

HeadingMeasurement MeasureHeading(const ScanWalls& walls, double yaw_rad, double axes_rad,
                                  const HeadingReferenceParams& params) {
  HeadingMeasurement out;
  out.total_length_m = walls.surface_length_m;
  double weight_sum = 0, weighted = 0;
  for (const WallLine& line : walls.lines) {
    const double off = FoldToAxes(line.direction_rad + yaw_rad - axes_rad);
    if (std::abs(off) > params.axis_window_rad) continue;
    const double w = 1 / (line.variance_rad2 + params.wall_sigma_rad * params.wall_sigma_rad);
    weight_sum += w;
    weighted += w * off;
    out.axis_length_m += line.length_m;
  }
  if (weight_sum <= 0) return out;
  out.valid = true;
  out.yaw_rad = WrapAngleRad(yaw_rad - weighted / weight_sum);
  out.variance_rad2 = std::max(1 / weight_sum, params.min_sigma_rad * params.min_sigma_rad);
  return out;
}

}  // namespace auf::robot
