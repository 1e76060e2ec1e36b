#include "auf/robot/map_discovery/laser.hpp"

#include <cmath>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

namespace {
void Require(bool ok, const char* type, const char* field, double value, const char* rule) {
  if (!ok) throw ConfigError(std::string(type) + "." + field + " = " + std::to_string(value) + ": " + rule);
}
}  // namespace

void LaserParams::Validate() const {
  Require(fov_rad > 0 && fov_rad <= 2 * M_PI, "LaserParams", "fov_rad", fov_rad, "must be in (0, 2 pi]");
  Require(beams >= 1 && beams <= 100000, "LaserParams", "beams", beams, "must be in [1, 100000]");
  Require(rate_hz > 0, "LaserParams", "rate_hz", rate_hz, "must be > 0");
  Require(min_range_m >= 0 && min_range_m < max_range_m, "LaserParams", "min_range_m", min_range_m,
          "must be in [0, max_range_m)");
  Require(noise_near_m >= 0 && noise_far_m >= 0, "LaserParams", "noise_near_m", noise_near_m, "noise must be >= 0");
  Require(dropout_probability >= 0 && dropout_probability < 1, "LaserParams", "dropout_probability",
          dropout_probability, "must be in [0, 1)");
}

void OdometryParams::Validate() const {
  for (double alpha : {rotation_from_rotation, rotation_from_translation, translation_from_translation,
                       translation_from_rotation}) {
    Require(alpha >= 0 && alpha <= 1, "OdometryParams", "alpha", alpha, "must be in [0, 1]");
  }
  Require(std::abs(translation_scale_error) <= 0.2, "OdometryParams", "translation_scale_error",
          translation_scale_error, "must be in [-0.2, 0.2]");
  Require(std::abs(rotation_scale_error) <= 0.2, "OdometryParams", "rotation_scale_error", rotation_scale_error,
          "must be in [-0.2, 0.2]");
}

double WrapAngle(double angle_rad) {
  double a = std::fmod(angle_rad + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;
}

LaserScan SimulateLaserScan(const OccupancyGrid& truth, const Pose2d& pose, const LaserParams& params, Rng& rng) {
  LaserScan scan;
  scan.ranges_m.assign(static_cast<std::size_t>(params.beams), 0.0f);
  const double res = truth.resolution_m();
  const Point2d origin = truth.origin().position_m;
  const int w = truth.width_cells(), h = truth.height_cells();
  const double x0 = (pose.position_m.x() - origin.x()) / res, y0 = (pose.position_m.y() - origin.y()) / res;
  const double max_cells = params.max_range_m / res;
  for (int k = 0; k < params.beams; ++k) {
    const double angle = pose.yaw_rad - params.fov_rad / 2 + k * params.AngleStepRad();
    const double dx = std::cos(angle), dy = std::sin(angle);
    // Amanatides-Woo traversal of the cells the beam crosses, in cell units.
    int cx = static_cast<int>(std::floor(x0)), cy = static_cast<int>(std::floor(y0));
    const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
    const double t_dx = dx != 0 ? std::abs(1.0 / dx) : 1e300, t_dy = dy != 0 ? std::abs(1.0 / dy) : 1e300;
    double t_x = dx != 0 ? ((dx > 0 ? cx + 1 - x0 : x0 - cx) * t_dx) : 1e300;
    double t_y = dy != 0 ? ((dy > 0 ? cy + 1 - y0 : y0 - cy) * t_dy) : 1e300;
    double hit_cells = -1;
    double t = 0;
    while (t <= max_cells) {
      if (cx < 0 || cy < 0 || cx >= w || cy >= h) break;  // left the map: nothing to hit
      if (truth.cells()[static_cast<std::size_t>(cy) * w + cx] != OccupancyGrid::kFree) {
        hit_cells = t;
        break;
      }
      if (t_x < t_y) {
        t = t_x;
        t_x += t_dx;
        cx += step_x;
      } else {
        t = t_y;
        t_y += t_dy;
        cy += step_y;
      }
    }
    // The noise draws happen for every beam, so one beam's outcome never shifts another's.
    const double noise = rng.Normal();
    const bool dropout = rng.Bernoulli(params.dropout_probability);
    if (hit_cells < 0 || dropout) continue;
    const double range = hit_cells * res;
    const double sigma = range <= params.near_limit_m ? params.noise_near_m : params.noise_far_m;
    const double measured = range + sigma * noise;
    if (measured < params.min_range_m || measured > params.max_range_m) continue;
    scan.ranges_m[static_cast<std::size_t>(k)] = static_cast<float>(measured);
  }
  return scan;
}

Pose2d SampleOdometry(const Pose2d& before, const Pose2d& after, const Pose2d& odometry_before,
                      const OdometryParams& params, Rng& rng) {
  const Point2d delta = after.position_m - before.position_m;
  double translation = delta.norm();
  double rotation1 = translation < 1e-9 ? 0.0 : WrapAngle(std::atan2(delta.y(), delta.x()) - before.yaw_rad);
  // Reversing: a negative translation along the heading, not a half turn, a drive and a half
  // turn back (whose rotation noise would be that of two half turns).
  if (std::abs(rotation1) > M_PI / 2) {
    rotation1 = WrapAngle(rotation1 + M_PI);
    translation = -translation;
  }
  const double rotation2 = WrapAngle(after.yaw_rad - before.yaw_rad - rotation1);
  auto noisy = [&rng](double value, double variance) { return value - rng.Normal(0.0, std::sqrt(variance)); };
  const double a1 = params.rotation_from_rotation, a2 = params.rotation_from_translation;
  const double a3 = params.translation_from_translation, a4 = params.translation_from_rotation;
  const double rotation_scale = 1.0 + params.rotation_scale_error;
  const double r1 = rotation_scale * noisy(rotation1, a1 * rotation1 * rotation1 + a2 * translation * translation);
  const double tr = (1.0 + params.translation_scale_error) *
                    noisy(translation, a3 * translation * translation + a4 * (rotation1 * rotation1 + rotation2 * rotation2));
  const double r2 = rotation_scale * noisy(rotation2, a1 * rotation2 * rotation2 + a2 * translation * translation);
  Pose2d out;
  out.position_m = odometry_before.position_m +
                   tr * Point2d(std::cos(odometry_before.yaw_rad + r1), std::sin(odometry_before.yaw_rad + r1));
  out.yaw_rad = WrapAngle(odometry_before.yaw_rad + r1 + r2);
  return out;
}

}  // namespace auf::robot
