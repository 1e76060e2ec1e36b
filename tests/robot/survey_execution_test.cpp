#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "auf/core/error.hpp"
#include "auf/robot/inflation/inflation.hpp"
#include "auf/robot/motion/survey_execution.hpp"
#include "auf/robot/motion/test_walk.hpp"

namespace auf::robot {
namespace {

FloorPlan Hall() {
  FloorPlan plan;
  plan.name = "H";
  plan.width_m = 20;
  plan.height_m = 10;
  return plan;
}

ApTable TwoAps() {
  ApTable aps;
  for (int k = 0; k < 2; ++k) {
    AccessPoint ap;
    ap.name = "AP" + std::to_string(k + 1);
    ap.bssid[0] = Bssid(0x10 + 0x100 * static_cast<unsigned>(k));
    ap.bssid[1] = Bssid(0x20 + 0x100 * static_cast<unsigned>(k));
    ap.position_m = Point2d(2 + 14 * k, 5);
    aps.Add(ap);
  }
  return aps;
}

// Two lanes of ten grid points along the hall.
CoveragePath Lanes() {
  CoveragePath path;
  for (int lane = 0; lane < 2; ++lane) {
    for (int k = 0; k < 10; ++k) {
      path.survey_waypoints.push_back(path.waypoints_m.size());
      path.waypoints_m.emplace_back(2 + 0.8 * (lane == 0 ? k : 9 - k), 4 + 0.8 * lane);
    }
  }
  return path;
}

TEST(SurveyExecution, WithoutSojournScansAllAlongWithTheLoggedPoseAtCompletion) {
  Rng world_rng(1);
  const RadioWorld world(Hall(), TwoAps(), RadioParams{}, world_rng);
  const Trajectory trajectory = BuildSurveyTrajectory(Lanes(), SurveyMethod::kWithoutSojourn);
  const ExecutedSurvey run = ExecuteSurvey(trajectory, SurveyMethod::kWithoutSojourn, "H", 0, world, {}, Rng(2));
  const Survey& s = run.survey;
  EXPECT_EQ(s.method, SurveyMethod::kWithoutSojourn);
  EXPECT_DOUBLE_EQ(s.duration_s, trajectory.duration_s());
  ASSERT_TRUE(s.energy.has_value());
  EXPECT_GT(s.energy->total_wh(), 0.0);
  // One scan every 3 s.
  EXPECT_NEAR(static_cast<double>(s.scans.size()), std::floor((trajectory.duration_s() - 2.5) / 3.0) + 1, 1.0);
  for (std::size_t k = 0; k < s.scans.size(); ++k) {
    const Scan& scan = s.scans[k];
    // Logged where the robot was when the scan completed.
    EXPECT_NEAR((scan.pose_in_map.position_m - trajectory.PoseAt(scan.t_s).position_m).norm(), 0.0, 1e-9);
    if (k > 0) {
      EXPECT_GT(scan.t_s, s.scans[k - 1].t_s);
    }
  }
  // The truth indexes scans of this survey, and the robot moved during scans (positions of
  // readings differ from the logged pose).
  std::set<int> indices;
  double moved = 0;
  for (const ReadingTruth& t : run.truth) {
    indices.insert(t.scan);
    ASSERT_LT(static_cast<std::size_t>(t.scan), s.scans.size());
    moved = std::max(moved, (t.position_m - s.scans[static_cast<std::size_t>(t.scan)].pose_in_map.position_m).norm());
  }
  EXPECT_EQ(indices.size(), s.scans.size());
  EXPECT_GT(moved, 0.05);
  // Logged trajectory every second.
  EXPECT_NEAR(static_cast<double>(s.trajectory.size()), std::ceil(trajectory.duration_s()) + 1, 1.0);
  // Same seed, same survey.
  EXPECT_EQ(ExecuteSurvey(trajectory, SurveyMethod::kWithoutSojourn, "H", 0, world, {}, Rng(2)).survey, s);
}

TEST(SurveyExecution, WithSojournScansOnlyWhileStandingAtGridPoints) {
  Rng world_rng(1);
  const RadioWorld world(Hall(), TwoAps(), RadioParams{}, world_rng);
  const CoveragePath path = Lanes();
  const Trajectory trajectory = BuildSurveyTrajectory(path, SurveyMethod::kWithSojourn);
  const ExecutedSurvey run = ExecuteSurvey(trajectory, SurveyMethod::kWithSojourn, "H", 0, world, {}, Rng(3));
  // Three scans per 10 s stop (a scan takes up to 2.5 s and starts every 3 s).
  EXPECT_EQ(run.survey.scans.size(), 3 * path.survey_waypoints.size());
  for (const Scan& scan : run.survey.scans) {
    double nearest = 1e9;
    for (std::size_t index : path.survey_waypoints) nearest = std::min(nearest, DistanceM(scan.pose_in_map.position_m, path.waypoints_m[index]));
    EXPECT_LT(nearest, 1e-9);
  }
  EXPECT_THROW(ExecuteSurvey(trajectory, SurveyMethod::kUnspecified, "H", 0, world, {}, Rng(3)), ConfigError);
}

// Test walks: walkers between destinations of the pool at about 1.2 m/s, a scan about every
// 2.5 s, each logged at the true position, inside the free space; the same seed gives the same walks.
TEST(TestWalks, PeopleWalkTheFreeSpaceAndThePhoneScansOnTheWay) {
  OccupancyGrid map(200, 100, 0.1, Pose2d{}, OccupancyGrid::kFree);
  for (int c = 0; c < 200; ++c) map.at({c, 0}) = map.at({c, 99}) = OccupancyGrid::kOccupied;
  for (int r = 0; r < 100; ++r) map.at({0, r}) = map.at({199, r}) = OccupancyGrid::kOccupied;
  const InflatedMap free = InflateMap(map);
  Rng world_rng(4);
  const RadioWorld world(Hall(), TwoAps(), RadioParams{}, world_rng);
  std::vector<Point2d> pool;
  for (int k = 0; k < 12; ++k) pool.emplace_back(1.5 + 1.5 * k, k % 2 ? 3.0 : 7.0);
  TestWalkParams params;
  params.walks = 3;
  const std::vector<TestWalk> walks = GenerateTestWalks(free, pool, world, 0, params, Rng(9));
  ASSERT_EQ(walks.size(), 3u);
  for (const TestWalk& walk : walks) {
    ASSERT_GT(walk.scans.size(), 4u);
    EXPECT_NEAR(walk.scans[1].t_s - walk.scans[0].t_s, 2.5, 1.6);
    const double moving_s = walk.duration_s - params.visits * params.pause_s;
    EXPECT_GT(walk.length_m / moving_s, 0.7);
    EXPECT_LT(walk.length_m / moving_s, 1.25);
    for (const Scan& scan : walk.scans) {
      EXPECT_TRUE(free.IsFree(*free.geometry.CellAt(scan.pose_in_map.position_m)));
      EXPECT_FALSE(scan.readings.empty());
    }
  }
  EXPECT_EQ(GenerateTestWalks(free, pool, world, 0, params, Rng(9))[1].scans, walks[1].scans);
  params.visits = 1;
  EXPECT_THROW(GenerateTestWalks(free, pool, world, 0, params, Rng(9)), ConfigError);
  EXPECT_THROW(GenerateTestWalks(free, {}, world, 0, TestWalkParams{}, Rng(9)), ConfigError);
}

}  // namespace
}  // namespace auf::robot
