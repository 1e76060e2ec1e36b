#include <gtest/gtest.h>

#include "auf/core/error.hpp"
#include "auf/render/image_diff.hpp"

namespace auf::render {
namespace {

Image Edge(std::uint8_t edge_gray) {
  // Left black, right white, one anti-aliasing column between.
  Image image(11, 9);
  for (int y = 0; y < 9; ++y) {
    for (int x = 0; x < 11; ++x) {
      const std::uint8_t v = x < 5 ? 0 : x > 5 ? 255 : edge_gray;
      std::uint8_t* p = image.Pixel(x, y);
      p[0] = p[1] = p[2] = v;
      p[3] = 255;
    }
  }
  return image;
}

TEST(ImageDiff, IdenticalImagesHaveNoDifference) {
  const ImageDiffResult r = DiffImages(Edge(128), Edge(128));
  EXPECT_EQ(r.different_pixels, 0u);
  EXPECT_EQ(r.anti_aliased_pixels, 0u);
  EXPECT_EQ(r.total_pixels, 99u);
  EXPECT_DOUBLE_EQ(r.mean_abs_difference, 0.0);
  EXPECT_EQ(r.diff.width_px, 11);
}

TEST(ImageDiff, AChangedPixelCountsAndIsRedInTheDiff) {
  Image changed = Edge(128);
  std::uint8_t* p = changed.Pixel(8, 4);
  p[0] = 255, p[1] = 0, p[2] = 0;
  const ImageDiffResult r = DiffImages(Edge(128), changed);
  EXPECT_EQ(r.different_pixels, 1u);
  EXPECT_EQ(r.diff.Pixel(8, 4)[0], 255);
  EXPECT_EQ(r.diff.Pixel(8, 4)[1], 0);
  // Unchanged pixels are a faded gray copy.
  EXPECT_EQ(r.diff.Pixel(0, 0)[0], r.diff.Pixel(0, 0)[1]);
  EXPECT_GT(r.diff.Pixel(0, 0)[0], 200);
}

TEST(ImageDiff, AntiAliasedEdgeChangesAreNotDifferencesUnlessAsked) {
  const ImageDiffResult r = DiffImages(Edge(128), Edge(40));
  EXPECT_EQ(r.different_pixels, 0u);
  EXPECT_EQ(r.anti_aliased_pixels, 9u);
  EXPECT_EQ(r.diff.Pixel(5, 4)[2], 0);  // yellow
  ImageDiffOptions strict;
  strict.count_anti_aliasing = true;
  EXPECT_EQ(DiffImages(Edge(128), Edge(40), strict).different_pixels, 9u);
}

TEST(ImageDiff, ThresholdControlsSensitivity) {
  Image slightly = Edge(128);
  for (int y = 0; y < 9; ++y) slightly.Pixel(9, y)[0] = 245;  // a faint tint in a flat area
  EXPECT_EQ(DiffImages(Edge(128), slightly).different_pixels, 0u);
  ImageDiffOptions fine;
  fine.threshold = 0.01;
  EXPECT_EQ(DiffImages(Edge(128), slightly, fine).different_pixels, 9u);
}

TEST(ImageDiff, YiqDistanceOfKnownPairs) {
  const std::uint8_t black[4] = {0, 0, 0, 255}, white[4] = {255, 255, 255, 255};
  const std::uint8_t clear[4] = {0, 0, 0, 0};
  const std::uint8_t cyan[4] = {0, 255, 255, 255}, red[4] = {255, 0, 0, 255};
  EXPECT_NEAR(std::abs(ColorDistanceYiq(black, white)), 0.5053 * 255 * 255, 1.0);  // luma only
  EXPECT_NEAR(std::abs(ColorDistanceYiq(cyan, red)), 35215.0, 1.0);  // the largest distance
  EXPECT_LT(ColorDistanceYiq(white, black), 0.0);  // first brighter
  EXPECT_DOUBLE_EQ(ColorDistanceYiq(clear, white), 0.0);  // transparent is white-blended
}

TEST(ImageDiff, SizeMismatchAndBadOptionsAreErrors) {
  EXPECT_THROW(DiffImages(Image(3, 3), Image(3, 4)), InputError);
  ImageDiffOptions bad;
  bad.threshold = 1.5;
  EXPECT_THROW(DiffImages(Image(3, 3), Image(3, 3), bad), ConfigError);
}

}  // namespace
}  // namespace auf::render
