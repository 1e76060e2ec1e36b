#include "auf/robot/motion/test_walk.hpp"

#include <cmath>
#include <string>

#include "auf/core/error.hpp"
#include "auf/robot/coverage/coverage_planner.hpp"
#include "auf/robot/motion/motion.hpp"
#include "auf/robot/radio/scanner.hpp"

namespace auf::robot {

void TestWalkParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw ConfigError(std::string("TestWalkParams.") + field + " = " + std::to_string(value) + ": " + rule);
  };
  require(walks >= 0, "walks", walks, "must be >= 0");
  require(visits >= 2, "visits", visits, "must be >= 2");
  require(speed_mps > 0 && speed_mps < 3, "speed_mps", speed_mps, "must be in (0, 3)");
  require(pause_s >= 0, "pause_s", pause_s, "must be >= 0");
  require(scan_period_s > 0, "scan_period_s", scan_period_s, "must be > 0");
  require(std::isfinite(phone_gain_db), "phone_gain_db", phone_gain_db, "must be finite");
}

std::vector<TestWalk> GenerateTestWalks(const InflatedMap& free, const std::vector<Point2d>& pool_m, const RadioWorld& world,
                                        int day, const TestWalkParams& params, Rng rng) {
  params.Validate();
  if (pool_m.empty()) throw ConfigError("GenerateTestWalks: no destination to walk to");
  MotionParams walker;
  walker.cruise_speed_mps = params.speed_mps;
  walker.acceleration_mps2 = 1.0;
  walker.turn_rate_radps = 4.0;
  walker.angular_acceleration_radps2 = 8.0;
  walker.stop_to_turn_rad = 1.2;  // people turn on the move
  walker.sojourn_s = params.pause_s;
  ScannerParams phone;
  phone.scan_period_s = params.scan_period_s;
  phone.device_gain_db = params.phone_gain_db;
  std::vector<TestWalk> walks;
  for (int w = 0; w < params.walks; ++w) {
    Rng walk_rng = rng.Fork("walk/" + std::to_string(w));
    std::vector<Point2d> destinations;
    for (int k = 0; k < params.visits; ++k) {
      destinations.push_back(pool_m[static_cast<std::size_t>(walk_rng.Uniform(0, static_cast<double>(pool_m.size()))) % pool_m.size()]);
    }
    const ResurveyPath route = PlanResurveyPath(destinations, free, destinations.front());
    if (route.path.waypoints_m.size() < 2) continue;
    const Point2d heading = route.path.waypoints_m[1] - route.path.waypoints_m[0];
    const Trajectory trajectory = BuildStopAndGoTrajectory(route.path.waypoints_m, route.path.survey_waypoints,
                                                           std::atan2(heading.y(), heading.x()), walker);
    Scanner scanner(world, phone, walk_rng.Fork("phone"));
    TestWalk walk;
    walk.duration_s = trajectory.duration_s();
    walk.length_m = trajectory.distance_m();
    walk.scans = scanner.ScanAlong(0.0, trajectory.duration_s(), [&](double t) { return trajectory.PoseAt(t); }, day, nullptr);
    if (!walk.scans.empty()) walks.push_back(std::move(walk));
  }
  return walks;
}

}  // namespace auf::robot
