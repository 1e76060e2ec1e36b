#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/robot/motion/motion.hpp"

namespace auf::robot {
namespace {

TEST(Motion, StraightDriveFollowsATrapezoidalProfile) {
  const MotionParams params;  // 0.5 m/s, 0.3 m/s^2
  const Trajectory t = BuildStopAndGoTrajectory({{0, 0}, {10, 0}}, {}, 0.0, params);
  ASSERT_EQ(t.phases().size(), 1u);
  EXPECT_NEAR(t.duration_s(), 10 / 0.5 + 0.5 / 0.3, 1e-9);
  EXPECT_NEAR(t.distance_m(), 10.0, 1e-12);
  EXPECT_NEAR(t.SpeedAt(t.duration_s() / 2), 0.5, 1e-12);
  EXPECT_NEAR(t.SpeedAt(1.0), 0.3, 1e-12);  // still accelerating
  EXPECT_NEAR(t.PoseAt(t.duration_s() / 2).position_m.x(), 5.0, 1e-9);
  EXPECT_NEAR(t.PoseAt(1.0).position_m.x(), 0.15, 1e-9);
  EXPECT_NEAR(t.PoseAt(1e9).position_m.x(), 10.0, 1e-9);
  // Too short to reach cruise speed: a triangle.
  const Trajectory hop = BuildStopAndGoTrajectory({{0, 0}, {0.3, 0}}, {}, 0.0, params);
  EXPECT_NEAR(hop.duration_s(), 2 * std::sqrt(0.3 / 0.3), 1e-9);
}

TEST(Motion, TurnsInPlaceAndSojournsAtStops) {
  const MotionParams params;
  // East 2 m, then north 2 m: a 90 degree turn in place between, and a stop at the corner.
  const Trajectory t = BuildStopAndGoTrajectory({{0, 0}, {2, 0}, {2, 2}}, {1}, 0.0, params);
  ASSERT_EQ(t.phases().size(), 4u);  // drive, wait, turn, drive
  EXPECT_EQ(t.phases()[1].kind, PhaseKind::kWait);
  EXPECT_NEAR(t.phases()[1].duration_s, 10.0, 1e-12);
  EXPECT_EQ(t.phases()[2].kind, PhaseKind::kTurn);
  const double peak = std::sqrt(params.angular_acceleration_radps2 * M_PI / 2);  // triangular: 90 deg < 100 deg
  EXPECT_NEAR(t.phases()[2].duration_s, 2 * peak / params.angular_acceleration_radps2, 1e-9);
  EXPECT_NEAR(t.PoseAt(t.phases()[2].t0_s + t.phases()[2].duration_s / 2).yaw_rad, M_PI / 4, 1e-9);
  ASSERT_EQ(t.SojournStarts().size(), 1u);
  EXPECT_NEAR(t.PoseAt(t.SojournStarts()[0] + 5).position_m.x(), 2.0, 1e-12);
  // Small heading changes are taken on the move: one drive phase.
  const Trajectory gentle = BuildStopAndGoTrajectory({{0, 0}, {2, 0}, {4, 0.2}}, {}, 0.0, params);
  EXPECT_EQ(gentle.phases().size(), 1u);
  EXPECT_THROW(BuildStopAndGoTrajectory({{0, 0}}, {3}, 0.0, params), ConfigError);
}

TEST(Energy, IntegratesEachComponentFromTheModel) {
  const EnergyParams energy;
  const MotionParams params;
  // A pure wait: base, laser and laptop idle only.
  const Trajectory wait = BuildStopAndGoTrajectory({{0, 0}}, {0}, 0.0, params);
  const EnergyBreakdown idle = IntegrateEnergy(wait, energy);
  EXPECT_NEAR(idle.robot_wh, energy.base_w * 10 / 3600, 1e-12);
  EXPECT_NEAR(idle.laser_wh, energy.laser_w * 10 / 3600, 1e-12);
  EXPECT_NEAR(idle.laptop_wh, energy.laptop_w * 10 / 3600, 1e-12);
  // A 10 m drive: base and k0 over its duration, k1 per metre, kinetic energy / eta once.
  const Trajectory drive = BuildStopAndGoTrajectory({{0, 0}, {10, 0}}, {}, 0.0, params);
  const double t = drive.duration_s();
  const double expected_j = (energy.base_w + energy.moving_w) * t + energy.speed_w_per_mps * 10 +
                            0.5 * energy.mass_kg * 0.25 / energy.drive_efficiency;
  const EnergyBreakdown moving = IntegrateEnergy(drive, energy);
  EXPECT_NEAR(moving.robot_wh, expected_j / 3600, 1e-12);
  EXPECT_NEAR(moving.laptop_wh, (energy.laptop_w + energy.laptop_navigation_w) * t / 3600, 1e-12);
  EnergyParams bad;
  bad.drive_efficiency = 0;
  EXPECT_THROW(IntegrateEnergy(drive, bad), ConfigError);
}

TEST(Motion, AufDrivesLanesAtOneScanPerGridPointAndTheBaselineStopsAtEach) {
  // Two lanes of five grid points 0.8 m apart, joined by a lane change.
  CoveragePath path;
  for (int lane = 0; lane < 2; ++lane) {
    for (int k = 0; k < 5; ++k) {
      path.survey_waypoints.push_back(path.waypoints_m.size());
      path.waypoints_m.emplace_back(lane == 0 ? 0.8 * k : 0.8 * (4 - k), 0.8 * lane);
    }
  }
  const MotionParams params;
  const Trajectory auf = BuildSurveyTrajectory(path, SurveyMethod::kWithoutSojourn, params);
  const Trajectory baseline = BuildSurveyTrajectory(path, SurveyMethod::kWithSojourn, params);
  EXPECT_EQ(auf.SojournStarts().size(), 0u);
  EXPECT_EQ(baseline.SojournStarts().size(), 10u);
  // A lane of 3.2 m at 0.8 m per 3 s scan.
  const MotionPhase& first = auf.phases().front();
  EXPECT_EQ(first.kind, PhaseKind::kDrive);
  EXPECT_NEAR(first.peak_speed_mps, 0.8 / 3.0, 1e-12);
  EXPECT_NEAR(first.distance_m, 3.2, 1e-12);
  EXPECT_NEAR(baseline.duration_s() - 10 * 10.0, baseline.moving_s(), 1e-9);  // ten 10 s stops
  EXPECT_NEAR(auf.duration_s(), auf.moving_s(), 1e-9);                       // never standing
  EXPECT_LT(auf.duration_s(), 0.4 * baseline.duration_s());
  EXPECT_NEAR(auf.distance_m(), baseline.distance_m(), 1e-9);
  EXPECT_THROW(BuildSurveyTrajectory(path, SurveyMethod::kResurvey, params), ConfigError);
}

}  // namespace
}  // namespace auf::robot
