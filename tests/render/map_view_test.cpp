#include <gtest/gtest.h>

#include "auf/core/error.hpp"
#include "auf/render/map_view.hpp"

namespace auf::render {
namespace {

// A 20 x 10 m room at 0.05 m/cell with a wall along y = 5 m for x < 10 m.
OccupancyGrid Room() {
  OccupancyGrid map(400, 200, 0.05, {}, OccupancyGrid::kFree);
  for (int c = 0; c < 200; ++c) {
    for (int r = 98; r < 102; ++r) map.at({c, r}) = OccupancyGrid::kOccupied;
  }
  return map;
}

// Pixel of a map point, found from the rendered figure's metre axes layout: the map raster
// starts at x = 62 px (left margin) and y = 42 px (title).
std::pair<int, int> PixelOf(const Point2d& p, const MapViewSpec& spec, const Image& image) {
  const double map_w = spec.width_px - 62.0 - (spec.field ? 210.0 : 24.0);
  const double scale = map_w / 20.0;
  (void)image;
  return {static_cast<int>(62 + p.x() * scale), static_cast<int>(42 + (10.0 - p.y()) * scale)};
}

TEST(MapView, KeepsTheMetricAspectAndDrawsWallsFreeSpaceAndMarkers) {
  const OccupancyGrid map = Room();
  MapViewSpec spec;
  spec.title = "room";
  spec.map = &map;
  spec.width_px = 600;
  MapPoints points;
  points.label = "AP";
  points.color = Rgba{213, 94, 0, 255};
  points.points_m = {Point2d(15, 7.5)};
  points.size_px = 12;
  spec.points = {points};
  const Image image = RenderMapView(spec);
  EXPECT_EQ(image.width_px, 600);
  // Raster height follows 20 x 10 m: (600 - 62 - 24) / 2 = 257 px, plus title and the axes.
  EXPECT_EQ(image.height_px, static_cast<int>(42 + 257 + 56 + 8 + 22));
  const auto [fx, fy] = PixelOf(Point2d(5, 8), spec, image);
  EXPECT_EQ(image.Pixel(fx, fy)[0], 255);  // free: white
  const auto [wx, wy] = PixelOf(Point2d(5, 5), spec, image);
  EXPECT_LT(image.Pixel(wx, wy)[0], 80);  // wall: dark
  const auto [px, py] = PixelOf(Point2d(15, 7.5), spec, image);
  const std::uint8_t* marker = image.Pixel(px, py);
  EXPECT_EQ(marker[0], 213);
  EXPECT_EQ(marker[1], 94);
  EXPECT_EQ(RenderMapView(spec), image);  // deterministic
}

TEST(MapView, FieldUsesTheFixedColourScale) {
  const OccupancyGrid map = Room();
  ScalarField field;
  field.geometry = GridGeometry{20, 10, 1.0, Point2d(0, 0)};
  field.values.assign(field.geometry.size(), -65.0);  // the middle of [-100, -30]
  MapViewSpec spec;
  spec.map = &map;
  spec.width_px = 700;
  spec.field = MapField{&field};
  spec.field->opacity = 1.0;
  const Image image = RenderMapView(spec);
  const double map_w = 700 - 62 - 210.0, scale = map_w / 20.0;
  const int x = static_cast<int>(62 + 15 * scale), y = static_cast<int>(14 + (10 - 8) * scale);
  const Rgba expected = ColorMap(ColorMapKind::kViridis).At(0.5);
  EXPECT_NEAR(image.Pixel(x, y)[0], expected.r, 1);
  EXPECT_NEAR(image.Pixel(x, y)[1], expected.g, 1);
  EXPECT_NEAR(image.Pixel(x, y)[2], expected.b, 1);
}

TEST(MapView, RegionsAreColouredWithDarkBoundaries) {
  const OccupancyGrid map = Room();
  RegionLabels regions;
  regions.geometry = GridGeometry{20, 10, 1.0, Point2d(0, 0)};
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 20; ++c) regions.labels.push_back(c < 10 ? 1 : 2);
  }
  MapViewSpec spec;
  spec.map = &map;
  spec.width_px = 600;
  spec.regions = MapRegions{&regions};
  const Image image = RenderMapView(spec);
  const double scale = (600 - 62 - 24.0) / 20.0;
  auto pixel = [&](double x, double y) { return image.Pixel(static_cast<int>(62 + x * scale), static_cast<int>(14 + (10 - y) * scale)); };
  // Inside region 1: white blended with its colour at the layer's opacity.
  const Rgba c1 = RegionColor(0);
  const std::uint8_t* inside = pixel(5, 8);
  EXPECT_NEAR(inside[0], 255 + (c1.r - 255) * 0.6, 2);
  EXPECT_NEAR(inside[1], 255 + (c1.g - 255) * 0.6, 2);
  // Region 2 has another colour, and the border between them is darker than both.
  const std::uint8_t* other = pixel(15, 8);
  EXPECT_GT(std::abs(inside[0] - other[0]) + std::abs(inside[1] - other[1]) + std::abs(inside[2] - other[2]), 30);
  const int border_x = static_cast<int>(62 + 10 * scale);
  int darkest = 255 * 3;
  for (int dx = -2; dx <= 2; ++dx) {
    const std::uint8_t* p = image.Pixel(border_x + dx, static_cast<int>(14 + 2 * scale));
    darkest = std::min(darkest, p[0] + p[1] + p[2]);
  }
  EXPECT_LT(darkest, inside[0] + inside[1] + inside[2] - 100);
}

TEST(MapView, NeedsAMap) {
  MapViewSpec spec;
  EXPECT_THROW(RenderMapView(spec), InternalError);
}

}  // namespace
}  // namespace auf::render
