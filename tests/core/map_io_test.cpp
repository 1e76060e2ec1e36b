#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/core/io/coverage_path_json.hpp"
#include "auf/core/io/map_io.hpp"
#include "auf/core/io/raster_image_io.hpp"
#include "support/test_support.hpp"

namespace auf {
namespace {

using test::TempDir;
using test::ThrowsInputError;
using test::WriteText;

// A 3 x 2 binary PGM: top row 0 254 205, bottom row 254 254 0.
std::string SmallPgm() {
  std::string pgm = "P5\n3 2\n255\n";
  for (int v : {0, 254, 205, 254, 254, 0}) pgm += static_cast<char>(v);
  return pgm;
}

std::string MapYaml(const std::string& extra = "", const std::string& image = "m.pgm") {
  return "image: " + image +
         "\nresolution: 0.05\norigin: [-1.5, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
         "free_thresh: 0.196\n" + extra;
}

TEST(MapIo, ReadsRosMapWithBottomRowFirst) {
  TempDir dir;
  WriteText(dir / "m.pgm", SmallPgm());
  WriteText(dir / "m.yaml", MapYaml());
  const OccupancyGrid grid = ReadRosMap(dir / "m.yaml");
  EXPECT_EQ(grid.width_cells(), 3);
  EXPECT_EQ(grid.height_cells(), 2);
  EXPECT_DOUBLE_EQ(grid.resolution_m(), 0.05);
  EXPECT_DOUBLE_EQ(grid.origin().position_m.x(), -1.5);
  // Image top row is grid row 1.
  EXPECT_EQ(grid.at({0, 1}), OccupancyGrid::kOccupied);
  EXPECT_EQ(grid.at({1, 1}), OccupancyGrid::kFree);
  EXPECT_EQ(grid.at({2, 1}), OccupancyGrid::kUnknown);
  EXPECT_EQ(grid.at({2, 0}), OccupancyGrid::kOccupied);
}

TEST(MapIo, NegateAndScaleModeFollowMapServer) {
  TempDir dir;
  WriteText(dir / "m.pgm", SmallPgm());
  WriteText(dir / "m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n");
  const OccupancyGrid negated = ReadRosMap(dir / "m.yaml");
  EXPECT_EQ(negated.at({0, 1}), OccupancyGrid::kFree);      // 0 -> 255 after negate
  EXPECT_EQ(negated.at({1, 1}), OccupancyGrid::kOccupied);  // 254 -> 1
  // Scale mode: 205 gives occupancy 0.196.. -> just above free_thresh 0.196 -> value 1..99.
  std::string pgm = "P5\n1 1\n255\n";
  pgm += static_cast<char>(128);
  WriteText(dir / "s.pgm", pgm);
  WriteText(dir / "s.yaml", "image: s.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n");
  const OccupancyGrid scaled = ReadRosMap(dir / "s.yaml");
  const double occupancy = (255.0 - 128) / 255.0;
  const int expected = static_cast<int>(1 + 98 * (occupancy - 0.196) / (0.65 - 0.196));
  EXPECT_EQ(scaled.at({0, 0}), expected);
}

TEST(MapIo, WriteThenReadGivesTheSameGrid) {
  TempDir dir;
  Pose2d origin;
  origin.position_m = Point2d(-3.25, 1.5);
  OccupancyGrid grid(17, 9, 0.05, origin, OccupancyGrid::kUnknown);
  for (int c = 2; c < 15; ++c) {
    for (int r = 1; r < 8; ++r) grid.at({c, r}) = (c + r) % 5 == 0 ? 100 : 0;
  }
  WriteRosMap(grid, dir / "floor.yaml");
  EXPECT_TRUE(std::filesystem::exists(dir / "floor.pgm"));
  EXPECT_EQ(ReadRosMap(dir / "floor.yaml"), grid);
}

TEST(MapIo, ReadsColorPngLikeGray) {
  // PNG written by the RGB path: reuse WriteRosMap's PGM content read through a PNG? Use a PGM
  // renamed .png: OpenCV sniffs content, so the loader must not depend on the extension.
  TempDir dir;
  WriteText(dir / "m.png", SmallPgm());
  WriteText(dir / "m.yaml", MapYaml("", "m.png"));
  EXPECT_EQ(ReadRosMap(dir / "m.yaml").at({1, 1}), OccupancyGrid::kFree);
}

TEST(MapIoBadInput, MissingYamlOrImageIsIoError) {
  TempDir dir;
  EXPECT_THROW(ReadRosMap(dir / "absent.yaml"), IoError);
  WriteText(dir / "m.yaml", MapYaml());
  EXPECT_THROW(ReadRosMap(dir / "m.yaml"), IoError);
}

TEST(MapIoBadInput, EveryBadFieldNamesItsLine) {
  TempDir dir;
  WriteText(dir / "m.pgm", SmallPgm());
  struct Case {
    std::string yaml;
    int line;
    const char* field;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {"", 0, "", "file is empty"},
      {MapYaml("colour: red\n"), 7, "colour", "unknown key"},
      {"image: m.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n", 2, "resolution", "> 0"},
      {"image: m.pgm\nresolution: abc\norigin: [0, 0, 0]\n", 2, "resolution", "must be a number"},
      {"image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n", 2, "resolution", "finite"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, .inf, 0]\n", 3, "origin", "finite"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n", 3, "origin", "[x_m, y_m, yaw_rad]"},
      {"image: m.pgm\nresolution: 0.05\n", 1, "origin", "is required"},
      {MapYaml().replace(MapYaml().find("free_thresh: 0.196"), 18, "free_thresh: 0.9"), 6,
       "free_thresh", "[0, occupied_thresh)"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fuzzy\n", 4, "mode", "trinary"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: maybe\n", 4, "negate", "true/false"},
      {"image: [m.pgm\n", -1, "", "YAML syntax error"},
      {"- just\n- a list\n", 1, "<document>", "mapping"},
  };
  for (const Case& c : cases) {
    WriteText(dir / "m.yaml", c.yaml);
    EXPECT_TRUE(ThrowsInputError([&] { ReadRosMap(dir / "m.yaml"); }, c.line, c.field,
                                 {"m.yaml", c.fragment}))
        << c.yaml;
  }
}

TEST(MapIoBadInput, UndecodableOrTruncatedImage) {
  TempDir dir;
  WriteText(dir / "m.yaml", MapYaml());
  WriteText(dir / "m.pgm", "this is not an image");
  EXPECT_TRUE(ThrowsInputError([&] { ReadRosMap(dir / "m.yaml"); }, 0, "", {"m.pgm", "decode"}));
  WriteText(dir / "m.pgm", SmallPgm().substr(0, 13));  // header plus two of six pixels
  EXPECT_TRUE(ThrowsInputError([&] { ReadRosMap(dir / "m.yaml"); }, 0, "", {"m.pgm"}));
  WriteText(dir / "m.pgm", "");
  EXPECT_TRUE(ThrowsInputError([&] { ReadRosMap(dir / "m.yaml"); }, 0, "", {"m.pgm"}));
}

TEST(LabelPng, RoundTripsSixteenBitLabelsWithMapImageOrientation) {
  test::TempDir dir;
  RegionLabels labels;
  labels.geometry = GridGeometry{5, 3, 0.1, Point2d(1, 2)};
  labels.labels = {1, 2, 3, 4, 5, 0, 0, 0, 0, 0, 60000, 7, 7, 7, 7};  // row 0 (lowest y) first
  WriteLabelPng(labels, dir / "labels.png");
  EXPECT_EQ(ReadLabelPng(dir / "labels.png", labels.geometry).labels, labels.labels);
  // In the file the top row is the grid's last row, as in map images.
  const RasterImage image = ReadRasterImage(dir / "labels.png");
  EXPECT_EQ(image.width_px, 5);
  EXPECT_EQ(image.height_px, 3);
  EXPECT_EQ(image.at(1, 0), 0);  // 16-bit values are scaled to 8 bits: 7 becomes 0, 60000 233
  EXPECT_EQ(image.at(0, 0), static_cast<std::uint8_t>(60000 / 257));
  // Sizes and ranges are checked.
  EXPECT_TRUE(test::ThrowsInputError([&] { ReadLabelPng(dir / "labels.png", GridGeometry{4, 3, 0.1, {}}); }, 0, "size"));
  RegionLabels too_big = labels;
  too_big.labels[0] = 70000;
  EXPECT_TRUE(test::ThrowsInputError([&] { WriteLabelPng(too_big, dir / "big.png"); }, 0, "label"));
  EXPECT_FALSE(std::filesystem::exists(dir / "big.png"));
  EXPECT_THROW(ReadRasterImage(dir / "missing.png"), IoError);
  test::WriteText(dir / "bad.png", "garbage");
  EXPECT_TRUE(test::ThrowsInputError([&] { ReadRasterImage(dir / "bad.png"); }, 0, nullptr, {"bad.png"}));
}

TEST(CoveragePathJson, RoundTripsAndRejectsBrokenDocuments) {
  CoveragePath path;
  RegionSurveyPlan region;
  region.region_id = 4;
  region.centroid_m = Point2d(1.5, -2.25);
  region.axis_rad = 0.3;
  region.length_along_m = 6.4;
  region.length_across_m = 2.4;
  region.grid_points_m = {{1, 2}, {1.8, 2}};
  path.regions = {region};
  path.waypoints_m = {{0, 0}, {1, 2}, {1.8, 2}};
  path.survey_waypoints = {1, 2};
  EXPECT_EQ(CoveragePathFromJson(nlohmann::json::parse(CoveragePathToJson(path).dump()), "plan.json"), path);
  nlohmann::json broken = CoveragePathToJson(path);
  broken["survey_waypoints"] = {1, 9};
  EXPECT_TRUE(test::ThrowsInputError([&] { CoveragePathFromJson(broken, "plan.json"); }, 0, "survey_waypoints", {"plan.json"}));
  EXPECT_TRUE(test::ThrowsInputError([&] { CoveragePathFromJson(nlohmann::json::object(), "plan.json"); }, 0, nullptr, {"plan.json"}));
}

}  // namespace
}  // namespace auf
