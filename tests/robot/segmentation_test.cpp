#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <set>
#include <utility>

#include "auf/core/error.hpp"
#include "auf/core/io/map_io.hpp"
#include "auf/core/io/raster_image_io.hpp"
#include "auf/robot/segmentation/evaluation.hpp"
#include "auf/robot/segmentation/maoris.hpp"
#include "support/test_support.hpp"

namespace auf::robot {
namespace {

// A corridor (y in [0, 2) m) along x in [0, 12) m with three 4 x 4 m rooms above it (y in
// [2.2, 6.2) m), each behind a door (0.9 m unless told); walls 0.2 m thick, drawn at any resolution.
OccupancyGrid CorridorWithRooms(double res, double wall_m = 0.2, double door_m = 0.9) {
  const double width_m = 12.4, height_m = 6.6;
  const int w = static_cast<int>(std::lround(width_m / res)), h = static_cast<int>(std::lround(height_m / res));
  OccupancyGrid map(w, h, res, {}, OccupancyGrid::kOccupied);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double x = (c + 0.5) * res - 0.2, y = (r + 0.5) * res - 0.2;
      const bool corridor = x >= 0 && x < 12 && y >= 0 && y < 2;
      const int room = static_cast<int>(std::floor(x / 4));
      const double room_x = x - room * 4;
      const bool in_room = x >= 0 && x < 12 && y >= 2 + wall_m && y < 6.2 && room_x >= wall_m / 2 && room_x < 4 - wall_m / 2;
      const bool door = x >= 0 && x < 12 && y >= 2 && y < 2 + wall_m && std::abs(room_x - 2) < door_m / 2;
      if (corridor || in_room || door) map.at({c, r}) = OccupancyGrid::kFree;
    }
  }
  return map;
}

std::int32_t LabelAt(const RegionLabels& labels, const Point2d& p) { return labels.at(*labels.geometry.CellAt(p)); }

TEST(Segmentation, FindsTheRoomsAndTheCorridor) {
  const OccupancyGrid map = CorridorWithRooms(0.05);
  const SegmentationResult result = SegmentMap(map);
  EXPECT_EQ(result.region_count, 4);
  std::set<std::int32_t> rooms;
  for (double x : {1.8, 5.8, 9.8}) rooms.insert(LabelAt(result.regions, {x, 4.4}));
  EXPECT_EQ(rooms.size(), 3u);
  EXPECT_EQ(rooms.count(0), 0u);
  const std::int32_t corridor = LabelAt(result.regions, {0.5, 1.0});
  EXPECT_NE(corridor, 0);
  EXPECT_EQ(LabelAt(result.regions, {11.5, 1.0}), corridor);
  EXPECT_EQ(rooms.count(corridor), 0u);
  // Stages shrink: many zones of equal value, fewer after ripples, the regions at the end.
  EXPECT_GT(CountRegions(result.grouped), CountRegions(result.ripples_removed));
  EXPECT_GE(CountRegions(result.ripples_removed), CountRegions(result.merged));
  EXPECT_GE(CountRegions(result.merged), result.region_count);
  // The free-space image of a 2 m corridor is 1 m along its middle; rooms reach 1.9 m.
  EXPECT_NEAR(result.free_space_m.Sample({6.0, 1.0}), 1.0, 0.051);
  EXPECT_NEAR(result.free_space_m.Sample({5.8, 4.4}), 1.9, 0.051);
  // Labels cover only the map's free cells.
  for (std::size_t i = 0; i < map.cells().size(); ++i) {
    if (map.cells()[i] != OccupancyGrid::kFree) {
      ASSERT_EQ(result.regions.labels[i], 0);
    }
  }
}

TEST(Segmentation, SplitsRoomsBehindDoorsInThinWalls) {
  // Two-cell walls: each room's discs bulge through its door into the corridor.
  const OccupancyGrid map = CorridorWithRooms(0.05, 0.1);
  const SegmentationResult result = SegmentMap(map);
  EXPECT_EQ(result.region_count, 4);
  EXPECT_NE(LabelAt(result.regions, {1.8, 4.4}), LabelAt(result.regions, {5.8, 4.4}));
}

// Cells free in the map that the segmentation closed as a doorway.
int BridgedCells(const OccupancyGrid& map, const SegmentationResult& result) {
  int bridged = 0;
  for (std::size_t i = 0; i < map.cells().size(); ++i) {
    if (map.cells()[i] == OccupancyGrid::kFree && result.regions.labels[i] != 0 && result.cleaned.labels[i] == 0) ++bridged;
  }
  return bridged;
}

TEST(Segmentation, ClosesDoorsInStraightWallsButNotWideOpenings) {
  // Each 0.9 m door of the corridor's wall is drawn shut (one cell line across it, about 18 cells
  // each at 0.05 m); the door cells still belong to a region.
  SegmentationParams on;
  on.bridge_max_gap_m = 1.0;
  const OccupancyGrid doors = CorridorWithRooms(0.05, 0.1);
  const SegmentationResult closed = SegmentMap(doors, on);
  EXPECT_EQ(closed.region_count, 4);
  EXPECT_GE(BridgedCells(doors, closed), 3 * 17);
  EXPECT_LE(BridgedCells(doors, closed), 3 * 2 * 19);
  for (double x : {2.0, 6.0, 10.0}) EXPECT_NE(LabelAt(closed.regions, {x, 2.05}), 0) << "door at x = " << x;
  const SegmentationResult open = SegmentMap(doors);  // off by default
  EXPECT_EQ(BridgedCells(doors, open), 0);
  EXPECT_EQ(open.region_count, 4);
  // Openings of 2.4 m are no doors: nothing closes, and every room stays its own region.
  const OccupancyGrid wide = CorridorWithRooms(0.05, 0.1, 2.4);
  EXPECT_EQ(BridgedCells(wide, SegmentMap(wide, on)), 0);
}

TEST(Segmentation, SmallZonesOpenWideOntoANeighbourAreFragmentsOfIt) {
  // A 6 x 2.5 m room with a 0.4 x 0.7 m pillar 2 m from one end: the pillar cuts a 5 m2 zone off
  // that opens onto the rest of the room on both sides of it.
  auto room = [](double wall_x, double door_from, double door_to, bool pillar) {
    const double res = 0.05;
    const int w = static_cast<int>(std::lround(6.4 / res)), h = static_cast<int>(std::lround(2.9 / res));
    OccupancyGrid map(w, h, res, {}, OccupancyGrid::kOccupied);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const double x = (c + 0.5) * res - 0.2, y = (r + 0.5) * res - 0.2;
        const bool inside = x >= 0 && x < 6 && y >= 0 && y < 2.5;
        const bool blocked = pillar ? (x >= 2 && x < 2.4 && y >= 0.9 && y < 1.6)
                                    : (x >= wall_x && x < wall_x + 0.2 && !(y >= door_from && y < door_to));
        if (inside && !blocked) map.at({c, r}) = OccupancyGrid::kFree;
      }
    }
    return map;
  };
  SegmentationParams off;
  off.fragment_area_m2 = 0;
  const OccupancyGrid pillar = room(0, 0, 0, true);
  EXPECT_EQ(SegmentMap(pillar, off).region_count, 2);
  EXPECT_EQ(SegmentMap(pillar).region_count, 1);
  // Only a neighbour of similar value takes a fragment: asked for equal values, the two parts stay.
  SegmentationParams equal_values;
  equal_values.fragment_value_ratio = 1.0;
  EXPECT_EQ(SegmentMap(pillar, equal_values).region_count, 2);
  // A 6 m2 closet behind a 0.9 m door is a room, not a fragment.
  const OccupancyGrid closet = room(2.5, 0.8, 1.7, false);
  const SegmentationResult result = SegmentMap(closet);
  EXPECT_EQ(result.region_count, 2);
  EXPECT_NE(LabelAt(result.regions, {1.2, 1.2}), LabelAt(result.regions, {4.5, 1.2}));
}

TEST(Segmentation, TheSameParametersHoldAtAnyResolution) {
  for (double res : {0.025, 0.05, 0.1}) {
    EXPECT_EQ(SegmentMap(CorridorWithRooms(res)).region_count, 4) << res << " m per cell";
  }
}

TEST(Segmentation, CleansRaysAndSpeckleOfRawSlamMaps) {
  OccupancyGrid map = CorridorWithRooms(0.05);
  // Unknown space beyond the south wall, with laser rays (one-cell free lines) reaching into it
  // through gaps, unknown speckle and a chair leg inside a room.
  OccupancyGrid raw(map.width_cells(), map.height_cells() + 80, 0.05, Pose2d{Point2d(0, -4.0), 0}, OccupancyGrid::kUnknown);
  for (int r = 0; r < map.height_cells(); ++r) {
    for (int c = 0; c < map.width_cells(); ++c) raw.at({c, r + 80}) = map.at({c, r});
  }
  for (int ray = 0; ray < 8; ++ray) {
    const int c0 = 20 + ray * 28;
    raw.at({c0, 80}) = OccupancyGrid::kFree;  // a gap in the wall
    for (int k = 1; k < 70; ++k) raw.at({c0 + (ray % 3 - 1) * k / 4, 80 - k}) = OccupancyGrid::kFree;
  }
  raw.at({60, 80 + 20}) = OccupancyGrid::kUnknown;
  raw.at({61, 80 + 20}) = OccupancyGrid::kUnknown;
  raw.at({36, 80 + 90}) = OccupancyGrid::kOccupied;
  const SegmentationResult result = SegmentMap(raw);
  EXPECT_EQ(result.region_count, 4);
  EXPECT_EQ(LabelAt(result.regions, {1.0, -2.0}), 0) << "a laser ray became a region";
  EXPECT_NE(LabelAt(result.regions, {1.8, 4.4}), 0);
}

TEST(Segmentation, ARoomSeenOnlyThroughSparseRaysIsSizedByWhatTheMapSaw) {
  // The middle room (about 15 m2) seen as one laser ray in every four rows, unknown between them:
  // cleaning closes the gaps into a solid room, but the map saw only a quarter of it (under the
  // 4 m2 of min_region_area_m2), so it joins the corridor it was seen from. Fully seen, it is a room.
  const OccupancyGrid seen = CorridorWithRooms(0.05);
  OccupancyGrid glimpsed = seen;
  int observed = 0;
  for (int r = 0; r < seen.height_cells(); ++r) {
    for (int c = 0; c < seen.width_cells(); ++c) {
      const double x = (c + 0.5) * 0.05 - 0.2, y = (r + 0.5) * 0.05 - 0.2;
      if (x < 4.1 || x >= 7.9 || y < 2.3 || seen.at({c, r}) != OccupancyGrid::kFree) continue;
      if (r % 4 != 0) {
        glimpsed.at({c, r}) = OccupancyGrid::kUnknown;
      } else {
        ++observed;
      }
    }
  }
  ASSERT_LT(observed * 0.05 * 0.05, SegmentationParams{}.min_region_area_m2);
  const SegmentationResult full = SegmentMap(seen), sparse = SegmentMap(glimpsed);
  EXPECT_EQ(full.region_count, 4);
  EXPECT_NE(LabelAt(full.regions, {6.0, 4.0}), LabelAt(full.regions, {6.0, 1.0}));
  EXPECT_EQ(sparse.region_count, 3);
  EXPECT_NE(LabelAt(sparse.cleaned, {6.0, 4.1}), 0) << "cleaning should have closed the gaps between the rays";
  const CellIndex on_ray{123, 84};  // x 6.0 m, y 4.0 m: a row the map saw
  ASSERT_EQ(glimpsed.at(on_ray), OccupancyGrid::kFree);
  EXPECT_EQ(sparse.regions.at(on_ray), LabelAt(sparse.regions, {6.0, 1.0}));
}

// A map of width_m x height_m at `res` whose free cells are those `free(x, y)` says (x, y from a
// 0.2 m margin); every other cell within 0.2 m of free space is wall, the rest unknown, as in a map
// a robot built (solid blocks of wall would give the Hough transform lines in every direction).
template <typename Free>
OccupancyGrid BuiltMap(double width_m, double height_m, double res, Free free) {
  OccupancyGrid map(static_cast<int>(std::lround(width_m / res)), static_cast<int>(std::lround(height_m / res)), res, {},
                    OccupancyGrid::kUnknown);
  for (int r = 0; r < map.height_cells(); ++r) {
    for (int c = 0; c < map.width_cells(); ++c) {
      if (free((c + 0.5) * res - 0.2, (r + 0.5) * res - 0.2)) map.at({c, r}) = OccupancyGrid::kFree;
    }
  }
  const OccupancyGrid seen = map;
  const int wall = static_cast<int>(std::lround(0.2 / res));
  for (int r = 0; r < map.height_cells(); ++r) {
    for (int c = 0; c < map.width_cells(); ++c) {
      if (seen.at({c, r}) == OccupancyGrid::kFree) continue;
      for (int dr = -wall; dr <= wall && map.at({c, r}) == OccupancyGrid::kUnknown; ++dr) {
        for (int dc = -wall; dc <= wall; ++dc) {
          const CellIndex q{c + dc, r + dr};
          if (seen.Contains(q) && seen.at(q) == OccupancyGrid::kFree) {
            map.at({c, r}) = OccupancyGrid::kOccupied;
            break;
          }
        }
      }
    }
  }
  return map;
}

TEST(Segmentation, CubiclesOpenOntoACorridorAreClosedAcrossTheirMouths) {
  // A corridor (y in [0, 2) m, x in [0, 14) m) with a block of four doorless 3 x 2 m cubicles
  // above it (x in [1, 13) m, between 0.1 m partitions, a back wall behind) and an aisle beside
  // the block at each end; walls 0.2 m, at 0.05 m per cell.
  const OccupancyGrid map = BuiltMap(14.4, 4.5, 0.05, [](double x, double y) {
    const double in_cubicle = (x - 1.0) - 3.0 * std::floor((x - 1.0) / 3.0);
    const bool corridor = x >= 0 && x < 14 && y >= 0 && y < 2;
    const bool cubicle = x >= 1 && x < 13 && y >= 2 && y < 4.1 && in_cubicle >= 0.05 && in_cubicle < 2.95;
    const bool aisle = ((x >= 0 && x < 0.75) || (x >= 13.25 && x < 14)) && y >= 2 && y < 4.1;
    return corridor || cubicle || aisle;
  });
  const SegmentationResult result = SegmentMap(map);
  EXPECT_EQ(result.region_count, 5);
  std::set<std::int32_t> cubicles;
  for (double x : {2.5, 5.5, 8.5, 11.5}) cubicles.insert(LabelAt(result.regions, {x, 3.2}));
  EXPECT_EQ(cubicles.size(), 4u);
  EXPECT_EQ(cubicles.count(LabelAt(result.regions, {7.0, 0.8})), 0u) << "a cubicle is part of the corridor";
  SegmentationParams off;
  off.alcove_max_width_m = 0;
  EXPECT_LT(SegmentMap(map, off).region_count, 5);
  SegmentationParams bad;
  bad.alcove_min_depth_m = 3.0;  // beyond alcove_max_depth_m
  EXPECT_THROW(SegmentMap(map, bad), ConfigError);
  bad = {};
  bad.alcove_min_width_m = 4.0;  // beyond alcove_max_width_m
  EXPECT_THROW(SegmentMap(map, bad), ConfigError);
}

TEST(Segmentation, DoorsFacingEachOtherAcrossACorridorDoNotCutIt) {
  // A 2 m corridor along x in [0, 16) m with 4 x 4 m rooms on both sides, their 0.9 m doors facing
  // each other: the jambs on the two sides pair up as a mouth, but no wall stands behind it.
  const OccupancyGrid map = BuiltMap(16.4, 10.8, 0.05, [](double x, double y) {
    const double room_x = x - 4.0 * std::floor(x / 4.0);
    const bool inside_x = x >= 0 && x < 16;
    const bool corridor = inside_x && y >= 4.2 && y < 6.2;
    const bool rooms = inside_x && room_x >= 0.1 && room_x < 3.9 && ((y >= 0 && y < 4.0) || (y >= 6.4 && y < 10.4));
    const bool door = inside_x && std::abs(room_x - 2) < 0.45 && ((y >= 4.0 && y < 4.2) || (y >= 6.2 && y < 6.4));
    return corridor || rooms || door;
  });
  const SegmentationResult result = SegmentMap(map);
  EXPECT_EQ(result.region_count, 9);
  const std::int32_t corridor = LabelAt(result.regions, {1.0, 5.2});
  for (double x : {3.0, 6.0, 10.0, 15.0}) EXPECT_EQ(LabelAt(result.regions, {x, 5.2}), corridor) << "x = " << x;
}

TEST(Segmentation, RegionsOnlyGivesTheSameRegionsWithoutTheStageLayers) {
  const OccupancyGrid map = CorridorWithRooms(0.05);
  const SegmentationResult all = SegmentMap(map);
  const SegmentationResult regions = SegmentMap(map, {}, SegmentationLayers::kRegionsOnly);
  EXPECT_EQ(regions.regions.labels, all.regions.labels);
  EXPECT_EQ(regions.region_count, all.region_count);
  EXPECT_FALSE(all.free_space_m.values.empty());
  EXPECT_FALSE(all.grouped.labels.empty());
  EXPECT_TRUE(regions.free_space_m.values.empty());
  EXPECT_TRUE(regions.distance_m.values.empty());
  EXPECT_TRUE(regions.cleaned.labels.empty());
  EXPECT_TRUE(regions.grouped.labels.empty());
  EXPECT_TRUE(regions.ripples_removed.labels.empty());
  EXPECT_TRUE(regions.merged.labels.empty());
}

TEST(Segmentation, IsDeterministicAndRejectsBadInput) {
  const OccupancyGrid map = CorridorWithRooms(0.05);
  EXPECT_EQ(SegmentMap(map).regions.labels, SegmentMap(map).regions.labels);
  EXPECT_THROW(SegmentMap(OccupancyGrid(50, 50, 0.05, {}, OccupancyGrid::kOccupied)), EmptyCoverage);
  SegmentationParams bad;
  bad.merge_value_ratio = 1.5;
  try {
    SegmentMap(map, bad);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("merge_value_ratio"), std::string::npos) << e.what();
  }
  for (auto [field, set] : std::initializer_list<std::pair<const char*, void (*)(SegmentationParams&)>>{
           {"bridge_max_gap_m", [](SegmentationParams& p) { p.bridge_max_gap_m = -1; }},
           {"bridge_min_support_m", [](SegmentationParams& p) { p.bridge_min_support_m = 0; }},
           {"bridge_support_fraction", [](SegmentationParams& p) { p.bridge_support_fraction = 1.5; }},
           {"fragment_area_m2", [](SegmentationParams& p) { p.fragment_area_m2 = -1; }},
           {"fragment_contour_fraction", [](SegmentationParams& p) { p.fragment_contour_fraction = 0; }},
           {"fragment_value_ratio", [](SegmentationParams& p) { p.fragment_value_ratio = std::nan(""); }}}) {
    SegmentationParams params;
    set(params);
    try {
      SegmentMap(map, params);
      ADD_FAILURE() << field << ": no ConfigError";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

// Ground truth image of CorridorWithRooms at 0.05 m: free cells white, the door cells closed by
// a black line, everything else black; image row 0 = the grid's top row.
RasterImage GroundTruthImage(const OccupancyGrid& map) {
  RasterImage image;
  image.width_px = map.width_cells();
  image.height_px = map.height_cells();
  image.channels = 1;
  image.pixels.assign(static_cast<std::size_t>(image.width_px) * image.height_px, 0);
  for (int r = 0; r < map.height_cells(); ++r) {
    for (int c = 0; c < map.width_cells(); ++c) {
      const Point2d p = map.CellCenter({c, r});
      const bool door = p.y() >= 2.2 && p.y() < 2.4;  // the door cells (layout y in [2, 2.2) m)
      if (map.at({c, r}) == OccupancyGrid::kFree && !door) {
        image.pixels[static_cast<std::size_t>(map.height_cells() - 1 - r) * image.width_px + c] = 255;
      }
    }
  }
  return image;
}

TEST(SegmentationEvaluation, PerfectSegmentationScoresOneAndAMergeScoresLess) {
  const OccupancyGrid map = CorridorWithRooms(0.05);
  const GridGeometry geometry{map.width_cells(), map.height_cells(), 0.05, map.origin().position_m};
  const GroundTruth truth = GroundTruthFromImage(GroundTruthImage(map), geometry);
  EXPECT_EQ(truth.room_count, 4);
  const SegmentationScores perfect = EvaluateSegmentation(truth.ipa_rooms, truth);
  EXPECT_DOUBLE_EQ(perfect.recall_mean, 1.0);
  EXPECT_DOUBLE_EQ(perfect.precision_mean, 1.0);
  EXPECT_GT(perfect.mcc, 0.98);
  EXPECT_EQ(perfect.segments, 4);
  EXPECT_EQ(perfect.matched, 4);
  // Our segmentation of the map: near-perfect (door cells are extra precision losses only).
  const SegmentationScores ours = EvaluateSegmentation(SegmentMap(map).regions, truth);
  EXPECT_GT(ours.mcc, 0.95);
  EXPECT_GT(ours.recall_mean, 0.97);
  EXPECT_GT(ours.precision_mean, 0.97);
  // Two rooms merged: one of them is left unmatched and adds 0 to the mean.
  RegionLabels merged = truth.ipa_rooms;
  const std::int32_t a = LabelAt(merged, {1.8, 4.4}), b = LabelAt(merged, {5.8, 4.4});
  for (std::int32_t& id : merged.labels) {
    if (id == b) id = a;
  }
  const SegmentationScores worse = EvaluateSegmentation(merged, truth);
  EXPECT_EQ(worse.matched, 3);
  EXPECT_LT(worse.mcc, 0.8);
  EXPECT_LT(worse.precision_mean, 0.95);
  EXPECT_DOUBLE_EQ(worse.recall_mean, 1.0);
}

TEST(SegmentationEvaluation, GroundTruthSpecksNoSegmentReachesAreNotScored) {
  // ipa GT images carry white specks outside the walls (Freiburg101_scan has six, 9-110 px, by
  // its doors). Only cells labelled in both images count, so a speck no segment reaches is no
  // room for the MCC; a speck a segment does reach is one, matched or unmatched.
  const OccupancyGrid map = CorridorWithRooms(0.05);
  const GridGeometry geometry{map.width_cells(), map.height_cells(), 0.05, map.origin().position_m};
  RasterImage image = GroundTruthImage(map);
  const SegmentationScores clean = EvaluateSegmentation(GroundTruthFromImage(image, geometry).ipa_rooms,
                                                        GroundTruthFromImage(image, geometry));
  // A 6x2 px white speck in the outer wall below the corridor (grid rows 0-1 of the wall's 0-3,
  // so not touching the corridor's white).
  for (int y = image.height_px - 2; y < image.height_px; ++y) {
    for (int x = 40; x < 46; ++x) image.pixels[static_cast<std::size_t>(y) * image.width_px + x] = 255;
  }
  const GroundTruth specked = GroundTruthFromImage(image, geometry);
  const SegmentationScores ours = EvaluateSegmentation(SegmentMap(map).regions, specked);
  EXPECT_GT(ours.mcc, 0.95);
  EXPECT_EQ(ours.matched, 4);
  EXPECT_NEAR(EvaluateSegmentation(GroundTruthFromImage(GroundTruthImage(map), geometry).ipa_rooms, specked).mcc,
              clean.mcc, 1e-12);
  // A segment that labels the speck's cells makes it a room of the score again.
  RegionLabels reaching = SegmentMap(map).regions;
  for (int r = 0; r < 2; ++r) {
    for (int c = 40; c < 46; ++c) reaching.labels[static_cast<std::size_t>(r) * geometry.width_cells + c] = 99;
  }
  EXPECT_EQ(EvaluateSegmentation(reaching, specked).matched, 5);
}

TEST(SegmentationEvaluation, ColourGroundTruthDropsStrayColoursAndAlignsSizes) {
  // Two flat colour rooms, a stray anti-aliased colour of 20 px, and the image 1 px wider and
  // taller than the grid (ROSE2's GTs): aligned at the top-left corner and cropped.
  RasterImage image;
  image.width_px = 41;
  image.height_px = 31;
  image.channels = 3;
  image.pixels.assign(static_cast<std::size_t>(41) * 31 * 3, 0);
  auto paint = [&image](int x, int y, std::uint32_t rgb) {
    const std::size_t at = (static_cast<std::size_t>(y) * 41 + x) * 3;
    image.pixels[at] = static_cast<std::uint8_t>(rgb >> 16);
    image.pixels[at + 1] = static_cast<std::uint8_t>(rgb >> 8);
    image.pixels[at + 2] = static_cast<std::uint8_t>(rgb);
  };
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) paint(x, y, x < 20 ? 0xff0000u : 0x00ff00u);
  }
  for (int k = 0; k < 20; ++k) paint(k, 0, 0x123456u);
  const GridGeometry geometry{40, 30, 0.05, Point2d::Zero()};
  const GroundTruth truth = GroundTruthFromImage(image, geometry);
  EXPECT_EQ(truth.room_count, 2);
  EXPECT_EQ(truth.ipa_rooms.labels.size(), geometry.size());
  EXPECT_EQ(truth.ipa_rooms.at({0, 29}), 0);  // the stray colour (image row 0 = grid top row)
  EXPECT_NE(truth.ipa_rooms.at({0, 0}), truth.ipa_rooms.at({39, 0}));
  EXPECT_THROW(EvaluateSegmentation(RegionLabels{GridGeometry{10, 10, 0.05, {}}, std::vector<std::int32_t>(100, 1)}, truth),
               InputError);
}

TEST(SegmentationEvaluation, RealMapsFromTheSharedSet) {
  AUF_SKIP_WITHOUT_SHARED_DATA(shared);
  const auto dir = shared / "maps" / "ipa";
  if (!std::filesystem::exists(dir / "Freiburg52_scan.png")) GTEST_SKIP() << "ipa maps are absent";
  // Read as `auf segment` does: gray >= 250 free, at 0.05 m per pixel.
  RosMapMetadata metadata;
  metadata.image = dir / "Freiburg52_scan.png";
  metadata.free_thresh = 5.5 / 255.0;
  const SegmentationResult result = SegmentMap(ReadMapImage(metadata));
  const GroundTruth truth = GroundTruthFromImage(ReadRasterImage(dir / "Freiburg52_scan_gt_segmentation.png"), result.regions.geometry);
  const SegmentationScores scores = EvaluateSegmentation(result.regions, truth);
  EXPECT_EQ(truth.room_count, 10);
  EXPECT_GT(scores.mcc, 0.9);
  EXPECT_GT(scores.recall_mean, 0.95);
  EXPECT_GT(scores.precision_mean, 0.95);
  EXPECT_NEAR(result.region_count, truth.room_count, 2);
}

}  // namespace
}  // namespace auf::robot
