#pragma once
/// \file
/// The robot's motion and energy during a survey: a Pioneer 3-DX differential drive with speed,
/// acceleration and turn-rate limits, time-parametrised over a survey path, and the energy of the
/// drive, the laser and the laptop integrated over that trajectory.
///
/// Survey modes (paper Section IV):
///  - without sojourn (AuF): the robot drives every lane continuously; it slows on lanes so that
///    one WiFi scan (every `scan_period_s`) falls at each grid point, so the database gets one
///    fingerprint per grid point as the baseline's does; connections run at cruise speed;
///  - with sojourn (baseline): it stops at every grid point for `sojourn_s`;
///  - resurvey: it drives to a list of points and sojourns at each (PlanResurveyPath orders the
///    points and joins them by A*; BuildStopAndGoTrajectory drives that path).
/// Heading changes above `stop_to_turn_rad` are made standing (the P3-DX turns in place);
/// smaller ones are taken on the move.

#include <vector>

#include "auf/core/types/coverage_path.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/survey.hpp"

namespace auf::robot {

struct MotionParams {
  double cruise_speed_mps = 0.5;          ///< The paper's survey speed.
  double acceleration_mps2 = 0.3;         ///< Linear acceleration and deceleration.
  double turn_rate_radps = 1.7453292519943295;  ///< In-place turns at most 100 deg/s.
  double angular_acceleration_radps2 = 1.7453292519943295;  ///< 100 deg/s^2 (ARIA's default).
  double stop_to_turn_rad = 0.1745329251994330;  ///< Heading changes above 10 deg stop the robot.
  double scan_period_s = 3.0;             ///< WiFi scan interval (ScannerParams).
  double grid_spacing_m = 0.8;            ///< The survey grid's spacing (GridLayoutParams).
  double sojourn_s = 10.0;                ///< Baseline stop at each grid point.
  void Validate() const;
};

/// Robot power P = P_base + moving (k0 + k1 |v|) + k_w |w| + max(0, m a v) / eta, after Mei et
/// al., "A case study of mobile robot's energy consumption and conservation techniques" (2005)
/// and "Energy-efficient mobile robot exploration" (2006), whose Pioneer 3-DX measurements give
/// a motion power of about 0.3 + 7.4 v W, scaled up here to the AuF payload (laptop, laser,
/// phones; 14 kg). The laser is a Hokuyo UTM-30LX (12 V x 0.7 A, datasheet); the laptop's idle
/// draw and its extra load while navigating are typical of a 15" business laptop.
struct EnergyParams {
  double base_w = 30.0;              ///< Robot electronics, always on.
  double moving_w = 1.0;             ///< k0: drive train engaged (driving or turning).
  double speed_w_per_mps = 20.0;     ///< k1.
  double turn_w_per_radps = 4.0;     ///< k_w.
  double mass_kg = 14.0;             ///< Robot with payload.
  double drive_efficiency = 0.5;     ///< eta: battery to kinetic energy.
  double laser_w = 8.4;              ///< UTM-30LX: 12 V x 0.7 A.
  double laptop_w = 33.0;            ///< Idle laptop with the scanning phone tethered.
  double laptop_navigation_w = 6.0;  ///< Extra compute while moving (localization, control).
  void Validate() const;
};

enum class PhaseKind { kDrive, kTurn, kWait };

/// One phase of a trajectory: a straight drive with a trapezoidal speed profile, an in-place
/// turn with a trapezoidal rate profile, or a wait.
struct MotionPhase {
  PhaseKind kind = PhaseKind::kWait;
  double t0_s = 0, duration_s = 0;
  Pose2d start;
  Pose2d end;
  double distance_m = 0;        ///< Drive length.
  double angle_rad = 0;         ///< Signed turn.
  double peak_speed_mps = 0;    ///< Drive: highest speed reached.
  double peak_rate_radps = 0;   ///< Turn: highest rate reached.
  double accel_mps2 = 0;        ///< Drive: the acceleration used (for its profile).
  std::vector<Point2d> via_m;   ///< Drive: the polyline driven, start to end.
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<MotionPhase> phases);
  const std::vector<MotionPhase>& phases() const { return phases_; }
  double duration_s() const { return phases_.empty() ? 0.0 : phases_.back().t0_s + phases_.back().duration_s; }
  double distance_m() const;
  double moving_s() const;                 ///< Driving or turning.
  Pose2d PoseAt(double t_s) const;         ///< Clamped to [0, duration].
  double SpeedAt(double t_s) const;        ///< |v|, m/s.
  /// Times at which the robot starts standing at a stop (sojourn), in order.
  std::vector<double> SojournStarts() const;

 private:
  std::vector<MotionPhase> phases_;
};

/// The trajectory along a plan's waypoints. `method` is kWithoutSojourn or kWithSojourn.
/// \throws ConfigError on bad params or another method.
Trajectory BuildSurveyTrajectory(const CoveragePath& path, SurveyMethod method, const MotionParams& params = {});

/// Drives through `waypoints` (straight between them) and sojourns `sojourn_s` at each point whose
/// index is in `stops` (the resurvey mode, or any list of stops).
Trajectory BuildStopAndGoTrajectory(const std::vector<Point2d>& waypoints, const std::vector<std::size_t>& stops,
                                    double initial_yaw_rad, const MotionParams& params);

/// Energy of a trajectory per component, watt-hours.
EnergyBreakdown IntegrateEnergy(const Trajectory& trajectory, const EnergyParams& params = {});

}  // namespace auf::robot
