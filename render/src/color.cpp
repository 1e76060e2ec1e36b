#include "auf/render/color.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace auf::render {

namespace {

double SrgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double LinearToSrgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// CIELAB (D65) <-> sRGB.
constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;
double LabF(double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0; }
double LabFInverse(double t) { return t * t * t > 216.0 / 24389.0 ? t * t * t : (116.0 * t - 16.0) * 27.0 / 24389.0; }

std::array<double, 3> SrgbToLab(double r, double g, double b) {
  const double lr = SrgbToLinear(r), lg = SrgbToLinear(g), lb = SrgbToLinear(b);
  const double x = 0.4124564 * lr + 0.3575761 * lg + 0.1804375 * lb;
  const double y = 0.2126729 * lr + 0.7151522 * lg + 0.0721750 * lb;
  const double z = 0.0193339 * lr + 0.1191920 * lg + 0.9503041 * lb;
  const double fx = LabF(x / kXn), fy = LabF(y / kYn), fz = LabF(z / kZn);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

Rgba LabToRgba(double l, double a, double b) {
  const double fy = (l + 16.0) / 116.0, fx = fy + a / 500.0, fz = fy - b / 200.0;
  const double x = kXn * LabFInverse(fx), y = kYn * LabFInverse(fy), z = kZn * LabFInverse(fz);
  const double lr = 3.2404542 * x - 1.5371385 * y - 0.4985314 * z;
  const double lg = -0.9692660 * x + 1.8760108 * y + 0.0415560 * z;
  const double lb = 0.0556434 * x - 0.2040259 * y + 1.0572252 * z;
  auto to8 = [](double c) { return static_cast<std::uint8_t>(std::lround(LinearToSrgb(c) * 255.0)); };
  return {to8(lr), to8(lg), to8(lb), 255};
}

// Viridis as a degree-6 polynomial per channel (least-squares fit to the published map).
Rgba Viridis(double t) {
  static constexpr double c[7][3] = {
      {0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
      {0.1050930431085774, 1.404613529898575, 1.384590162594685},
      {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
      {-4.634230498983486, -5.799100973351585, -19.33244095627987},
      {6.228269936347081, 14.17993336680509, 56.69055260068105},
      {4.776384997670288, -13.74514537774601, -65.35303263337234},
      {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  double rgb[3];
  for (int ch = 0; ch < 3; ++ch) {
    double v = c[6][ch];
    for (int k = 5; k >= 0; --k) v = v * t + c[k][ch];
    rgb[ch] = std::clamp(v, 0.0, 1.0);
  }
  return {static_cast<std::uint8_t>(std::lround(rgb[0] * 255)),
          static_cast<std::uint8_t>(std::lround(rgb[1] * 255)),
          static_cast<std::uint8_t>(std::lround(rgb[2] * 255)), 255};
}

// Diverging: blue (L* 40) -> light neutral (L* 96) -> red (L* 40), straight lines in CIELAB, so
// lightness changes linearly and symmetrically on both sides.
Rgba Diverging(double t) {
  constexpr std::array<double, 3> kBlue = {40.0, 12.0, -58.0};
  constexpr std::array<double, 3> kMid = {96.0, 0.0, 1.5};
  constexpr std::array<double, 3> kRed = {40.0, 58.0, 40.0};
  const auto& from = t < 0.5 ? kBlue : kMid;
  const auto& to = t < 0.5 ? kMid : kRed;
  const double u = t < 0.5 ? t * 2.0 : (t - 0.5) * 2.0;
  return LabToRgba(from[0] + u * (to[0] - from[0]), from[1] + u * (to[1] - from[1]),
                   from[2] + u * (to[2] - from[2]));
}

}  // namespace

std::string Rgba::Hex() const {
  char text[8];
  std::snprintf(text, sizeof(text), "#%02x%02x%02x", r, g, b);
  return text;
}

ColorMap::ColorMap(ColorMapKind kind) : kind_(kind) {
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0;
    table_[i] = kind == ColorMapKind::kViridis ? Viridis(t) : Diverging(t);
  }
}

Rgba ColorMap::At(double t) const {
  if (std::isnan(t)) return {0, 0, 0, 0};
  const int index = static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0));
  return table_[index];
}

Rgba ColorMap::Map(double value, double lo, double hi) const {
  if (!(hi > lo)) return At(0.5);
  return At((value - lo) / (hi - lo));
}

std::string_view ColorMap::name() const {
  return kind_ == ColorMapKind::kViridis ? "viridis" : "diverging (CIELAB blue-red)";
}

Rgba Categorical(std::size_t index) {
  // Okabe-Ito, black last so that series 0..6 are coloured.
  static constexpr Rgba kPalette[8] = {{0, 114, 178, 255},  {230, 159, 0, 255}, {0, 158, 115, 255},
                                       {213, 94, 0, 255},   {86, 180, 233, 255}, {204, 121, 167, 255},
                                       {240, 228, 66, 255}, {0, 0, 0, 255}};
  return kPalette[index % 8];
}

Rgba RegionColor(std::size_t index) {
  // Golden-angle hue steps in CIELAB at two alternating lightness levels.
  const double hue = std::fmod(static_cast<double>(index) * 137.50776405, 360.0) * M_PI / 180.0;
  const double lightness = index % 2 == 0 ? 72.0 : 60.0;
  return LabToRgba(lightness, 42.0 * std::cos(hue), 42.0 * std::sin(hue));
}

Rgba ProvenanceColor(Provenance provenance) {
  switch (provenance) {
    case Provenance::kMeasured:
      return {0, 114, 178, 255};  // blue
    case Provenance::kLost:
      return {150, 150, 150, 255};  // gray
    case Provenance::kRecoveredDualBand:
      return {0, 158, 115, 255};  // green
    case Provenance::kAbnormal:
      return {213, 94, 0, 255};  // vermilion
    case Provenance::kRecoveredFromPrevious:
      return {204, 121, 167, 255};  // purple
    case Provenance::kResurveyed:
      return {230, 159, 0, 255};  // orange
    case Provenance::kFilledWeak:
      return {0, 0, 0, 255};  // black
    case Provenance::kPredictedByGp:
      return {86, 180, 233, 255};  // sky blue
  }
  return {0, 0, 0, 255};
}

double Lightness(const Rgba& color) {
  return SrgbToLab(color.r / 255.0, color.g / 255.0, color.b / 255.0)[0];
}

}  // namespace auf::render
