#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/core/io/map_io.hpp"
#include "auf/robot/segmentation/maoris.hpp"
#include "support/test_support.hpp"
#include "auf/robot/coverage/coverage_planner.hpp"
#include "auf/robot/grid_layout/grid_layout.hpp"
#include "auf/robot/inflation/inflation.hpp"
#include "auf/robot/motion/motion.hpp"

namespace auf::robot {
namespace {

// A rectangle of free cells rotated by `yaw_rad` about its centre (5, 5) m, in a 10 x 10 m map.
struct Scene {
  OccupancyGrid map;
  InflatedMap free;
  RegionLabels regions;
};

Scene RotatedRoom(double yaw_rad, double length_m = 7.0, double width_m = 3.0) {
  Scene scene{OccupancyGrid(200, 200, 0.05, {}, OccupancyGrid::kOccupied), {}, {}};
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  for (int r = 0; r < 200; ++r) {
    for (int col = 0; col < 200; ++col) {
      const Point2d p = scene.map.CellCenter({col, r}) - Point2d(5, 5);
      const double u = c * p.x() + s * p.y(), v = -s * p.x() + c * p.y();
      if (std::abs(u) < length_m / 2 && std::abs(v) < width_m / 2) scene.map.at({col, r}) = OccupancyGrid::kFree;
    }
  }
  scene.free = InflateMap(scene.map);
  scene.regions.geometry = scene.free.geometry;
  scene.regions.labels.assign(scene.free.free.size(), 0);
  for (std::size_t i = 0; i < scene.free.free.size(); ++i) scene.regions.labels[i] = scene.free.free[i] ? 1 : 0;
  return scene;
}

double AxisDifference(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}

TEST(GridLayout, FindsThePrincipalAxisAndLaysTheGridAlongIt) {
  for (double yaw : {0.0, 0.4, -1.1, 1.5}) {
    const Scene scene = RotatedRoom(yaw);
    const RegionSurveyPlan plan = LayOutRegionGrid(scene.regions, 1, scene.free);
    EXPECT_LT(AxisDifference(plan.axis_rad, yaw), 0.02) << yaw;
    EXPECT_NEAR(plan.centroid_m.x(), 5.0, 0.05);
    // Free space 7 x 3 m less 0.3 m all round: 6.4 x 2.4 m, so 8 x 3 lattice points 0.8 m apart.
    EXPECT_NEAR(plan.length_along_m, 6.4, 0.1);
    EXPECT_NEAR(plan.length_across_m, 2.4, 0.1);
    EXPECT_EQ(plan.grid_points_m.size(), 24u) << yaw << " " << plan.length_along_m << " x " << plan.length_across_m;
    // Boustrophedon: steps of 0.8 m along the axis within a lane, one lane change of 0.8 m.
    int lane_changes = 0;
    for (std::size_t k = 1; k < plan.grid_points_m.size(); ++k) {
      const Point2d step = plan.grid_points_m[k] - plan.grid_points_m[k - 1];
      EXPECT_NEAR(step.norm(), 0.8, 0.06) << yaw << " step " << k;
      if (AxisDifference(std::atan2(step.y(), step.x()), yaw) > 1.0) ++lane_changes;
    }
    EXPECT_EQ(lane_changes, 2);
    for (const Point2d& p : plan.grid_points_m) EXPECT_TRUE(scene.free.IsFree(*scene.free.geometry.CellAt(p)));
  }
  // The minimum-area rectangle gives the same axis on a rectangle.
  const Scene scene = RotatedRoom(0.4);
  GridLayoutParams rectangle;
  rectangle.axis = AxisMethod::kMinimumAreaRectangle;
  EXPECT_LT(AxisDifference(LayOutRegionGrid(scene.regions, 1, scene.free, rectangle).axis_rad, 0.4), 0.02);
}

TEST(GridLayout, RejectsEmptyRegionsAndBadParams) {
  const Scene scene = RotatedRoom(0.0);
  EXPECT_THROW(LayOutRegionGrid(scene.regions, 7, scene.free), EmptyCoverage);
  GridLayoutParams bad;
  bad.spacing_m = 0;
  EXPECT_THROW(LayOutRegionGrid(scene.regions, 1, scene.free, bad), ConfigError);
}

// Two rooms joined by a corridor, plus a ring-shaped region (a room around a pillar).
Scene TwoRoomsAndARing() {
  Scene scene{OccupancyGrid(400, 200, 0.05, {}, OccupancyGrid::kOccupied), {}, {}};
  auto box = [&](double x0, double y0, double x1, double y1, std::int8_t value) {
    for (int r = 0; r < 200; ++r) {
      for (int c = 0; c < 400; ++c) {
        const Point2d p = scene.map.CellCenter({c, r});
        if (p.x() >= x0 && p.x() < x1 && p.y() >= y0 && p.y() < y1) scene.map.at({c, r}) = value;
      }
    }
  };
  box(0.5, 0.5, 6.5, 9.5, OccupancyGrid::kFree);    // room A
  box(6.5, 4.0, 13.5, 6.0, OccupancyGrid::kFree);   // corridor
  box(13.5, 0.5, 19.5, 9.5, OccupancyGrid::kFree);  // room B, with a pillar
  box(15.5, 3.0, 17.5, 7.0, OccupancyGrid::kOccupied);
  scene.free = InflateMap(scene.map);
  scene.regions.geometry = scene.free.geometry;
  scene.regions.labels.assign(scene.free.free.size(), 0);
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 400; ++c) {
      const std::size_t at = scene.regions.geometry.Offset({c, r});
      if (!scene.free.free[at]) continue;
      const double x = scene.map.CellCenter({c, r}).x();
      scene.regions.labels[at] = x < 6.5 ? 1 : x < 13.5 ? 2 : 3;
    }
  }
  return scene;
}

TEST(CoveragePlanner, CoversEveryRegionWithoutCrossingObstacles) {
  const Scene scene = TwoRoomsAndARing();
  const CoveragePlan plan = PlanCoverage(scene.regions, scene.free, {}, Point2d(3.0, 5.0));
  EXPECT_EQ(plan.path.regions.size(), 3u);
  EXPECT_EQ(plan.unreachable_regions, 0);
  EXPECT_GT(plan.coverage_pct, 98.0);
  for (std::size_t k = 1; k < plan.path.waypoints_m.size(); ++k) {
    ASSERT_TRUE(scene.free.SegmentIsFree(plan.path.waypoints_m[k - 1], plan.path.waypoints_m[k])) << "segment " << k;
  }
  std::size_t points = 0;
  for (const auto& region : plan.path.regions) points += region.grid_points_m.size();
  EXPECT_EQ(plan.path.survey_waypoints.size(), points);
  for (std::size_t index : plan.path.survey_waypoints) ASSERT_LT(index, plan.path.waypoints_m.size());
  // Around the pillar the ring is swept in cells, not by jumping across the pillar every lane:
  // the path is not much longer than the lanes themselves.
  EXPECT_LT(plan.path_length_m, 1.4 * 0.8 * static_cast<double>(points));
  EXPECT_DOUBLE_EQ(plan.path_length_m, plan.path.LengthM());
  // Deterministic.
  EXPECT_EQ(PlanCoverage(scene.regions, scene.free, {}, Point2d(3.0, 5.0)).path, plan.path);
}

TEST(CoveragePlanner, PrincipalAxesTurnLessThanAxisAlignedLanesOnRotatedRooms) {
  const Scene scene = RotatedRoom(0.5, 8.0, 3.0);
  CoveragePlannerParams aligned;
  aligned.grid.axis = AxisMethod::kAxisAligned;
  const CoveragePlan pca = PlanCoverage(scene.regions, scene.free);
  const CoveragePlan plain = PlanCoverage(scene.regions, scene.free, aligned);
  EXPECT_LT(pca.turns, plain.turns);
  EXPECT_GT(pca.coverage_pct, 98.0);
}

TEST(CoveragePlanner, CountsTurnsAndCoverage) {
  EXPECT_EQ(CountTurns({{0, 0}, {1, 0}, {2, 0}, {2, 0}, {2, 1}, {3, 1.2}}, 30 * M_PI / 180), 2);
  EXPECT_EQ(CountTurns({{0, 0}}, 0.5), 0);
  const Scene scene = RotatedRoom(0.0, 7.0, 1.4);  // 6.4 x 0.8 m of free space
  EXPECT_GT(CoveragePercent({{1.8, 5.0}, {8.2, 5.0}}, scene.free, 0.4), 99.0);
  EXPECT_LT(CoveragePercent({{1.8, 5.0}, {3.0, 5.0}}, scene.free, 0.4), 30.0);
}

}  // namespace
}  // namespace auf::robot

namespace auf::robot {
namespace {

TEST(CoveragePlanner, CoversEveryBareIpaMap) {
  AUF_SKIP_WITHOUT_SHARED_DATA(shared);
  const std::filesystem::path dir = shared / "maps" / "ipa";
  int maps = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().stem().string();
    // The bare maps: not the ground truths, not the furnished variants.
    if (entry.path().extension() != ".png" || name.find("_gt_") != std::string::npos ||
        name.find("_furnitures") != std::string::npos) {
      continue;
    }
    RosMapMetadata metadata;
    metadata.image = entry.path();
    metadata.free_thresh = 5.5 / 255.0;  // gray >= 250 free, as `auf plan` reads images
    const OccupancyGrid map = ReadMapImage(metadata);
    const InflatedMap free = InflateMap(map);
    const CoveragePlan plan = PlanCoverage(SegmentMap(ReachableMap(map, free)).regions, free);
    EXPECT_GE(plan.coverage_pct, 98.0) << name;
    EXPECT_EQ(plan.unreachable_regions, 0) << name;
    for (const auto& region : plan.path.regions) {
      for (const Point2d& p : region.grid_points_m) ASSERT_TRUE(free.IsFree(*free.geometry.CellAt(p))) << name;
    }
    ++maps;
  }
  EXPECT_EQ(maps, 14);
}

}  // namespace
}  // namespace auf::robot

namespace auf::robot {
namespace {

TEST(CoveragePlanner, ResurveyVisitsReachablePointsAroundWallsAndSojournsThere) {
  const Scene scene = TwoRoomsAndARing();
  // Points in both rooms (the straight line between them crosses walls), one inside the pillar.
  const std::vector<Point2d> points = {{17.0, 8.5}, {2.0, 2.0}, {16.5, 5.0}, {5.0, 8.0}, {18.0, 2.0}};
  const ResurveyPath resurvey = PlanResurveyPath(points, scene.free, Point2d(3.0, 5.0));
  EXPECT_EQ(resurvey.unreachable_points, 1);  // the pillar
  ASSERT_EQ(resurvey.visited.size(), 4u);
  // Nearest first from the start in room A: both room-A points before room B's.
  EXPECT_LT(points[resurvey.visited[0]].x(), 6.5);
  EXPECT_LT(points[resurvey.visited[1]].x(), 6.5);
  for (std::size_t k = 1; k < resurvey.path.waypoints_m.size(); ++k) {
    ASSERT_TRUE(scene.free.SegmentIsFree(resurvey.path.waypoints_m[k - 1], resurvey.path.waypoints_m[k])) << k;
  }
  const Trajectory trajectory = BuildStopAndGoTrajectory(resurvey.path.waypoints_m, resurvey.path.survey_waypoints, 0.0, MotionParams{});
  EXPECT_EQ(trajectory.SojournStarts().size(), 4u);
}

}  // namespace
}  // namespace auf::robot
