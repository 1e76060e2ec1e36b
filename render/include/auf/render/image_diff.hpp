#pragma once
/// \file
/// Perceptual image comparison for image-regression checks, after pixelmatch (Mapbox): per-pixel
/// colour distance in YIQ space with alpha blended over white, a threshold on that distance, and
/// detection of anti-aliased pixels (which by default do not count as differences), plus a diff
/// image: changed pixels red, anti-aliased ones yellow, the rest a faded copy of the expected.

#include <cstddef>
#include <string>

#include "auf/render/color.hpp"
#include "auf/render/image.hpp"

namespace auf::render {

struct ImageDiffOptions {
  double threshold = 0.1;           ///< Colour distance threshold in [0, 1]; smaller is stricter.
  bool count_anti_aliasing = false; ///< Count anti-aliased pixels as differences too.
  double faded_alpha = 0.1;         ///< Opacity of unchanged pixels in the diff image, [0, 1].
  Rgba diff_color{255, 0, 0, 255};
  Rgba anti_aliasing_color{255, 255, 0, 255};
  void Validate() const;  ///< Throws ConfigError.
};

struct ImageDiffResult {
  std::size_t different_pixels = 0;
  std::size_t anti_aliased_pixels = 0;
  std::size_t total_pixels = 0;
  double mean_abs_difference = 0.0;  ///< Mean |a - b| over all channels, 0..255.
  Image diff;                        ///< Visualisation, same size as the inputs.
  double different_ratio() const {
    return total_pixels ? static_cast<double>(different_pixels) / static_cast<double>(total_pixels) : 0.0;
  }
};

/// Compares two images of equal size. \throws InputError if the sizes differ (naming both).
ImageDiffResult DiffImages(const Image& expected, const Image& actual,
                           const ImageDiffOptions& options = {});

/// The YIQ colour distance of pixelmatch between two RGBA pixels (alpha blended over white);
/// 0 for identical pixels, 35215 at most. Negative when the first is brighter.
double ColorDistanceYiq(const std::uint8_t* a, const std::uint8_t* b);

}  // namespace auf::render
