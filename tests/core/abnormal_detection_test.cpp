#include "auf/core/recovery/abnormal_detection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"

namespace auf::recovery {
namespace {

struct Readings {
  std::vector<Point2d> x;
  Eigen::VectorXd y;
  std::set<std::size_t> outliers;
};

// A smooth field (two sine waves, about 6 dB) with 2 dB Gaussian noise and `outlier_share`
// readings pushed 10-25 dB off in either direction (as the peer's generator does).
Readings Simulate(int n, double outlier_share, Rng& rng) {
  Readings r;
  r.y.resize(n);
  for (int i = 0; i < n; ++i) {
    const Point2d p(rng.Uniform(0, 20), rng.Uniform(0, 12));
    r.x.push_back(p);
    r.y(i) = -60 + 5 * std::sin(p.x() / 3.0) + 3 * std::cos(p.y() / 2.5) + rng.Normal(0, 2.0);
    if (rng.Bernoulli(outlier_share)) {
      r.y(i) += (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(10, 25);
      r.outliers.insert(static_cast<std::size_t>(i));
    }
  }
  return r;
}

struct Quality {
  double precision, recall;
};
Quality Score(const AbnormalDetection& d, const std::set<std::size_t>& truth) {
  std::size_t hits = 0;
  for (const std::size_t i : d.abnormal) hits += truth.count(i);
  return {d.abnormal.empty() ? 1.0 : static_cast<double>(hits) / static_cast<double>(d.abnormal.size()),
          truth.empty() ? 1.0 : static_cast<double>(hits) / static_cast<double>(truth.size())};
}

// A GP with the final hyperparameters on the readings the detection kept.
gp::GaussianProcess FreshPosterior(const Readings& r, const AbnormalDetection& d) {
  std::vector<Point2d> kept_x;
  std::vector<double> kept_y;
  const std::set<std::size_t> removed(d.abnormal.begin(), d.abnormal.end());
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    if (removed.count(i)) continue;
    kept_x.push_back(r.x[i]);
    kept_y.push_back(r.y(static_cast<Eigen::Index>(i)));
  }
  return gp::GaussianProcess::WithHyperparameters(
      kept_x, Eigen::Map<const Eigen::VectorXd>(kept_y.data(), static_cast<Eigen::Index>(kept_y.size())), d.final_fit,
      gp::FitParams{});
}

// The predictions at the removed readings equal a fresh GP's with the final hyperparameters on
// the readings kept.
void ExpectPredictionsOfAFreshPosterior(const Readings& r, const AbnormalDetection& d, double tolerance_db) {
  const gp::GaussianProcess fresh = FreshPosterior(r, d);
  for (std::size_t k = 0; k < d.abnormal.size(); ++k) {
    EXPECT_NEAR(d.predicted_db[k], fresh.Predict(r.x[d.abnormal[k]]).mean_db, tolerance_db);
  }
}

// Pooled over eight draws: a single draw of 300 readings holds about 15 outliers, and whether
// the one or two of 10-11 dB clear 1.96 times a noise inflated to about 5 dB by the outliers
// themselves is a matter of luck in that draw.
TEST(AbnormalDetection, FindsInjectedOutliersWithFixedHyperparameters) {
  std::size_t flagged = 0, hits = 0, injected = 0;
  for (int draw = 0; draw < 8; ++draw) {
    Rng rng(static_cast<std::uint64_t>(3 + draw));
    const Readings r = Simulate(300, 0.05, rng);
    ASSERT_GT(r.outliers.size(), 8u);
    const AbnormalDetection d = DetectAbnormal(r.x, r.y, AbnormalDetectionParams{});
    ASSERT_TRUE(d.tested);
    const Quality q = Score(d, r.outliers);
    flagged += d.abnormal.size();
    hits += static_cast<std::size_t>(std::lround(q.precision * static_cast<double>(d.abnormal.size())));
    injected += r.outliers.size();
    EXPECT_FALSE(d.cap_hit);
    EXPECT_EQ(d.fits, 1);
    EXPECT_EQ(d.first_fit.noise_sigma_db, d.final_fit.noise_sigma_db);
    ASSERT_EQ(d.predicted_db.size(), d.abnormal.size());
    ASSERT_EQ(d.residuals.size(), d.abnormal.size());
    for (const double residual : d.residuals) EXPECT_GT(residual, 1.96);
    // Removal order is by decreasing residual in the main (the largest first).
    if (!d.residuals.empty()) {
      EXPECT_GE(d.residuals.front(), d.residuals.back());
    }
  }
  RecordProperty("pooled", std::to_string(hits) + " of " + std::to_string(flagged) + " flags, " + std::to_string(injected) +
                               " injected");
  EXPECT_GE(static_cast<double>(hits) / static_cast<double>(flagged), 0.85);
  EXPECT_GE(static_cast<double>(hits) / static_cast<double>(injected), 0.9);
}

TEST(AbnormalDetection, MedianNearestNeighbourDistance) {
  std::vector<Point2d> lattice;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 4; ++j) lattice.emplace_back(1.5 * i, 0.8 * j);  // lanes 0.8 m apart
  }
  EXPECT_DOUBLE_EQ(MedianNearestNeighbourDistance(lattice), 0.8);
  lattice.emplace_back(0.1, 0.0);  // a duplicate-ish reading: one nearer pair
  EXPECT_DOUBLE_EQ(MedianNearestNeighbourDistance(lattice), 0.8);
  EXPECT_EQ(MedianNearestNeighbourDistance({Point2d(1, 1)}), 0.0);
  EXPECT_EQ(MedianNearestNeighbourDistance({Point2d(1, 1), Point2d(1, 1)}), 0.0);
}

// Sparse readings (40 in 20 x 12 m, about 1.5 m apart, as the peer's 128- and 300-scan surveys):
// unbounded, some first fits take a length scale near the spacing and explain outliers as signal;
// bounded at two spacings they do not, and more outliers are found at the same precision.
TEST(AbnormalDetection, LengthScaleNoShorterThanTwoSpacingsFindsMoreOutliersInSparseReadings) {
  AbnormalDetectionParams unbounded, bounded;
  unbounded.min_length_scale_spacings = 0;
  std::size_t hits[2] = {0, 0}, flags[2] = {0, 0}, injected = 0;
  for (int draw = 0; draw < 24; ++draw) {
    Rng rng(static_cast<std::uint64_t>(100 + draw));
    const Readings r = Simulate(40, 0.1, rng);
    injected += r.outliers.size();
    const double spacing = MedianNearestNeighbourDistance(r.x);
    for (int k = 0; k < 2; ++k) {
      const AbnormalDetection d = DetectAbnormal(r.x, r.y, k ? bounded : unbounded);
      if (k) {
        EXPECT_GE(d.first_fit.length_scale_m, 2 * spacing * (1 - 1e-9)) << draw;
      }
      flags[k] += d.abnormal.size();
      for (const std::size_t i : d.abnormal) hits[k] += r.outliers.count(i);
    }
  }
  // 57 against 63 of 107 injected outliers, every flag right either way.
  RecordProperty("hits", std::to_string(hits[0]) + " -> " + std::to_string(hits[1]) + " of " + std::to_string(injected));
  EXPECT_GE(hits[1], hits[0] + 4);
  EXPECT_GE(static_cast<double>(hits[1]) / static_cast<double>(flags[1]), 0.95);
  EXPECT_GE(static_cast<double>(hits[0]) / static_cast<double>(flags[0]), 0.95);
}

TEST(AbnormalDetection, RelativeRuleScalesTheKernelWithTheSpreadOfTheReadingsKept) {
  // The peer's rule (scikit-learn's normalize_y under fixed hyperparameters): sigma_f and sigma_n
  // follow the spread of the readings kept. A common scale leaves the posterior mean as it is, so
  // the removals run in the same order as with kFixed and go on while the shrunken noise says so.
  AbnormalDetectionParams params;
  params.refit = RefitRule::kFixedRelative;
  std::size_t more = 0;
  for (int draw = 0; draw < 6; ++draw) {
    Rng rng(static_cast<std::uint64_t>(21 + draw));
    const Readings r = Simulate(300, 0.05, rng);
    const AbnormalDetection fixed = DetectAbnormal(r.x, r.y, AbnormalDetectionParams{});
    const AbnormalDetection relative = DetectAbnormal(r.x, r.y, params);
    ASSERT_GE(relative.abnormal.size(), fixed.abnormal.size());
    more += relative.abnormal.size() - fixed.abnormal.size();
    for (std::size_t k = 0; k < fixed.abnormal.size(); ++k) EXPECT_EQ(relative.abnormal[k], fixed.abnormal[k]);
    std::vector<bool> removed(r.x.size(), false);
    for (const std::size_t i : relative.abnormal) removed[i] = true;
    auto spread = [&](bool kept_only) {
      double sum = 0, squares = 0, count = 0;
      for (std::size_t i = 0; i < r.x.size(); ++i) {
        if (kept_only && removed[i]) continue;
        const double v = r.y(static_cast<Eigen::Index>(i));
        sum += v;
        squares += v * v;
        ++count;
      }
      return std::sqrt(squares / count - (sum / count) * (sum / count));
    };
    const double scale = spread(true) / spread(false);
    EXPECT_LT(scale, 1.0);
    EXPECT_EQ(relative.first_fit.noise_sigma_db, fixed.first_fit.noise_sigma_db);
    EXPECT_NEAR(relative.final_fit.noise_sigma_db, scale * relative.first_fit.noise_sigma_db, 1e-9);
    EXPECT_NEAR(relative.final_fit.signal_sigma_db, scale * relative.first_fit.signal_sigma_db, 1e-9);
    EXPECT_EQ(relative.final_fit.length_scale_m, relative.first_fit.length_scale_m);
    EXPECT_EQ(relative.fits, 1);
    ExpectPredictionsOfAFreshPosterior(r, relative, 1e-7);
    for (const double residual : relative.residuals) EXPECT_GT(residual, params.threshold);
  }
  EXPECT_GT(more, 0u) << "the spread never shrank enough to flag more: the test shows nothing";
  // Readings that are all equal once the outlier is gone have no spread to scale by.
  std::vector<Point2d> x;
  Eigen::VectorXd y = Eigen::VectorXd::Constant(30, -60.0);
  for (int i = 0; i < 30; ++i) x.emplace_back(0.5 * i, 1.0);
  y(5) = -35.0;
  const AbnormalDetection flat = DetectAbnormal(x, y, params);
  ASSERT_EQ(flat.abnormal.size(), 1u);
  EXPECT_EQ(flat.abnormal[0], 5u);
  EXPECT_GT(flat.final_fit.noise_sigma_db, 0.0);
  EXPECT_TRUE(std::isfinite(flat.final_fit.signal_sigma_db));
}

TEST(AbnormalDetection, RemovalUpdateEqualsAFreshPosterior) {
  Rng rng(4);
  const Readings r = Simulate(120, 0.08, rng);
  const AbnormalDetection d = DetectAbnormal(r.x, r.y, AbnormalDetectionParams{});
  ASSERT_FALSE(d.abnormal.empty());
  ExpectPredictionsOfAFreshPosterior(r, d, 1e-7);
}

// The heard query: at each point, the posterior mean of a fresh GP on the readings kept, and
// "heard" where that mean clears the floor by z predictive deviations of a reading (latent and
// noise) and the latent variance is at most half the prior's. Points run from inside the
// readings (20 x 12 m) to 20 m beyond, where the latent variance is the prior's; the floor is
// the median bound of the supported points, so that both tests decide some points. Under the
// relative rule the deviations scale with the kept spread.
TEST(AbnormalDetection, HeardQueryIsTheFreshPosteriorsPredictiveBound) {
  Rng rng(4);
  const Readings r = Simulate(150, 0.08, rng);
  HeardQuery query;
  for (int k = 0; k <= 60; ++k) query.points_m.emplace_back(10.0 + 0.5 * k, 6.0);
  for (const RefitRule rule : {RefitRule::kFixed, RefitRule::kFixedRelative}) {
    AbnormalDetectionParams params;
    params.refit = rule;
    const AbnormalDetection probe = DetectAbnormal(r.x, r.y, params);  // the query changes no flag
    ASSERT_FALSE(probe.abnormal.empty());
    const gp::GaussianProcess fresh = FreshPosterior(r, probe);
    const double sf2 = probe.final_fit.signal_sigma_db * probe.final_fit.signal_sigma_db;
    std::vector<gp::Prediction> predictions;
    std::vector<double> supported_bounds;
    for (const Point2d& p : query.points_m) {
      predictions.push_back(fresh.Predict(p));
      const double bound = predictions.back().mean_db - 1.96 * std::sqrt(predictions.back().reading_variance_db2);
      if (predictions.back().variance_db2 <= 0.5 * sf2) supported_bounds.push_back(bound);
    }
    ASSERT_GE(supported_bounds.size(), 10u);
    ASSERT_LE(supported_bounds.size(), query.points_m.size() - 10);
    std::nth_element(supported_bounds.begin(), supported_bounds.begin() + static_cast<std::ptrdiff_t>(supported_bounds.size() / 2),
                     supported_bounds.end());
    query.floor_dbm = supported_bounds[supported_bounds.size() / 2] + 1e-3;
    const AbnormalDetection d = DetectAbnormal(r.x, r.y, params, query);
    EXPECT_EQ(d.abnormal, probe.abnormal);
    ASSERT_EQ(d.query_heard.size(), query.points_m.size());
    ASSERT_EQ(d.query_mean_db.size(), static_cast<Eigen::Index>(query.points_m.size()));
    std::size_t heard = 0;
    for (std::size_t j = 0; j < query.points_m.size(); ++j) {
      const gp::Prediction& p = predictions[j];
      EXPECT_NEAR(d.query_mean_db(static_cast<Eigen::Index>(j)), p.mean_db, 1e-7) << j;
      const double bound = p.mean_db - 1.96 * std::sqrt(p.reading_variance_db2);
      const double latent_share = p.variance_db2 / sf2;
      if (std::abs(bound - query.floor_dbm) > 1e-6 && std::abs(latent_share - 0.5) > 1e-6) {
        EXPECT_EQ(d.query_heard[j], bound > query.floor_dbm && latent_share <= 0.5) << "point " << j << ": bound " << bound;
      }
      heard += d.query_heard[j];
    }
    EXPECT_GE(heard, supported_bounds.size() / 2 - 1);
    EXPECT_LE(heard, supported_bounds.size() / 2 + 1);
  }
  EXPECT_THROW(DetectAbnormal(r.x, r.y, AbnormalDetectionParams{},
                              HeardQuery{{Point2d(1, 1)}, std::numeric_limits<double>::quiet_NaN(), 1.96, 0.5}),
               ConfigError);
}

TEST(AbnormalDetection, ReoptimisingAfterEveryRemovalPeelsNormalReadings) {
  Rng rng(5);
  const Readings r = Simulate(200, 0.05, rng);
  AbnormalDetectionParams reoptimise;
  reoptimise.refit = RefitRule::kReoptimise;
  const AbnormalDetection fixed = DetectAbnormal(r.x, r.y, AbnormalDetectionParams{});
  const AbnormalDetection peeled = DetectAbnormal(r.x, r.y, reoptimise);
  EXPECT_GT(peeled.fits, 1);
  EXPECT_LT(peeled.final_fit.noise_sigma_db, fixed.final_fit.noise_sigma_db);
  EXPECT_GE(peeled.abnormal.size(), fixed.abnormal.size());
  EXPECT_LE(Score(peeled, r.outliers).precision, Score(fixed, r.outliers).precision);
}

// One refit on the inliers: two fits, a smaller noise than the first fit's, and removals after
// the refit still update the posterior exactly.
TEST(AbnormalDetection, RefittingOnceOnTheInliersKeepsTheRemovalUpdateExact) {
  Rng rng(7);
  const Readings r = Simulate(200, 0.06, rng);
  AbnormalDetectionParams once;
  once.refit = RefitRule::kOnceOnInliers;
  const AbnormalDetection fixed = DetectAbnormal(r.x, r.y, AbnormalDetectionParams{});
  const AbnormalDetection d = DetectAbnormal(r.x, r.y, once);
  EXPECT_EQ(d.fits, 2);
  EXPECT_LT(d.final_fit.noise_sigma_db, d.first_fit.noise_sigma_db);
  EXPECT_GT(d.abnormal.size(), fixed.abnormal.size());
  EXPECT_GE(Score(d, r.outliers).recall, Score(fixed, r.outliers).recall);
  ExpectPredictionsOfAFreshPosterior(r, d, 1e-6);
}

TEST(AbnormalDetection, CleanDataKeepsAlmostEverything) {
  Rng rng(6);
  const Readings r = Simulate(200, 0.0, rng);
  const AbnormalDetection d = DetectAbnormal(r.x, r.y, AbnormalDetectionParams{});
  // Without outliers the 1.96 rule may flag a few tail readings, never many.
  EXPECT_LE(d.abnormal.size(), 8u);
}

// The first fit's noise takes in the outliers; the noise the kept readings show
// (inlier_noise_sigma_db, the map fit's warm start) is the readings' own 2 dB.
TEST(AbnormalDetection, InlierNoiseIsTheNoiseWithoutTheOutliers) {
  Rng rng(8);
  const Readings r = Simulate(300, 0.06, rng);
  const AbnormalDetection d = DetectAbnormal(r.x, r.y, AbnormalDetectionParams{});
  RecordProperty("noise", std::to_string(d.first_fit.noise_sigma_db) + " -> " + std::to_string(d.inlier_noise_sigma_db));
  EXPECT_GT(d.first_fit.noise_sigma_db, 3.0);
  EXPECT_NEAR(d.inlier_noise_sigma_db, 2.0, 0.4);
  // Clean readings: the two agree.
  Rng clean_rng(9);
  const Readings c = Simulate(300, 0.0, clean_rng);
  const AbnormalDetection e = DetectAbnormal(c.x, c.y, AbnormalDetectionParams{});
  EXPECT_NEAR(e.inlier_noise_sigma_db, e.first_fit.noise_sigma_db, 0.15 * e.first_fit.noise_sigma_db);
}

TEST(AbnormalDetection, CapsSmallInputsAndBadParams) {
  Rng rng(7);
  Readings r = Simulate(6, 0.0, rng);
  EXPECT_FALSE(DetectAbnormal(r.x, r.y, AbnormalDetectionParams{}).tested);
  // 60 readings of a flat field, three of them 30 dB off; a 2 % cap stops after ceil(1.2) = 2.
  r = Simulate(60, 0.0, rng);
  for (const Eigen::Index spike : {5, 25, 45}) r.y(spike) += 30;
  AbnormalDetectionParams capped;
  capped.max_remove_fraction = 0.02;
  const AbnormalDetection d = DetectAbnormal(r.x, r.y, capped);
  EXPECT_TRUE(d.cap_hit);
  ASSERT_EQ(d.abnormal.size(), 2u);
  for (const std::size_t i : d.abnormal) EXPECT_TRUE(i == 5 || i == 25 || i == 45) << i;
  AbnormalDetectionParams bad;
  bad.threshold = 0;
  EXPECT_THROW(DetectAbnormal(r.x, r.y, bad), ConfigError);
  EXPECT_THROW(DetectAbnormal(r.x, Eigen::VectorXd::Zero(3), AbnormalDetectionParams{}), InputError);
}

}  // namespace
}  // namespace auf::recovery
