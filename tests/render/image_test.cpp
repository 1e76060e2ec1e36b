#include <gtest/gtest.h>

#include "auf/core/error.hpp"
#include "auf/render/image.hpp"

namespace auf::render {
namespace {

Image Gradient() {
  Image image(7, 5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      std::uint8_t* p = image.Pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 36);
      p[1] = static_cast<std::uint8_t>(y * 60);
      p[2] = static_cast<std::uint8_t>(255 - x * 30);
      p[3] = 255;
    }
  }
  return image;
}

TEST(Png, OpaqueImageRoundTripsExactlyAndBytesAreDeterministic) {
  const Image image = Gradient();
  const std::string png = EncodePng(image);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(DecodePng(png, "g.png"), image);
  EXPECT_EQ(EncodePng(image), png);
}

TEST(Png, TranslucentPixelsSurviveWithinRounding) {
  Image image(2, 1);
  std::uint8_t* p = image.Pixel(0, 0);
  p[0] = 200, p[1] = 100, p[2] = 50, p[3] = 128;
  const Image back = DecodePng(EncodePng(image), "t.png");
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(back.Pixel(0, 0)[c], p[c], 2) << c;
}

TEST(Png, GarbageIsAnInputErrorNamingTheSource) {
  EXPECT_THROW(DecodePng("not a png", "x.png"), InputError);
  EXPECT_THROW(DecodePng("", "x.png"), InputError);
  const std::string png = EncodePng(Gradient());
  EXPECT_THROW(DecodePng(png.substr(0, png.size() / 2), "half.png"), InputError);
}

TEST(Image, FromGrayReplicatesChannels) {
  const Image image = FromGray({0, 128, 255, 7}, 2, 2);
  EXPECT_EQ(image.Pixel(1, 0)[0], 128);
  EXPECT_EQ(image.Pixel(1, 0)[2], 128);
  EXPECT_EQ(image.Pixel(0, 1)[1], 255);
  EXPECT_EQ(image.Pixel(1, 1)[3], 255);
  EXPECT_THROW(FromGray({1, 2, 3}, 2, 2), InternalError);
}

}  // namespace
}  // namespace auf::render
