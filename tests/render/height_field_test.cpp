#include <gtest/gtest.h>

#include "auf/core/error.hpp"
#include "auf/render/height_field.hpp"

namespace auf::render {
namespace {

ScalarField Ramp(double lo, double hi) {
  ScalarField field;
  field.geometry = GridGeometry{12, 8, 1.0, Point2d(0, 0)};
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 12; ++c) field.values.push_back(lo + (hi - lo) * c / 11.0);
  }
  return field;
}

TEST(HeightField, RendersDeterministicallyWithTheColourScale) {
  const ScalarField field = Ramp(-90, -40);
  HeightFieldSpec spec;
  spec.height = &field;
  spec.width_px = 500;
  spec.height_px = 360;
  const Image a = RenderHeightField(spec);
  EXPECT_EQ(a.width_px, 500);
  EXPECT_EQ(a.height_px, 360);
  EXPECT_EQ(a, RenderHeightField(spec));
  // The lit surface shows colour map hues (greens/teals of viridis), not only the white background.
  std::size_t surface = 0;
  for (int y = 0; y < a.height_px; ++y) {
    for (int x = 0; x < 380; ++x) {
      const std::uint8_t* p = a.Pixel(x, y);
      surface += (p[1] > p[0] + 20 && p[2] > p[0]) ? 1 : 0;
    }
  }
  EXPECT_GT(surface, 5000u);
}

TEST(HeightField, HolesAreNotDrawnAndBadInputIsRejected) {
  ScalarField all_nan = Ramp(-90, -40);
  for (double& v : all_nan.values) v = NAN;
  HeightFieldSpec spec;
  spec.height = &all_nan;
  spec.width_px = 400;
  spec.height_px = 300;
  const Image empty = RenderHeightField(spec);
  std::size_t coloured = 0;
  for (int y = 60; y < empty.height_px; ++y) {
    for (int x = 0; x < 280; ++x) {
      const std::uint8_t* p = empty.Pixel(x, y);
      coloured += (p[1] > p[0] + 20) ? 1 : 0;
    }
  }
  EXPECT_EQ(coloured, 0u);
  HeightFieldSpec none;
  EXPECT_THROW(RenderHeightField(none), InternalError);
  ScalarField tiny;
  tiny.geometry = GridGeometry{1, 1, 1.0, Point2d(0, 0)};
  tiny.values = {-50};
  none.height = &tiny;
  EXPECT_THROW(RenderHeightField(none), InternalError);
}

}  // namespace
}  // namespace auf::render
