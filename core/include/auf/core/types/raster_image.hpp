#pragma once
/// \file
/// An 8-bit image as read from a file (ground-truth segmentations, label images), top row first.
/// Pure data: decoding lives in core/io/raster_image_io.hpp.

#include <cstdint>
#include <vector>

namespace auf {

struct RasterImage {
  int width_px = 0;
  int height_px = 0;
  int channels = 1;                  ///< 1 gray, 3 RGB, 4 RGBA (in that channel order).
  std::vector<std::uint8_t> pixels;  ///< width * height * channels, row-major, top row first.

  std::uint8_t at(int x, int y, int channel = 0) const {
    return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(x)) *
                      static_cast<std::size_t>(channels) +
                  static_cast<std::size_t>(channel)];
  }
  /// Gray value: the channel mean for colour images (alpha ignored).
  std::uint8_t Gray(int x, int y) const {
    if (channels < 3) return at(x, y, 0);
    return static_cast<std::uint8_t>((at(x, y, 0) + at(x, y, 1) + at(x, y, 2) + 1) / 3);
  }
  /// 0xRRGGBB (gray images repeat the value).
  std::uint32_t Rgb(int x, int y) const {
    if (channels < 3) return 0x010101u * at(x, y, 0);
    return (static_cast<std::uint32_t>(at(x, y, 0)) << 16) | (static_cast<std::uint32_t>(at(x, y, 1)) << 8) | at(x, y, 2);
  }
};

}  // namespace auf
