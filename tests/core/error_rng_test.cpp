#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"

namespace auf {
namespace {

TEST(InputError, MessageNamesFileLineFieldAndRule) {
  const InputError e("scan_log.csv", 118, "range_m", "= 'nan': must be finite");
  EXPECT_STREQ(e.what(), "scan_log.csv:118: field 'range_m' = 'nan': must be finite");
  EXPECT_EQ(e.file(), "scan_log.csv");
  EXPECT_EQ(e.line(), 118u);
  EXPECT_EQ(e.field(), "range_m");
}

TEST(InputError, WholeFileErrorHasNoLine) {
  const InputError e("map.yaml", 0, "", "file is empty");
  EXPECT_STREQ(e.what(), "map.yaml: file is empty");
}

TEST(AufCheck, ThrowsInternalErrorWithLocationAndMessage) {
  try {
    const int n = 0;
    AUF_CHECK(n > 0) << "n = " << n;
    FAIL() << "AUF_CHECK did not throw";
  } catch (const InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("error_rng_test.cpp"), std::string::npos) << what;
    EXPECT_NE(what.find("n > 0"), std::string::npos) << what;
    EXPECT_NE(what.find("n = 0"), std::string::npos) << what;
  }
}

TEST(AufCheck, PassingCheckDoesNothing) { EXPECT_NO_THROW(AUF_CHECK(1 + 1 == 2) << "never"); }

TEST(Rng, EngineIsTheStandardMt19937_64) {
  // The C++ standard fixes the 10000th output of a default-seeded mt19937_64.
  Rng rng(5489u);
  std::uint64_t value = 0;
  for (int i = 0; i < 10000; ++i) value = rng.NextU64();
  EXPECT_EQ(value, 9981545732273789042ull);
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double va = a.Normal(), vb = b.Normal(), vc = c.Normal();
    EXPECT_EQ(va, vb);
    EXPECT_NE(va, vc);
  }
}

TEST(Rng, ForkDependsOnLabelAndIsDeterministic) {
  Rng a(7), b(7);
  Rng fa = a.Fork("floor/3F"), fb = b.Fork("floor/3F");
  EXPECT_EQ(fa.NextU64(), fb.NextU64());
  Rng c(7);
  Rng fc = c.Fork("floor/6F");
  Rng d(7);
  EXPECT_NE(d.Fork("floor/3F").NextU64(), fc.NextU64());
}

TEST(Rng, DistributionsHaveTheirMoments) {
  Rng rng(1);
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.Normal(3.0, 2.0);
    sum += x;
    sum2 += x * x;
    const double u = rng.Uniform(-1.0, 1.0);
    usum += u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
  }
  const double mean = sum / kN, var = sum2 / kN - mean * mean;
  EXPECT_NEAR(mean, 3.0, 0.02);
  EXPECT_NEAR(std::sqrt(var), 2.0, 0.02);
  EXPECT_NEAR(usum / kN, 0.0, 0.01);
  EXPECT_GE(umin, -1.0);
  EXPECT_LT(umax, 1.0);
}

TEST(Rng, UniformIntCoversRangeEvenly) {
  Rng rng(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const auto v = rng.UniformInt(-3, 3);
    ASSERT_GE(v, -3);
    ASSERT_LE(v, 3);
    ++counts[static_cast<std::size_t>(v + 3)];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  EXPECT_EQ(rng.UniformInt(5, 5), 5);
}

TEST(Rng, BernoulliEdgesAndRate) {
  Rng rng(9);
  EXPECT_FALSE(rng.Bernoulli(0.0));
  EXPECT_TRUE(rng.Bernoulli(1.0));
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += rng.Bernoulli(0.3) ? 1 : 0;
  EXPECT_NEAR(hits / 100000.0, 0.3, 0.01);
}

TEST(Rng, InvalidArgumentsAreInternalErrors) {
  Rng rng(1);
  EXPECT_THROW(rng.Uniform(2.0, 1.0), InternalError);
  EXPECT_THROW(rng.UniformInt(2, 1), InternalError);
  EXPECT_THROW(rng.Normal(0.0, -1.0), InternalError);
}

}  // namespace
}  // namespace auf
