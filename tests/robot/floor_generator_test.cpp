#include <gtest/gtest.h>

#include <map>
#include <queue>
#include <set>

#include "auf/core/error.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/robot/world/ap_placement.hpp"
#include "auf/robot/world/floor_generator.hpp"

namespace auf::robot {
namespace {

FloorSpec Spec(FloorLayout layout, const char* name = "F") {
  FloorSpec spec;
  spec.name = name;
  spec.layout = layout;
  spec.resolution_m = 0.1;  // coarser than the default, keeps the suite fast
  return spec;
}

// Number of 4-connected components of free cells.
int FreeComponents(const OccupancyGrid& grid) {
  std::vector<char> seen(grid.cells().size(), 0);
  int components = 0;
  for (int r = 0; r < grid.height_cells(); ++r) {
    for (int c = 0; c < grid.width_cells(); ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * grid.width_cells() + c;
      if (seen[i] || grid.at({c, r}) != OccupancyGrid::kFree) continue;
      ++components;
      std::queue<CellIndex> queue;
      queue.push({c, r});
      seen[i] = 1;
      while (!queue.empty()) {
        const CellIndex cell = queue.front();
        queue.pop();
        for (const CellIndex d : {CellIndex{1, 0}, CellIndex{-1, 0}, CellIndex{0, 1}, CellIndex{0, -1}}) {
          const CellIndex n{cell.col + d.col, cell.row + d.row};
          if (!grid.IsFree(n)) continue;
          const std::size_t j = static_cast<std::size_t>(n.row) * grid.width_cells() + n.col;
          if (!seen[j]) {
            seen[j] = 1;
            queue.push(n);
          }
        }
      }
    }
  }
  return components;
}

class BothLayouts : public testing::TestWithParam<FloorLayout> {};

TEST_P(BothLayouts, FreeSpaceIsOneConnectedBuildingSurroundedByUnknown) {
  Rng rng(11);
  const FloorPlan plan = GenerateFloorPlan(Spec(GetParam()), {}, rng);
  const OccupancyGrid grid = RasterizeFloorPlan(plan, 0.1, 1.0);
  EXPECT_EQ(FreeComponents(grid), 1) << "every room must be reachable through a door";
  EXPECT_EQ(grid.width_cells(), 720);
  EXPECT_EQ(grid.height_cells(), 920);
  EXPECT_EQ(grid.at({0, 0}), OccupancyGrid::kUnknown);
  EXPECT_EQ(grid.at({grid.width_cells() - 1, grid.height_cells() - 1}), OccupancyGrid::kUnknown);
  const double free_m2 = grid.Count(OccupancyGrid::kFree) * 0.01;
  EXPECT_GT(free_m2, 0.75 * 70 * 90);  // walls take a few percent, cores a little more
  EXPECT_LT(free_m2, 0.98 * 70 * 90);
}

TEST_P(BothLayouts, EveryOfficeHasADoorAndWallsAreNotDuplicated) {
  Rng rng(5);
  const FloorPlan plan = GenerateFloorPlan(Spec(GetParam()), {}, rng);
  int offices = 0;
  for (const Room& room : plan.rooms) {
    if (room.kind != "office") continue;
    ++offices;
    int doors = 0;
    for (const Door& door : plan.doors) {
      const Point2d p = door.center_m;
      const bool on_boundary =
          p.x() >= room.min_m.x() - 1e-6 && p.x() <= room.max_m.x() + 1e-6 &&
          p.y() >= room.min_m.y() - 1e-6 && p.y() <= room.max_m.y() + 1e-6;
      doors += on_boundary ? 1 : 0;
    }
    EXPECT_GE(doors, 1) << room.name;
  }
  EXPECT_GT(offices, 40);
  // No two collinear wall pieces overlap (each physical wall once, for wall-crossing losses).
  for (std::size_t i = 0; i < plan.walls.size(); ++i) {
    for (std::size_t j = i + 1; j < plan.walls.size(); ++j) {
      const WallSegment &a = plan.walls[i], &b = plan.walls[j];
      const bool a_h = a.a_m.y() == a.b_m.y(), b_h = b.a_m.y() == b.b_m.y();
      if (a_h != b_h) continue;
      if (a_h && a.a_m.y() == b.a_m.y()) {
        EXPECT_LE(std::min(a.b_m.x(), b.b_m.x()) - std::max(a.a_m.x(), b.a_m.x()), 1e-9);
      } else if (!a_h && a.a_m.x() == b.a_m.x()) {
        EXPECT_LE(std::min(a.b_m.y(), b.b_m.y()) - std::max(a.a_m.y(), b.a_m.y()), 1e-9);
      }
    }
  }
  std::set<WallMaterial> materials;
  for (const WallSegment& w : plan.walls) materials.insert(w.material);
  EXPECT_TRUE(materials.count(WallMaterial::kConcrete));
  EXPECT_TRUE(materials.count(WallMaterial::kDrywall));
}

INSTANTIATE_TEST_SUITE_P(Layouts, BothLayouts,
                         testing::Values(FloorLayout::kCorridors, FloorLayout::kSquare),
                         [](const testing::TestParamInfo<FloorLayout>& param_info) {
                           return std::string(FloorLayoutName(param_info.param));
                         });

TEST(FloorGenerator, LayoutsDiffer) {
  Rng a(1), b(1);
  const FloorPlan corridors = GenerateFloorPlan(Spec(FloorLayout::kCorridors), {}, a);
  const FloorPlan square = GenerateFloorPlan(Spec(FloorLayout::kSquare), {}, b);
  auto count = [](const FloorPlan& plan, const char* kind) {
    int n = 0;
    for (const Room& r : plan.rooms) n += r.kind == kind ? 1 : 0;
    return n;
  };
  EXPECT_EQ(count(corridors, "square"), 0);
  EXPECT_EQ(count(square, "square"), 1);
  EXPECT_GE(count(corridors, "corridor"), 6);
  EXPECT_FALSE(square.obstacles_m.empty());  // pillars
  EXPECT_TRUE(std::any_of(square.walls.begin(), square.walls.end(),
                          [](const WallSegment& w) { return w.material == WallMaterial::kGlass; }));
}

TEST(FloorGenerator, SameSeedSameFloorDifferentSeedDifferentFloor) {
  const FloorSpec spec = Spec(FloorLayout::kCorridors, "3F");
  Rng a(21), b(21), c(22);
  const Floor fa = GenerateFloor(spec, 0, a), fb = GenerateFloor(spec, 0, b), fc = GenerateFloor(spec, 0, c);
  EXPECT_EQ(fa.map, fb.map);
  EXPECT_EQ(fa.aps, fb.aps);
  EXPECT_FALSE(fa.map == fc.map);
}

TEST(FloorGenerator, TooSmallBuildingIsAConfigError) {
  FloorSpec spec = Spec(FloorLayout::kSquare);
  spec.width_m = 25;
  spec.height_m = 25;
  Rng rng(1);
  EXPECT_THROW(GenerateFloorPlan(spec, {}, rng), ConfigError);
  FloorGeneratorParams bad;
  bad.door_width_m = 3.0;
  EXPECT_THROW(GenerateFloorPlan(Spec(FloorLayout::kCorridors), bad, rng), ConfigError);
}

TEST(ApPlacement, InstallerPlacementOnDefaultFloors) {
  const ScenarioParams scenario = DefaultScenario();
  std::set<Bssid> all_bssids;
  Rng root(scenario.seed);
  for (std::size_t i = 0; i < scenario.floors.size(); ++i) {
    FloorSpec spec = scenario.floors[i];
    spec.resolution_m = 0.1;
    const Floor floor = GenerateFloor(spec, static_cast<int>(i), root);
    ASSERT_EQ(static_cast<int>(floor.aps.size()), spec.access_points);
    std::vector<Point2d> positions;
    for (const AccessPoint& ap : floor.aps.aps()) {
      ASSERT_TRUE(ap.IsDualBand() && ap.position_m);
      EXPECT_EQ(ap.bssid[1]->value() - ap.bssid[0]->value(), 0x10u) << ap.name;
      EXPECT_EQ(ap.bssid[0]->octet(0), 0xd4);
      EXPECT_TRUE(all_bssids.insert(*ap.bssid[0]).second);
      EXPECT_TRUE(all_bssids.insert(*ap.bssid[1]).second);
      const auto cell = floor.map.CellAt(*ap.position_m);
      ASSERT_TRUE(cell);
      EXPECT_EQ(floor.map.at(*cell), OccupancyGrid::kFree) << ap.name;
      positions.push_back(*ap.position_m);
    }
    // Spread: no two APs closer than 6 m, and every point of the floor within 25 m of one.
    for (std::size_t a = 0; a < positions.size(); ++a) {
      for (std::size_t b = a + 1; b < positions.size(); ++b) {
        EXPECT_GT(DistanceM(positions[a], positions[b]), 6.0) << a << " " << b;
      }
    }
    for (double x = 2; x < 70; x += 4) {
      for (double y = 2; y < 90; y += 4) {
        double nearest = 1e9;
        for (const Point2d& p : positions) nearest = std::min(nearest, DistanceM(p, Point2d(x, y)));
        EXPECT_LT(nearest, 25.0) << x << "," << y;
      }
    }
  }
}

}  // namespace
}  // namespace auf::robot
