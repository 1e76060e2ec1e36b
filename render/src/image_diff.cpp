#include "auf/render/image_diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "auf/core/error.hpp"

namespace auf::render {

namespace {

double Blend(double c, double alpha) { return 255.0 + (c - 255.0) * alpha; }
double Luma(double r, double g, double b) { return r * 0.29889531 + g * 0.58662247 + b * 0.11448223; }
double InPhase(double r, double g, double b) { return r * 0.59597799 - g * 0.27417610 - b * 0.32180189; }
double Quadrature(double r, double g, double b) { return r * 0.21147017 - g * 0.52261711 + b * 0.31114694; }

bool SamePixel(const std::uint8_t* a, const std::uint8_t* b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
}

void Blended(const std::uint8_t* p, double* rgb) {
  const double alpha = p[3] / 255.0;
  for (int k = 0; k < 3; ++k) rgb[k] = p[3] < 255 ? Blend(p[k], alpha) : p[k];
}

/// Signed brightness difference only (for the anti-aliasing test).
double BrightnessDelta(const std::uint8_t* a, const std::uint8_t* b) {
  if (SamePixel(a, b)) return 0.0;
  double ca[3], cb[3];
  Blended(a, ca);
  Blended(b, cb);
  return Luma(ca[0], ca[1], ca[2]) - Luma(cb[0], cb[1], cb[2]);
}

/// At least three identical neighbours (counting the image border as one).
bool HasManySiblings(const Image& image, int x1, int y1) {
  const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
  const int x2 = std::min(x1 + 1, image.width_px - 1), y2 = std::min(y1 + 1, image.height_px - 1);
  int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
  const std::uint8_t* centre = image.Pixel(x1, y1);
  for (int x = x0; x <= x2; ++x) {
    for (int y = y0; y <= y2; ++y) {
      if (x == x1 && y == y1) continue;
      if (SamePixel(centre, image.Pixel(x, y)) && ++zeroes > 2) return true;
    }
  }
  return false;
}

/// Whether pixel (x1, y1) of `image` looks like an anti-aliasing edge pixel: its neighbours
/// include both a darker and a brighter one, and one of those extremes sits in a flat area in
/// both images.
bool AntiAliased(const Image& image, int x1, int y1, const Image& other) {
  const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
  const int x2 = std::min(x1 + 1, image.width_px - 1), y2 = std::min(y1 + 1, image.height_px - 1);
  int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
  double min = 0, max = 0;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  const std::uint8_t* centre = image.Pixel(x1, y1);
  for (int x = x0; x <= x2; ++x) {
    for (int y = y0; y <= y2; ++y) {
      if (x == x1 && y == y1) continue;
      const double delta = BrightnessDelta(centre, image.Pixel(x, y));
      if (delta == 0) {
        if (++zeroes > 2) return false;
      } else if (delta < min) {
        min = delta;
        min_x = x;
        min_y = y;
      } else if (delta > max) {
        max = delta;
        max_x = x;
        max_y = y;
      }
    }
  }
  if (min == 0 || max == 0) return false;
  return (HasManySiblings(image, min_x, min_y) && HasManySiblings(other, min_x, min_y)) ||
         (HasManySiblings(image, max_x, max_y) && HasManySiblings(other, max_x, max_y));
}

}  // namespace

void ImageDiffOptions::Validate() const {
  if (!(threshold >= 0.0 && threshold <= 1.0)) {
    throw ConfigError("image-diff: threshold = " + std::to_string(threshold) + ": must be in [0, 1]");
  }
  if (!(faded_alpha >= 0.0 && faded_alpha <= 1.0)) {
    throw ConfigError("image-diff: faded_alpha = " + std::to_string(faded_alpha) + ": must be in [0, 1]");
  }
}

double ColorDistanceYiq(const std::uint8_t* a, const std::uint8_t* b) {
  if (SamePixel(a, b)) return 0.0;
  double ca[3], cb[3];
  Blended(a, ca);
  Blended(b, cb);
  const double ya = Luma(ca[0], ca[1], ca[2]), yb = Luma(cb[0], cb[1], cb[2]);
  const double y = ya - yb;
  const double i = InPhase(ca[0], ca[1], ca[2]) - InPhase(cb[0], cb[1], cb[2]);
  const double q = Quadrature(ca[0], ca[1], ca[2]) - Quadrature(cb[0], cb[1], cb[2]);
  const double delta = 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
  return ya > yb ? -delta : delta;
}

ImageDiffResult DiffImages(const Image& expected, const Image& actual, const ImageDiffOptions& options) {
  options.Validate();
  if (expected.width_px != actual.width_px || expected.height_px != actual.height_px) {
    throw InputError("", 0, "size",
                     "expected " + std::to_string(expected.width_px) + " x " +
                         std::to_string(expected.height_px) + " px, actual " +
                         std::to_string(actual.width_px) + " x " + std::to_string(actual.height_px) +
                         " px: images of different sizes cannot be compared");
  }
  ImageDiffResult result;
  result.total_pixels = static_cast<std::size_t>(expected.width_px) * static_cast<std::size_t>(expected.height_px);
  result.diff = Image(expected.width_px, expected.height_px);
  // 35215 is the largest possible YIQ distance (black vs white).
  const double max_delta = 35215.0 * options.threshold * options.threshold;
  double abs_sum = 0.0;
  for (int y = 0; y < expected.height_px; ++y) {
    for (int x = 0; x < expected.width_px; ++x) {
      const std::uint8_t* a = expected.Pixel(x, y);
      const std::uint8_t* b = actual.Pixel(x, y);
      for (int k = 0; k < 4; ++k) abs_sum += std::abs(static_cast<int>(a[k]) - static_cast<int>(b[k]));
      std::uint8_t* out = result.diff.Pixel(x, y);
      const double delta = std::abs(ColorDistanceYiq(a, b));
      if (delta > max_delta) {
        if (!options.count_anti_aliasing &&
            (AntiAliased(expected, x, y, actual) || AntiAliased(actual, x, y, expected))) {
          ++result.anti_aliased_pixels;
          const Rgba& c = options.anti_aliasing_color;
          out[0] = c.r, out[1] = c.g, out[2] = c.b, out[3] = 255;
        } else {
          ++result.different_pixels;
          const Rgba& c = options.diff_color;
          out[0] = c.r, out[1] = c.g, out[2] = c.b, out[3] = 255;
        }
      } else {
        double rgb[3];
        Blended(a, rgb);
        const double gray = Blend(Luma(rgb[0], rgb[1], rgb[2]), options.faded_alpha);
        out[0] = out[1] = out[2] = static_cast<std::uint8_t>(std::lround(std::clamp(gray, 0.0, 255.0)));
        out[3] = 255;
      }
    }
  }
  result.mean_abs_difference = abs_sum / (static_cast<double>(result.total_pixels) * 4.0);
  return result;
}

}  // namespace auf::render
