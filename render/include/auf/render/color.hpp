#pragma once
/// \file
/// Colours and colour maps. Sequential values (RSSI in dBm, variance, error) use a viridis-like
/// perceptually uniform map; signed differences use a diverging map interpolated in CIELAB.
/// Every RSSI figure of a report uses one fixed scale (kRssiScaleMinDbm..kRssiScaleMaxDbm) so
/// that maps compare across runs and floors.

#include <cstdint>
#include <string>
#include <string_view>

#include "auf/core/types/fingerprint_database.hpp"

namespace auf::render {

/// Straight RGBA, 0..255 per channel.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba&) const = default;
  /// "#rrggbb" (alpha ignored).
  std::string Hex() const;
};

/// The fixed RSSI colour scale of every report, dBm (the AuF authors floor unheard at -90;
/// the paper's weak fill is -100, so the scale starts there).
inline constexpr double kRssiScaleMinDbm = -100.0;
inline constexpr double kRssiScaleMaxDbm = -30.0;

enum class ColorMapKind {
  kViridis,    ///< Sequential, dark blue -> green -> yellow, lightness increasing.
  kDiverging,  ///< Blue -> near-white -> red, symmetric lightness (for signed differences).
};

/// A continuous colour map sampled from a 256-entry table.
class ColorMap {
 public:
  explicit ColorMap(ColorMapKind kind);
  /// Colour at t in [0, 1] (clamped; NaN gives transparent).
  Rgba At(double t) const;
  /// Colour of `value` on the scale [lo, hi].
  Rgba Map(double value, double lo, double hi) const;
  ColorMapKind kind() const { return kind_; }
  std::string_view name() const;

 private:
  ColorMapKind kind_;
  Rgba table_[256];
};

/// Colour-blind-safe categorical palette (Okabe & Ito 2008), cycling after 8 entries.
Rgba Categorical(std::size_t index);
/// Distinct colours for many regions: golden-angle hues at fixed lightness; index 0 is the first.
Rgba RegionColor(std::size_t index);
/// The colour used for a reading's provenance on every map (measured, lost, recovered, ...).
Rgba ProvenanceColor(Provenance provenance);

/// CIE L* (0..100) of an sRGB colour, for tests of perceptual ordering.
double Lightness(const Rgba& color);

}  // namespace auf::render
