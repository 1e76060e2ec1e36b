#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/robot/inflation/inflation.hpp"
#include "auf/robot/segmentation/free_space.hpp"

namespace auf::robot {
namespace {

// Two rooms joined by a doorway: room A is x in [0, 4) m, room B x in [4.2, 8) m, both y in [0, 3)
// m, separated by a 0.2 m wall at x in [4, 4.2) with a door at y in [1.2, 1.2 + door) m; a border
// wall of one cell all around. 0.05 m cells.
OccupancyGrid TwoRooms(double door_m) {
  const double res = 0.05;
  OccupancyGrid map(164, 62, res, {}, OccupancyGrid::kOccupied);
  for (int r = 1; r < 61; ++r) {
    for (int c = 1; c < 163; ++c) {
      const double x = (c - 1) * res, y = (r - 1) * res;
      const bool wall = x >= 4.0 && x < 4.2 && !(y >= 1.2 && y < 1.2 + door_m);
      map.at({c, r}) = wall ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
    }
  }
  return map;
}

TEST(Inflation, KeepsTheReachablePartAndDropsIslandsAndSpeckle) {
  OccupancyGrid map = TwoRooms(0.4);  // too narrow for a 0.3 m radius: room B is an island
  map.at({5, 5}) = OccupancyGrid::kOccupied;  // a speck of furniture
  const InflatedMap inflated = InflateMap(map, InflationParams{0.25, 0.05, 0.5}, Point2d(1.0, 1.5));
  EXPECT_EQ(inflated.removed_islands, 1u);
  EXPECT_TRUE(inflated.IsFree(*map.CellAt(Point2d(2.0, 1.5))));
  EXPECT_FALSE(inflated.IsFree(*map.CellAt(Point2d(6.0, 1.5))));     // unreachable room
  EXPECT_FALSE(inflated.IsFree(*map.CellAt(Point2d(0.2, 1.5))));     // within 0.3 m of the wall
  EXPECT_TRUE(inflated.IsFree(*map.CellAt(Point2d(0.45, 1.5))));
  EXPECT_NEAR(inflated.clearance_m[inflated.geometry.Offset(*map.CellAt(Point2d(2.0, 1.525)))], 1.5, 0.06);
  // From room B instead, room B is kept.
  const InflatedMap from_b = InflateMap(map, InflationParams{0.25, 0.05, 0.5}, Point2d(6.0, 1.5));
  EXPECT_TRUE(from_b.IsFree(*map.CellAt(Point2d(6.0, 1.5))));
  EXPECT_FALSE(from_b.IsFree(*map.CellAt(Point2d(2.0, 1.5))));
  // A wide door joins the rooms.
  EXPECT_EQ(InflateMap(TwoRooms(1.0)).removed_islands, 0u);
  // Isolated free speckle (one cell inside the 4-cell wall) is not free space.
  OccupancyGrid speckled = TwoRooms(1.0);
  speckled.at({82, 5}) = OccupancyGrid::kFree;
  EXPECT_FALSE(InflateMap(speckled, InflationParams{0.0, 0.0, 0.5}).IsFree({82, 5}));
  EXPECT_TRUE(InflateMap(TwoRooms(1.0), InflationParams{0.0, 0.0, 0.5}).IsFree({40, 30}));
}

TEST(Inflation, ErrorsForNoSpaceOrAnUnreachableStart) {
  const OccupancyGrid walls(20, 20, 0.05, {}, OccupancyGrid::kOccupied);
  EXPECT_THROW(InflateMap(walls), EmptyCoverage);
  EXPECT_THROW(InflateMap(TwoRooms(0.4), {}, Point2d(4.1, 0.5)), RegionUnreachable);
  InflationParams bad;
  bad.robot_radius_m = -1;
  EXPECT_THROW(InflateMap(TwoRooms(0.4), bad), ConfigError);
}

// Naive oracle, independent of the implementation: brute-force clearance (distance to the nearest
// non-free cell centre), then every free centre paints its inscribed disc and a cell keeps the
// largest radius.
std::vector<double> NaiveFreeSpace(const OccupancyGrid& map, double step) {
  const int w = map.width_cells(), h = map.height_cells();
  const double res = map.resolution_m();
  std::vector<CellIndex> obstacles;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (map.at({c, r}) != OccupancyGrid::kFree) obstacles.push_back({c, r});
    }
  }
  auto is_free = [&](int c, int r) { return map.at({c, r}) == OccupancyGrid::kFree; };
  std::vector<double> value(static_cast<std::size_t>(w) * h, 0.0);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (!is_free(c, r)) continue;
      double nearest = 1e9;
      for (const CellIndex& o : obstacles) nearest = std::min(nearest, std::hypot(o.col - c, o.row - r));
      const double radius = std::floor((nearest + 1e-3) * res / step + 1e-9) * step;
      if (radius <= 0) continue;
      const int reach = static_cast<int>(std::ceil(radius / res));
      for (int dr = -reach; dr <= reach; ++dr) {
        for (int dc = -reach; dc <= reach; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= h || cc >= w || !is_free(cc, rr)) continue;
          if (std::hypot(dr, dc) > radius / res + 1e-3) continue;
          double& v = value[static_cast<std::size_t>(rr) * w + cc];
          v = std::max(v, radius);
        }
      }
    }
  }
  return value;
}

TEST(FreeSpaceImage, EqualsTheNaiveDiscPainting) {
  // Rooms of different sizes and a corridor: the values differ by place.
  const double res = 0.05;
  OccupancyGrid map(120, 70, res, {}, OccupancyGrid::kOccupied);
  auto carve = [&](double x0, double y0, double x1, double y1) {
    for (int r = static_cast<int>(y0 / res); r < static_cast<int>(y1 / res); ++r) {
      for (int c = static_cast<int>(x0 / res); c < static_cast<int>(x1 / res); ++c) map.at({c, r}) = OccupancyGrid::kFree;
    }
  };
  carve(0.1, 0.1, 2.6, 3.3);   // a room
  carve(2.6, 1.5, 4.6, 2.3);   // a corridor 0.8 m wide
  carve(4.6, 0.3, 5.9, 3.4);   // a smaller room
  const ScalarField fast = ComputeFreeSpaceImage(map, FreeSpaceParams{0.05});
  const std::vector<double> naive = NaiveFreeSpace(map, 0.05);
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < naive.size(); ++i) mismatches += std::abs(fast.values[i] - naive[i]) > 1e-9 ? 1 : 0;
  EXPECT_EQ(mismatches, 0u);
  // The corridor reads about its half width, the big room about its half width too.
  EXPECT_NEAR(fast.Sample(Point2d(3.6, 1.9)), 0.4, 0.06);
  EXPECT_NEAR(fast.Sample(Point2d(1.35, 1.7)), 1.25, 0.06);
  EXPECT_EQ(fast.Sample(Point2d(3.6, 0.5)), 0.0);  // an obstacle
  EXPECT_THROW(ComputeFreeSpaceImage(map, FreeSpaceParams{0.0}), ConfigError);
}

}  // namespace
}  // namespace auf::robot
