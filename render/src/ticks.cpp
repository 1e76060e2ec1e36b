#include "auf/render/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace auf::render {

namespace {
double NiceStep(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::vector<double> Steps(double first, double last, double step) {
  std::vector<double> values;
  const int n = static_cast<int>(std::lround((last - first) / step));
  for (int i = 0; i <= n; ++i) {
    double v = first + i * step;
    if (std::abs(v) < step * 1e-9) v = 0.0;  // no "-0"
    values.push_back(v);
  }
  return values;
}
}  // namespace

Ticks NiceTicks(double data_lo, double data_hi, int target_count) {
  target_count = std::max(2, target_count);
  if (!std::isfinite(data_lo) || !std::isfinite(data_hi)) {
    data_lo = 0.0;
    data_hi = 1.0;
  }
  if (data_lo > data_hi) std::swap(data_lo, data_hi);
  if (data_hi - data_lo < 1e-12 * std::max(1.0, std::abs(data_hi))) {
    const double pad = data_lo == 0.0 ? 1.0 : std::pow(10.0, std::floor(std::log10(std::abs(data_lo))));
    data_lo -= pad;
    data_hi += pad;
  }
  const double step = NiceStep((data_hi - data_lo) / target_count);
  Ticks ticks;
  ticks.step = step;
  ticks.lo = std::floor(data_lo / step + 1e-9) * step;
  ticks.hi = std::ceil(data_hi / step - 1e-9) * step;
  ticks.values = Steps(ticks.lo, ticks.hi, step);
  return ticks;
}

Ticks FixedTicks(double lo, double hi, int target_count) {
  Ticks ticks = NiceTicks(lo, hi, target_count);
  ticks.lo = lo;
  ticks.hi = hi;
  const double first = std::ceil(lo / ticks.step - 1e-9) * ticks.step;
  const double last = std::floor(hi / ticks.step + 1e-9) * ticks.step;
  ticks.values = Steps(first, last, ticks.step);
  return ticks;
}

std::string FormatTick(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, std::abs(value));
  const bool negative = value < 0 && std::string(text).find_first_not_of("0.") != std::string::npos;
  return (negative ? "\u2212" : "") + std::string(text);
}

}  // namespace auf::render
