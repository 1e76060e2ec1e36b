#include "auf/robot/motion/motion.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

namespace {

void Require(bool ok, const char* type, const char* field, double value, const char* rule) {
  if (!ok) throw ConfigError(std::string(type) + "." + field + " = " + std::to_string(value) + ": " + rule);
}

double Wrap(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;
}

// A trapezoidal profile over `distance` with speed limit `limit` and acceleration `accel`:
// duration and peak.
struct Profile {
  double duration, peak;
};
Profile Trapezoid(double distance, double limit, double accel) {
  if (distance <= 0) return {0.0, 0.0};
  if (distance >= limit * limit / accel) return {distance / limit + limit / accel, limit};
  const double peak = std::sqrt(accel * distance);
  return {2 * peak / accel, peak};
}
// Distance covered after `t` seconds of that profile.
double TrapezoidDistance(double t, double distance, double peak, double accel, double duration) {
  t = std::clamp(t, 0.0, duration);
  const double ramp = peak / accel;
  if (t <= ramp) return 0.5 * accel * t * t;
  if (t >= duration - ramp) {
    const double left = duration - t;
    return distance - 0.5 * accel * left * left;
  }
  return 0.5 * accel * ramp * ramp + peak * (t - ramp);
}
double TrapezoidSpeed(double t, double peak, double accel, double duration) {
  if (t < 0 || t > duration) return 0.0;
  return std::min({peak, accel * t, accel * (duration - t)});
}

}  // namespace

void MotionParams::Validate() const {
  Require(cruise_speed_mps > 0 && cruise_speed_mps <= 2, "MotionParams", "cruise_speed_mps", cruise_speed_mps, "must be in (0, 2]");
  Require(acceleration_mps2 > 0 && acceleration_mps2 <= 5, "MotionParams", "acceleration_mps2", acceleration_mps2, "must be in (0, 5]");
  Require(turn_rate_radps > 0 && turn_rate_radps <= 10, "MotionParams", "turn_rate_radps", turn_rate_radps, "must be in (0, 10]");
  Require(angular_acceleration_radps2 > 0, "MotionParams", "angular_acceleration_radps2", angular_acceleration_radps2, "must be > 0");
  Require(stop_to_turn_rad >= 0 && stop_to_turn_rad < M_PI, "MotionParams", "stop_to_turn_rad", stop_to_turn_rad, "must be in [0, pi)");
  Require(scan_period_s > 0, "MotionParams", "scan_period_s", scan_period_s, "must be > 0");
  Require(grid_spacing_m > 0, "MotionParams", "grid_spacing_m", grid_spacing_m, "must be > 0");
  Require(sojourn_s >= 0, "MotionParams", "sojourn_s", sojourn_s, "must be >= 0");
}

void EnergyParams::Validate() const {
  for (const auto& [field, value] : {std::pair{"base_w", base_w}, {"moving_w", moving_w}, {"speed_w_per_mps", speed_w_per_mps},
                                     {"turn_w_per_radps", turn_w_per_radps}, {"mass_kg", mass_kg}, {"laser_w", laser_w},
                                     {"laptop_w", laptop_w}, {"laptop_navigation_w", laptop_navigation_w}}) {
    Require(value >= 0, "EnergyParams", field, value, "must be >= 0");
  }
  Require(drive_efficiency > 0 && drive_efficiency <= 1, "EnergyParams", "drive_efficiency", drive_efficiency, "must be in (0, 1]");
}

Trajectory::Trajectory(std::vector<MotionPhase> phases) : phases_(std::move(phases)) {}

double Trajectory::distance_m() const {
  double d = 0;
  for (const MotionPhase& p : phases_) d += p.distance_m;
  return d;
}

double Trajectory::moving_s() const {
  double t = 0;
  for (const MotionPhase& p : phases_) t += p.kind == PhaseKind::kWait ? 0.0 : p.duration_s;
  return t;
}

std::vector<double> Trajectory::SojournStarts() const {
  std::vector<double> out;
  for (const MotionPhase& p : phases_) {
    if (p.kind == PhaseKind::kWait) out.push_back(p.t0_s);
  }
  return out;
}

Pose2d Trajectory::PoseAt(double t_s) const {
  if (phases_.empty()) return {};
  t_s = std::clamp(t_s, 0.0, duration_s());
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t_s, [](double t, const MotionPhase& p) { return t < p.t0_s; });
  const MotionPhase& p = *(it == phases_.begin() ? it : std::prev(it));
  const double tau = t_s - p.t0_s;
  switch (p.kind) {
    case PhaseKind::kWait: return p.start;
    case PhaseKind::kTurn: {
      const double sign = p.angle_rad < 0 ? -1.0 : 1.0;
      const double turned = TrapezoidDistance(tau, std::abs(p.angle_rad), p.peak_rate_radps, p.accel_mps2, p.duration_s);
      return {p.start.position_m, Wrap(p.start.yaw_rad + sign * turned)};
    }
    case PhaseKind::kDrive: {
      double s = TrapezoidDistance(tau, p.distance_m, p.peak_speed_mps, p.accel_mps2, p.duration_s);
      for (std::size_t k = 1; k < p.via_m.size(); ++k) {
        const Point2d d = p.via_m[k] - p.via_m[k - 1];
        const double length = d.norm();
        if (s <= length || k + 1 == p.via_m.size()) {
          const double f = length > 0 ? std::min(1.0, s / length) : 1.0;
          return {p.via_m[k - 1] + f * d, std::atan2(d.y(), d.x())};
        }
        s -= length;
      }
      return p.end;
    }
  }
  return p.end;
}

double Trajectory::SpeedAt(double t_s) const {
  if (phases_.empty()) return 0.0;
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t_s, [](double t, const MotionPhase& p) { return t < p.t0_s; });
  const MotionPhase& p = *(it == phases_.begin() ? it : std::prev(it));
  return p.kind == PhaseKind::kDrive ? TrapezoidSpeed(t_s - p.t0_s, p.peak_speed_mps, p.accel_mps2, p.duration_s) : 0.0;
}

namespace {

// The general builder: straight segments between waypoints with a speed limit each, stops (with a
// wait) at the waypoints in `stops`, turns in place where the heading changes much.
Trajectory Build(const std::vector<Point2d>& waypoints, const std::vector<double>& limit_mps,
                 const std::set<std::size_t>& stops, double initial_yaw, const MotionParams& params) {
  std::vector<MotionPhase> phases;
  double t = 0;
  Pose2d pose{waypoints.empty() ? Point2d::Zero() : waypoints.front(), initial_yaw};
  auto add = [&](MotionPhase phase) {
    phase.t0_s = t;
    t += phase.duration_s;
    pose = phase.end;
    phases.push_back(std::move(phase));
  };
  auto wait = [&](double seconds) {
    MotionPhase phase;
    phase.kind = PhaseKind::kWait;
    phase.duration_s = seconds;
    phase.start = phase.end = pose;
    add(phase);
  };
  auto heading = [&](std::size_t k) {
    const Point2d d = waypoints[k + 1] - waypoints[k];
    return std::atan2(d.y(), d.x());
  };
  if (stops.count(0)) wait(params.sojourn_s);
  std::size_t i = 0;
  while (i + 1 < waypoints.size()) {
    if ((waypoints[i + 1] - waypoints[i]).norm() < 1e-9) {
      ++i;
      if (stops.count(i)) wait(params.sojourn_s);
      continue;
    }
    const double h = heading(i);
    const double turn = Wrap(h - pose.yaw_rad);
    if (std::abs(turn) > params.stop_to_turn_rad) {
      MotionPhase phase;
      phase.kind = PhaseKind::kTurn;
      phase.angle_rad = turn;
      const Profile profile = Trapezoid(std::abs(turn), params.turn_rate_radps, params.angular_acceleration_radps2);
      phase.duration_s = profile.duration;
      phase.peak_rate_radps = profile.peak;
      phase.accel_mps2 = params.angular_acceleration_radps2;
      phase.start = pose;
      phase.end = {pose.position_m, h};
      add(phase);
    }
    // A stretch: segments with the same limit and small heading changes, up to a stop.
    std::size_t j = i + 1;
    double length = (waypoints[j] - waypoints[i]).norm();
    double last_heading = h;
    std::vector<Point2d> via{waypoints[i], waypoints[j]};
    while (j + 1 < waypoints.size() && !stops.count(j) && limit_mps[j] == limit_mps[i]) {
      const double segment = (waypoints[j + 1] - waypoints[j]).norm();
      if (segment < 1e-9) {
        ++j;
        continue;
      }
      if (std::abs(Wrap(heading(j) - last_heading)) > params.stop_to_turn_rad) break;
      last_heading = heading(j);
      length += segment;
      ++j;
      via.push_back(waypoints[j]);
    }
    MotionPhase phase;
    phase.kind = PhaseKind::kDrive;
    phase.distance_m = length;
    const Profile profile = Trapezoid(length, limit_mps[i], params.acceleration_mps2);
    phase.duration_s = profile.duration;
    phase.peak_speed_mps = profile.peak;
    phase.accel_mps2 = params.acceleration_mps2;
    phase.start = {waypoints[i], pose.yaw_rad};
    phase.end = {waypoints[j], last_heading};
    phase.via_m = std::move(via);
    add(phase);
    i = j;
    if (stops.count(i)) wait(params.sojourn_s);
  }
  return Trajectory(std::move(phases));
}

}  // namespace

Trajectory BuildSurveyTrajectory(const CoveragePath& path, SurveyMethod method, const MotionParams& params) {
  params.Validate();
  if (method != SurveyMethod::kWithoutSojourn && method != SurveyMethod::kWithSojourn) {
    throw ConfigError("BuildSurveyTrajectory: method must be without-sojourn or with-sojourn");
  }
  const std::vector<Point2d>& w = path.waypoints_m;
  const std::set<std::size_t> survey(path.survey_waypoints.begin(), path.survey_waypoints.end());
  std::vector<double> limit(w.size(), params.cruise_speed_mps);
  std::set<std::size_t> stops;
  if (method == SurveyMethod::kWithSojourn) {
    stops = survey;
  } else {
    // On lanes (grid point to next grid point), one scan per grid point.
    const double lane_speed = std::min(params.cruise_speed_mps, params.grid_spacing_m / params.scan_period_s);
    for (std::size_t k = 0; k + 1 < w.size(); ++k) {
      if (survey.count(k) && survey.count(k + 1) && DistanceM(w[k], w[k + 1]) <= 1.5 * params.grid_spacing_m) {
        limit[k] = lane_speed;
      }
    }
  }
  const double yaw = w.size() > 1 ? std::atan2(w[1].y() - w[0].y(), w[1].x() - w[0].x()) : 0.0;
  return Build(w, limit, stops, yaw, params);
}

Trajectory BuildStopAndGoTrajectory(const std::vector<Point2d>& waypoints, const std::vector<std::size_t>& stops,
                                    double initial_yaw_rad, const MotionParams& params) {
  params.Validate();
  for (std::size_t s : stops) {
    if (s >= waypoints.size()) throw ConfigError("BuildStopAndGoTrajectory: stop index " + std::to_string(s) + " is past the last waypoint");
  }
  return Build(waypoints, std::vector<double>(waypoints.size(), params.cruise_speed_mps),
               std::set<std::size_t>(stops.begin(), stops.end()), initial_yaw_rad, params);
}

EnergyBreakdown IntegrateEnergy(const Trajectory& trajectory, const EnergyParams& params) {
  params.Validate();
  double robot_j = 0, moving_s = 0;
  for (const MotionPhase& p : trajectory.phases()) {
    robot_j += params.base_w * p.duration_s;
    switch (p.kind) {
      case PhaseKind::kWait: break;
      case PhaseKind::kTurn:
        robot_j += params.moving_w * p.duration_s + params.turn_w_per_radps * std::abs(p.angle_rad);
        moving_s += p.duration_s;
        break;
      case PhaseKind::kDrive:
        // Integral of k1 |v| is k1 times the distance; positive acceleration power m a v / eta
        // integrates to the kinetic energy gained, divided by the drive efficiency (braking
        // recovers nothing).
        robot_j += params.moving_w * p.duration_s + params.speed_w_per_mps * p.distance_m +
                   0.5 * params.mass_kg * p.peak_speed_mps * p.peak_speed_mps / params.drive_efficiency;
        moving_s += p.duration_s;
        break;
    }
  }
  const double total_s = trajectory.duration_s();
  EnergyBreakdown out;
  out.robot_wh = robot_j / 3600.0;
  out.laser_wh = params.laser_w * total_s / 3600.0;
  out.laptop_wh = (params.laptop_w * total_s + params.laptop_navigation_w * moving_s) / 3600.0;
  return out;
}

}  // namespace auf::robot
