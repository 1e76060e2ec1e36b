#include "auf/core/rng.hpp"

#include <cmath>
#include <limits>

#include "auf/core/error.hpp"

namespace auf {

std::uint64_t StableHash(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

Rng Rng::Fork(std::string_view label) {
  // Mix one draw of this stream with the label; splitmix64 finaliser decorrelates the seeds.
  std::uint64_t z = NextU64() ^ StableHash(label);
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return Rng(z ^ (z >> 31));
}

double Rng::Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double lo, double hi) {
  AUF_CHECK(lo <= hi) << "lo = " << lo << ", hi = " << hi;
  return lo + (hi - lo) * Uniform01();
}

std::int64_t Rng::UniformInt(std::int64_t lo, std::int64_t hi) {
  AUF_CHECK(lo <= hi) << "lo = " << lo << ", hi = " << hi;
  const std::uint64_t span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
  if (span == std::numeric_limits<std::uint64_t>::max()) return static_cast<std::int64_t>(NextU64());
  const std::uint64_t range = span + 1;
  // Rejection sampling: discard the top partial block so every value is equally likely.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t draw = NextU64();
  while (draw >= limit) draw = NextU64();
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(lo) + draw % range);
}

double Rng::Normal(double mean, double stddev) {
  AUF_CHECK(stddev >= 0.0) << "stddev = " << stddev;
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return mean + stddev * spare_normal_;
  }
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = 2.0 * Uniform01() - 1.0;
    v = 2.0 * Uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * factor;
  has_spare_normal_ = true;
  return mean + stddev * u * factor;
}

bool Rng::Bernoulli(double p) {
  if (p <= 0.0) return false;
  if (p >= 1.0) return true;
  return Uniform01() < p;
}

}  // namespace auf
