#pragma once
/// \file
/// Seeded random numbers. Every random draw in auf goes through an auf::Rng passed in by the
/// caller. The engine (mt19937_64) is fully specified by the C++ standard and the distributions
/// are implemented here, so the same seed gives the same numbers on every platform and library.

#include <cstdint>
#include <random>
#include <string_view>

namespace auf {

class Rng {
 public:
  /// \param seed any 64-bit value; equal seeds give equal streams.
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// A new independent generator derived from this one's seed stream and a label, so that
  /// adding draws in one stage does not shift the numbers of another (e.g. Fork("floor/3F")).
  Rng Fork(std::string_view label);

  /// Next raw 64-bit value.
  std::uint64_t NextU64() { return engine_(); }
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform01();
  /// Uniform in [lo, hi). \pre lo <= hi.
  double Uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (both inclusive), without modulo bias. \pre lo <= hi.
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  /// Normal with the given mean and standard deviation (Marsaglia polar method). \pre stddev >= 0.
  double Normal(double mean = 0.0, double stddev = 1.0);
  /// True with probability p (clamped to [0, 1]).
  bool Bernoulli(double p);

 private:
  std::mt19937_64 engine_;
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

/// 64-bit FNV-1a hash of a string, stable across platforms (used to derive fork seeds).
std::uint64_t StableHash(std::string_view text);

}  // namespace auf
