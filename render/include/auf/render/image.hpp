#pragma once
/// \file
/// Images returned by every renderer. Writing them is a separate step (EncodePng + a file
/// writer), as Open3D's RenderToImage returns an image.

#include <cstdint>
#include <string>
#include <vector>

namespace auf::render {

/// 8-bit RGBA, row-major, top row first, straight (non-premultiplied) alpha.
struct Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgba;  ///< width_px * height_px * 4 bytes.

  Image() = default;
  /// \pre width_px, height_px >= 1. Filled with `fill` (RGBA packed 0xRRGGBBAA).
  Image(int width_px, int height_px, std::uint32_t fill = 0xffffffffu);
  std::uint8_t* Pixel(int x, int y) {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) +
                          static_cast<std::size_t>(x)) * 4;
  }
  const std::uint8_t* Pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) +
                          static_cast<std::size_t>(x)) * 4;
  }
  bool operator==(const Image&) const = default;
};

/// Encodes as PNG (cairo's encoder; deterministic bytes for equal pixels). \throws IoError.
std::string EncodePng(const Image& image);
/// Decodes a PNG into RGBA. \throws InputError naming `label` if it is not a readable PNG.
Image DecodePng(const std::string& bytes, const std::string& label);

/// A gray image (one byte per pixel, top row first) as opaque RGBA.
Image FromGray(const std::vector<std::uint8_t>& gray, int width_px, int height_px);

}  // namespace auf::render
