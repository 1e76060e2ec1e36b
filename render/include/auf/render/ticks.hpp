#pragma once
/// \file
/// "Nice" axis ticks: steps of 1, 2 or 5 times a power of ten covering a data range.

#include <string>
#include <vector>

namespace auf::render {

struct Ticks {
  double lo = 0.0;    ///< Axis start (a multiple of step, <= data minimum).
  double hi = 1.0;    ///< Axis end (a multiple of step, >= data maximum).
  double step = 0.2;  ///< Distance between ticks.
  std::vector<double> values;  ///< lo, lo + step, ..., hi.
};

/// Ticks for data in [data_lo, data_hi] with about `target_count` intervals (>= 2).
/// A degenerate range (lo == hi) is widened by one unit of its magnitude; non-finite input
/// gives [0, 1].
Ticks NiceTicks(double data_lo, double data_hi, int target_count = 5);
/// Ticks that keep exactly [lo, hi] as the axis (values inside only), for fixed scales.
Ticks FixedTicks(double lo, double hi, int target_count = 5);
/// A tick label with as many decimals as the step needs, "−" as the minus sign.
std::string FormatTick(double value, double step);

}  // namespace auf::render
