#include "auf/core/gp/gaussian_process.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"

namespace auf::gp {
namespace {

struct Sample {
  std::vector<Point2d> x;
  Eigen::VectorXd latent, y;
};

// n readings at uniform random places in a size x size square, drawn from a GP with `truth`
// around `mean_db`.
Sample DrawFromGp(int n, double size_m, const Hyperparameters& truth, double mean_db, Rng& rng) {
  Sample s;
  for (int i = 0; i < n; ++i) s.x.emplace_back(rng.Uniform(0, size_m), rng.Uniform(0, size_m));
  Eigen::MatrixXd K(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double d2 = (s.x[static_cast<std::size_t>(i)] - s.x[static_cast<std::size_t>(j)]).squaredNorm();
      K(i, j) = truth.signal_sigma_db * truth.signal_sigma_db *
                std::exp(-0.5 * d2 / (truth.length_scale_m * truth.length_scale_m));
    }
  }
  K.diagonal().array() += 1e-8 * K(0, 0);
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(K).matrixL();
  Eigen::VectorXd z(n), noise(n);
  for (int i = 0; i < n; ++i) {
    z(i) = rng.Normal();
    noise(i) = rng.Normal(0, truth.noise_sigma_db);
  }
  s.latent = (L * z).array() + mean_db;
  s.y = s.latent + noise;
  return s;
}

TEST(GaussianProcess, LikelihoodGradientMatchesFiniteDifferences) {
  // 40 readings: the triangular inverse in one piece; 150: split in halves twice.
  for (const int n : {40, 150}) {
    Rng rng(1);
    const Sample s = DrawFromGp(n, 10, Hyperparameters{6, 2.5, 1.5}, 0, rng);
    for (const Eigen::Vector3d& theta : {Eigen::Vector3d(std::log(6), std::log(2.5), std::log(1.5)),
                                        Eigen::Vector3d(std::log(2), std::log(8), std::log(4)),
                                        Eigen::Vector3d(std::log(15), std::log(0.7), std::log(0.5))}) {
      Eigen::Vector3d gradient;
      LogMarginalLikelihood(s.x, s.y, theta, &gradient);
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-5;
        Eigen::Vector3d up = theta, down = theta;
        up(k) += h;
        down(k) -= h;
        const double numeric =
            (LogMarginalLikelihood(s.x, s.y, up, nullptr) - LogMarginalLikelihood(s.x, s.y, down, nullptr)) / (2 * h);
        EXPECT_NEAR(gradient(k), numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << n << " readings, parameter " << k;
      }
    }
  }
}

// The profile likelihood is the full one at its best sigma_f, and its gradient is right.
TEST(GaussianProcess, ProfileLikelihoodIsTheFullOneAtTheBestSignal) {
  for (const int n : {40, 150}) {
    Rng rng(2);
    const Sample s = DrawFromGp(n, 10, Hyperparameters{6, 2.5, 1.5}, 0, rng);
    for (const Eigen::Vector2d& phi : {Eigen::Vector2d(std::log(2.5), std::log(1.5 / 6)),
                                      Eigen::Vector2d(std::log(8), std::log(2.0)),
                                      Eigen::Vector2d(std::log(0.7), std::log(0.05))}) {
      Eigen::Vector2d gradient;
      double signal = 0;
      const double profile = ProfileLogMarginalLikelihood(s.x, s.y, phi, &gradient, &signal);
      ASSERT_TRUE(std::isfinite(profile));
      const double log_sf = std::log(signal);
      const Eigen::Vector3d theta(log_sf, phi(0), phi(1) + log_sf);
      EXPECT_NEAR(profile, LogMarginalLikelihood(s.x, s.y, theta, nullptr), 1e-9 * std::abs(profile));
      // Any other sigma_f at the same l and noise-to-signal ratio is less likely.
      for (const double step : {-0.1, 0.1}) {
        EXPECT_LT(LogMarginalLikelihood(s.x, s.y, theta + Eigen::Vector3d(step, 0, step), nullptr), profile);
      }
      for (int k = 0; k < 2; ++k) {
        const double h = 1e-5;
        Eigen::Vector2d up = phi, down = phi;
        up(k) += h;
        down(k) -= h;
        const double numeric = (ProfileLogMarginalLikelihood(s.x, s.y, up, nullptr, nullptr) -
                                ProfileLogMarginalLikelihood(s.x, s.y, down, nullptr, nullptr)) /
                               (2 * h);
        EXPECT_NEAR(gradient(k), numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << n << " readings, parameter " << k;
      }
    }
  }
}

// The profiled search ends where the three-parameter one does, in fewer evaluations; when the
// best sigma_f is outside its bounds, the full search takes over from the bound.
TEST(GaussianProcess, ProfiledSearchFindsTheFullOptimum) {
  Rng rng(5);
  const Sample s = DrawFromGp(200, 20, Hyperparameters{6, 3, 2}, -60, rng);
  FitParams profiled, full;
  full.profile_signal = false;
  for (FitParams* p : {&profiled, &full}) p->relative_tolerance = 1e-10;
  const HyperparameterFit a = FitHyperparameters(s.x, s.y, profiled), b = FitHyperparameters(s.x, s.y, full);
  EXPECT_NEAR(a.summary.log_marginal_likelihood, b.summary.log_marginal_likelihood, 1e-4);
  EXPECT_NEAR(a.hyperparameters.signal_sigma_db, b.hyperparameters.signal_sigma_db, 0.01 * b.hyperparameters.signal_sigma_db);
  EXPECT_NEAR(a.hyperparameters.length_scale_m, b.hyperparameters.length_scale_m, 0.01 * b.hyperparameters.length_scale_m);
  EXPECT_NEAR(a.hyperparameters.noise_sigma_db, b.hyperparameters.noise_sigma_db, 0.01 * b.hyperparameters.noise_sigma_db);
  EXPECT_FALSE(a.summary.at_bound);
  EXPECT_LT(a.summary.evaluations, b.summary.evaluations);
  // The default relative stop (1e-5) ends within a hundredth of a nat of the tight optimum, sooner.
  const HyperparameterFit loose = FitHyperparameters(s.x, s.y, FitParams{});
  EXPECT_NEAR(loose.summary.log_marginal_likelihood, a.summary.log_marginal_likelihood, 0.01);
  EXPECT_LT(loose.summary.evaluations, a.summary.evaluations);

  // sigma_f capped at 2 dB, a third of the truth: the profile's optimum is outside the box.
  for (FitParams* p : {&profiled, &full}) p->signal_sigma_max_db = 2.0;
  const HyperparameterFit c = FitHyperparameters(s.x, s.y, profiled), d = FitHyperparameters(s.x, s.y, full);
  EXPECT_TRUE(c.summary.at_bound);
  EXPECT_NEAR(c.hyperparameters.signal_sigma_db, 2.0, 1e-6);
  EXPECT_NEAR(c.summary.log_marginal_likelihood, d.summary.log_marginal_likelihood, 1e-4);
  EXPECT_NEAR(c.hyperparameters.length_scale_m, d.hyperparameters.length_scale_m, 0.01 * d.hyperparameters.length_scale_m);
  EXPECT_NEAR(c.hyperparameters.noise_sigma_db, d.hyperparameters.noise_sigma_db, 0.01 * d.hyperparameters.noise_sigma_db);
}

// The likelihood of the readings dealt into blocks: the blocks' sum, spatial blocks compact and
// balanced, and with one block the exact fit.
TEST(GaussianProcess, CompositeLikelihoodRecoversTheHyperparameters) {
  Rng rng(8);
  const Hyperparameters truth{6.0, 3.0, 2.0};
  const Sample s = DrawFromGp(600, 30, truth, -60, rng);
  for (const CompositeBlocks kind : {CompositeBlocks::kSpatial, CompositeBlocks::kInterleaved}) {
    SCOPED_TRACE(kind == CompositeBlocks::kSpatial ? "spatial" : "interleaved");
    // Six blocks of 100 that partition the readings; spatial ones each cover about a sixth of
    // the 30 x 30 m square, interleaved ones all of it.
    const std::vector<std::vector<std::size_t>> blocks = CompositeBlockIndices(s.x, 100, kind);
    ASSERT_EQ(blocks.size(), 6u);
    std::vector<int> seen(s.x.size(), 0);
    for (const std::vector<std::size_t>& block : blocks) {
      EXPECT_EQ(block.size(), 100u);
      Point2d lo = s.x[block.front()], hi = lo;
      for (const std::size_t i : block) {
        ++seen[i];
        lo = lo.cwiseMin(s.x[i]);
        hi = hi.cwiseMax(s.x[i]);
      }
      const double area_share = (hi - lo).prod() / (30.0 * 30.0);
      if (kind == CompositeBlocks::kSpatial) {
        EXPECT_LT(area_share, 0.25);
      } else {
        EXPECT_GT(area_share, 0.8);
      }
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(s.x.size()));

    FitParams composite;
    composite.max_fit_points = 100;
    composite.composite_blocks = kind;
    const HyperparameterFit fit = FitHyperparameters(s.x, s.y, composite);
    EXPECT_NEAR(fit.hyperparameters.length_scale_m, truth.length_scale_m, 0.25 * truth.length_scale_m);
    EXPECT_NEAR(fit.hyperparameters.noise_sigma_db, truth.noise_sigma_db, 0.2 * truth.noise_sigma_db);
    EXPECT_NEAR(fit.hyperparameters.signal_sigma_db, truth.signal_sigma_db, 0.4 * truth.signal_sigma_db);
    // The summed likelihood at the optimum is the blocks' own.
    const Eigen::Vector3d theta(std::log(fit.hyperparameters.signal_sigma_db), std::log(fit.hyperparameters.length_scale_m),
                                std::log(fit.hyperparameters.noise_sigma_db));
    double sum = 0;
    for (const std::vector<std::size_t>& block : blocks) {
      std::vector<Point2d> x;
      Eigen::VectorXd r(static_cast<Eigen::Index>(block.size()));
      for (const std::size_t i : block) {
        r(static_cast<Eigen::Index>(x.size())) = s.y(static_cast<Eigen::Index>(i)) - s.y.mean();
        x.push_back(s.x[i]);
      }
      sum += LogMarginalLikelihood(x, r, theta, nullptr);
    }
    EXPECT_NEAR(fit.summary.log_marginal_likelihood, sum, 1e-6 * std::abs(sum));
  }
  // Blocks at least as large as the data: the exact fit, bit for bit.
  FitParams exact, one_block;
  one_block.max_fit_points = 600;
  const Sample small = DrawFromGp(120, 15, truth, -60, rng);
  EXPECT_EQ(FitHyperparameters(small.x, small.y, one_block).hyperparameters.noise_sigma_db,
            FitHyperparameters(small.x, small.y, exact).hyperparameters.noise_sigma_db);
}

// Grid points take the separable kernel (one exp per distinct coordinate); single points the
// direct one. Both give the same posterior.
// The kernel's exp loops may be built for the machine's vector unit (AUF_NATIVE); their results
// must not depend on where an array lies in memory, and must agree with std::exp.
TEST(GaussianProcess, KernelIsExactAndIndependentOfMemoryPlacement) {
  Rng rng(12);
  std::vector<Point2d> x;
  for (int i = 0; i < 37; ++i) x.emplace_back(rng.Uniform(0, 10), rng.Uniform(0, 10));  // 37: partial blocks
  const Hyperparameters h{4.0, 2.5, 1.5};
  const Eigen::MatrixXd reference = KernelMatrix(x, h);
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double expected = 16.0 * std::exp(-(x[i] - x[j]).squaredNorm() / (2 * 2.5 * 2.5)) + (i == j ? 2.25 : 0.0);
      EXPECT_NEAR(reference(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)), expected, 1e-13 * expected);
    }
  }
  // Shift the heap between calls so that the matrices start at other offsets of a cache line.
  std::vector<std::vector<double>> ballast;
  for (int k = 1; k <= 9; ++k) {
    ballast.emplace_back(static_cast<std::size_t>(k) * 3 + 1, 1.0);
    const Eigen::MatrixXd again = KernelMatrix(x, h);
    EXPECT_TRUE((again.array() == reference.array()).all()) << "after " << k << " ballast blocks";
  }
}

TEST(GaussianProcess, GridPredictionsAgreeWithSinglePoints) {
  Rng rng(9);
  const Sample s = DrawFromGp(150, 12, Hyperparameters{6.0, 2.5, 1.5}, -60, rng);
  const GaussianProcess gp = GaussianProcess::WithHyperparameters(s.x, s.y, Hyperparameters{6.0, 2.5, 1.5}, FitParams{});
  std::vector<Point2d> grid;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 8; ++j) grid.emplace_back(0.4 + 0.8 * i, 0.4 + 1.6 * j);
  }
  Eigen::VectorXd mean, variance;
  gp.Predict(grid, mean, variance);
  for (std::size_t k = 0; k < grid.size(); k += 7) {
    const Prediction one = gp.Predict(grid[k]);
    EXPECT_NEAR(mean(static_cast<Eigen::Index>(k)), one.mean_db, 1e-9);
    EXPECT_NEAR(variance(static_cast<Eigen::Index>(k)), one.variance_db2, 1e-9);
  }
}

// The map's single-precision variances against double, where single's rounding bites most:
// dense readings (300 in 15 x 15 m, spacing about 0.9 m), a long length scale, and noise from
// 2 dB down to the fit's lower bound (0.3 dB, K's condition number near 1e6). Points on the
// readings (variance near its floor), between them and beyond them.
TEST(GaussianProcess, SinglePrecisionVariancesAgreeWithDouble) {
  for (const double noise_db : {2.0, 0.8, 0.3}) {
    Rng rng(11);
    const Hyperparameters h{10.0, 4.0, noise_db};
    const Sample s = DrawFromGp(300, 15, h, -60, rng);
    const GaussianProcess gp = GaussianProcess::WithHyperparameters(s.x, s.y, h, FitParams{});
    std::vector<Point2d> points(s.x.begin(), s.x.begin() + 40);
    for (int i = 0; i < 25; ++i) {
      for (int j = 0; j < 12; ++j) points.emplace_back(-2.0 + 0.8 * i, -2.0 + 1.6 * j);
    }
    Eigen::VectorXd mean_d, var_d, read_d, mean_s, var_s, read_s;
    gp.Predict(points, mean_d, var_d, &read_d, VariancePrecision::kDouble);
    gp.Predict(points, mean_s, var_s, &read_s, VariancePrecision::kSingle);
    EXPECT_TRUE((mean_s.array() == mean_d.array()).all()) << "the means stay double";
    const double worst = (var_s - var_d).cwiseAbs().maxCoeff();
    EXPECT_GT(worst, 0) << "the single-precision path ran";
    const double worst_share = ((var_s - var_d).array().abs() / var_d.array()).maxCoeff();
    EXPECT_LE(worst, 1e-5 * 100) << "noise " << noise_db << " dB";  // 1e-5 of sigma_f^2
    // Measured: 1.1e-4 / 1.9e-4 / 5.2e-4 dB^2; as a share of the variance 1.3e-4 / 1.1e-3 / 5.2e-3
    // (the smallest variances 0.21 / 0.039 / 0.0064 dB^2).
    EXPECT_LE(worst_share, noise_db >= 2 ? 2e-4 : 1e-2) << "noise " << noise_db << " dB: smallest variance " << var_d.minCoeff();
    EXPECT_TRUE(((read_s - var_s).array() - noise_db * noise_db).abs().maxCoeff() < 1e-12);
  }
}

TEST(GaussianProcess, FitRecoversTheHyperparametersOfItsOwnSamples) {
  Rng rng(2);
  const Hyperparameters truth{6.0, 3.0, 2.0};
  const Sample s = DrawFromGp(300, 25, truth, -60, rng);
  const GaussianProcess gp = GaussianProcess::Fit(s.x, s.y, FitParams{});
  const Hyperparameters& h = gp.hyperparameters();
  RecordProperty("fit", std::to_string(h.signal_sigma_db) + " " + std::to_string(h.length_scale_m) + " " +
                            std::to_string(h.noise_sigma_db) + " evaluations " + std::to_string(gp.summary().evaluations) +
                            " " + gp.summary().termination);
  EXPECT_NEAR(h.length_scale_m, truth.length_scale_m, 0.25 * truth.length_scale_m);
  EXPECT_NEAR(h.noise_sigma_db, truth.noise_sigma_db, 0.2 * truth.noise_sigma_db);
  EXPECT_NEAR(h.signal_sigma_db, truth.signal_sigma_db, 0.4 * truth.signal_sigma_db);
  EXPECT_TRUE(gp.summary().optimized);
  EXPECT_EQ(gp.summary().starts, 3);
  EXPECT_FALSE(gp.summary().at_bound);
  EXPECT_GT(gp.summary().evaluations, 3);
  EXPECT_FALSE(gp.summary().termination.empty());
  // ML-II: the optimum's likelihood beats the true hyperparameters'.
  const GaussianProcess at_truth = GaussianProcess::WithHyperparameters(s.x, s.y, truth, FitParams{});
  EXPECT_GE(gp.summary().log_marginal_likelihood, at_truth.summary().log_marginal_likelihood - 1e-6);
  // The posterior mean is closer to the latent signal than the noisy readings are.
  Eigen::VectorXd mean, variance;
  gp.Predict(s.x, mean, variance);
  const double rmse_fit = std::sqrt((mean - s.latent).squaredNorm() / 300);
  const double rmse_raw = std::sqrt((s.y - s.latent).squaredNorm() / 300);
  EXPECT_LT(rmse_fit, 0.75 * rmse_raw);
  // Deterministic.
  EXPECT_EQ(GaussianProcess::Fit(s.x, s.y, FitParams{}).hyperparameters().length_scale_m, h.length_scale_m);
}

// A warm start's short first step (FitParams::warm_start_step) reaches the optimum a cold start
// finds, from a start off by the spread seen between detection and map fits.
TEST(GaussianProcess, WarmStartWithAShortFirstStepFindsTheSameOptimum) {
  Rng rng(5);
  const Sample s = DrawFromGp(200, 20, Hyperparameters{5.0, 2.5, 1.5}, -65, rng);
  FitParams cold;
  cold.restarts = 0;
  const HyperparameterFit reference = FitHyperparameters(s.x, s.y, cold);
  const Hyperparameters& h = reference.hyperparameters;
  for (const double step : {1.0, 0.2}) {
    FitParams warm = cold;
    warm.initial = Hyperparameters{h.signal_sigma_db, h.length_scale_m * 1.25, h.noise_sigma_db * 0.8};
    warm.warm_start_step = step;
    const HyperparameterFit fit = FitHyperparameters(s.x, s.y, warm);
    EXPECT_NEAR(fit.hyperparameters.length_scale_m, h.length_scale_m, 0.03 * h.length_scale_m) << step;
    EXPECT_NEAR(fit.hyperparameters.noise_sigma_db, h.noise_sigma_db, 0.03 * h.noise_sigma_db) << step;
    EXPECT_NEAR(fit.summary.log_marginal_likelihood, reference.summary.log_marginal_likelihood, 0.1) << step;
  }
  FitParams bad;
  bad.warm_start_step = 0;
  EXPECT_THROW(FitHyperparameters(s.x, s.y, bad), ConfigError);
}

TEST(GaussianProcess, VarianceIsSmallNearReadingsAndThePriorFarAway) {
  const std::vector<Point2d> x{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const Eigen::VectorXd y = Eigen::Vector4d(-50, -52, -54, -56);
  const Hyperparameters hyper{5.0, 2.0, 0.5};
  const GaussianProcess gp = GaussianProcess::WithHyperparameters(x, y, hyper, FitParams{});
  EXPECT_FALSE(gp.summary().optimized);
  EXPECT_EQ(gp.summary().jitter, 0.0);
  const Prediction near = gp.Predict(Point2d(0.5, 0.5));
  const Prediction far = gp.Predict(Point2d(100, 100));
  EXPECT_LT(near.variance_db2, 0.5);
  EXPECT_NEAR(far.variance_db2, 25.0, 1e-9);
  EXPECT_NEAR(far.mean_db, -53.0, 1e-9);  // the constant mean
  EXPECT_NEAR(near.reading_variance_db2, near.variance_db2 + 0.25, 1e-12);
  // Between the readings the mean lies between their values.
  EXPECT_GT(near.mean_db, -56);
  EXPECT_LT(near.mean_db, -50);
  // Batch and single predictions agree.
  Eigen::VectorXd mean, variance, reading;
  gp.Predict({Point2d(0.5, 0.5), Point2d(100, 100)}, mean, variance, &reading);
  EXPECT_DOUBLE_EQ(mean(0), near.mean_db);
  EXPECT_DOUBLE_EQ(reading(1), far.reading_variance_db2);
}

TEST(GaussianProcess, LogDistanceMeanExtrapolatesThePathLoss) {
  // Readings of -40 - 30 log10(d) around an AP at the origin, within 3-12 m.
  Rng rng(4);
  std::vector<Point2d> x;
  Eigen::VectorXd y(120);
  for (int i = 0; i < 120; ++i) {
    const double d = rng.Uniform(3, 12), angle = rng.Uniform(0, 2 * M_PI);
    x.emplace_back(d * std::cos(angle), d * std::sin(angle));
    y(i) = -40 - 30 * std::log10(d) + rng.Normal(0, 1.0);
  }
  FitParams params;
  params.mean = MeanFunction::kLogDistance;
  params.ap_position_m = Point2d(0, 0);
  const GaussianProcess gp = GaussianProcess::Fit(x, y, params);
  // Far from the readings the prediction follows the path-loss mean, not a constant.
  EXPECT_NEAR(gp.Predict(Point2d(60, 0)).mean_db, -40 - 30 * std::log10(60.0), 1.5);
  EXPECT_NEAR(gp.MeanAt(Point2d(0, 30)), -40 - 30 * std::log10(30.0), 1.0);
  const GaussianProcess constant = GaussianProcess::Fit(x, y, FitParams{});
  EXPECT_GT(constant.Predict(Point2d(60, 0)).mean_db, -75);  // stays near the readings' mean
}

// A 20 x 10 m grid at 0.1 m with walls (occupied columns) at x = 5, 10 and 15 m, one cell thick
// except the 0.5 m thick one at 10 m, and a door (free cells) at y = 4-6 m through the one at 5 m.
OccupancyGrid WalledGrid() {
  OccupancyGrid grid(200, 100, 0.1, {}, OccupancyGrid::kFree);
  for (int row = 0; row < 100; ++row) {
    if (row < 40 || row >= 60) grid.at({50, row}) = OccupancyGrid::kOccupied;
    for (int col = 100; col < 105; ++col) grid.at({col, row}) = OccupancyGrid::kOccupied;
    grid.at({150, row}) = OccupancyGrid::kOccupied;
  }
  return grid;
}

TEST(WallCrossings, CountsEachWallOnceWhateverItsThickness) {
  const WallCrossings walls(WalledGrid());
  EXPECT_EQ(walls.Count({1, 1}, {4, 9}), 0);
  EXPECT_EQ(walls.Count({1, 1}, {7, 1}), 1);
  EXPECT_EQ(walls.Count({1, 1}, {12, 2}), 2);    // the thick wall once
  EXPECT_EQ(walls.Count({12, 2}, {1, 1}), 2);    // either way
  EXPECT_EQ(walls.Count({1, 1}, {19, 9}), 3);    // diagonally
  EXPECT_EQ(walls.Count({1, 5}, {7, 5}), 0);     // through the door
  EXPECT_EQ(walls.Count({5.02, 1}, {12, 1}), 1); // from inside a wall: that one does not count
  EXPECT_EQ(walls.Count({1, 1}, {10.2, 1}), 1);  // nor the one the end lies in
  EXPECT_EQ(walls.Count({-30, 1}, {7, 1}), 1);   // outside the grid: nothing there
  EXPECT_EQ(walls.Count({-1e12, 1}, {1e12, 1}), 3);  // clipped to the grid: no endless traversal
  EXPECT_EQ(walls.Count({-5, 20}, {25, 20}), 0);     // wholly outside
  EXPECT_EQ(walls.Count({5.05, -3}, {5.05, 2}), 0);  // entering the grid inside a wall, ending in it
  EXPECT_EQ(walls.Count({1, 1}, {1, 1}), 0);
  EXPECT_EQ(walls.Count({1, std::numeric_limits<double>::quiet_NaN()}, {7, 1}), 0);
  // A rotated, shifted grid: the same walls in its own frame.
  OccupancyGrid turned(200, 100, 0.1, Pose2d{Point2d(3, -2), M_PI / 2}, OccupancyGrid::kFree);
  turned.cells() = WalledGrid().cells();
  const WallCrossings turned_walls(turned);
  auto in_map = [](double x, double y) { return Point2d(3 - y, -2 + x); };  // grid frame -> map
  EXPECT_EQ(turned_walls.Count(in_map(1, 1), in_map(12, 2)), 2);
  EXPECT_EQ(turned_walls.Count(in_map(1, 5), in_map(7, 5)), 0);
  EXPECT_THROW(WallCrossings(OccupancyGrid{}), ConfigError);
  EXPECT_THROW(WallCrossings(WalledGrid(), 0), ConfigError);
}

TEST(GaussianProcess, MultiWallMeanFitsTheLossPerWall) {
  // An AP at (2, 8) m on the walled grid; readings -40 - 20 log10(d) - 6 dB per wall.
  const auto walls = std::make_shared<const WallCrossings>(WalledGrid());
  const Point2d ap(2, 8);
  Rng rng(12);
  std::vector<Point2d> x;
  Eigen::VectorXd y(300);
  for (int i = 0; i < 300; ++i) {
    x.emplace_back(rng.Uniform(0.5, 19.5), rng.Uniform(0.5, 9.5));
    y(i) = -40 - 20 * std::log10(std::max(1.0, (x.back() - ap).norm())) - 6.0 * walls->Count(ap, x.back()) +
           rng.Normal(0, 1.0);
  }
  FitParams params;
  params.mean = MeanFunction::kMultiWall;
  params.ap_position_m = ap;
  params.walls = walls;
  const MeanModel mean = FitMean(x, y, params);
  EXPECT_NEAR(mean.wall_db, -6.0, 0.3);
  EXPECT_NEAR(mean.slope_db_per_decade, -20.0, 1.5);
  // The GP's residual is then white: a long length scale, the readings' own noise.
  const GaussianProcess gp = GaussianProcess::Fit(x, y, params);
  EXPECT_NEAR(gp.hyperparameters().noise_sigma_db, 1.0, 0.2);
  ASSERT_EQ(walls->Count(ap, Point2d(17, 5)), 3);
  ASSERT_EQ(walls->Count(ap, Point2d(7, 4)), 0);  // through the door
  EXPECT_NEAR(gp.Predict(Point2d(17, 5)).mean_db, -40 - 20 * std::log10((Point2d(17, 5) - ap).norm()) - 18.0, 1.0);
  EXPECT_NEAR(gp.Predict(Point2d(7, 4)).mean_db, -40 - 20 * std::log10((Point2d(7, 4) - ap).norm()), 1.0);
  // Walls that would add signal are no walls: the term is left out.
  Eigen::VectorXd up(300);
  for (int i = 0; i < 300; ++i) up(i) = -60 + 4.0 * walls->Count(ap, x[static_cast<std::size_t>(i)]);
  EXPECT_EQ(FitMean(x, up, params).wall_db, 0.0);
  // Readings that all see the same walls: no wall term either, the fit stays log-distance.
  std::vector<Point2d> room;
  Eigen::VectorXd room_y(50);
  for (int i = 0; i < 50; ++i) {
    room.emplace_back(rng.Uniform(0.5, 4.5), rng.Uniform(0.5, 9.5));
    room_y(i) = -40 - 20 * std::log10(std::max(1.0, (room.back() - ap).norm()));
  }
  const MeanModel in_room = FitMean(room, room_y, params);
  EXPECT_EQ(in_room.wall_db, 0.0);
  EXPECT_NEAR(in_room.slope_db_per_decade, -20.0, 1e-6);
  FitParams no_walls = params;
  no_walls.walls = nullptr;
  EXPECT_THROW(GaussianProcess::Fit(x, y, no_walls), ConfigError);
}

TEST(GaussianProcess, DuplicateLocationsWithoutNoiseGetJitter) {
  const std::vector<Point2d> x{{0, 0}, {0, 0}, {1, 0}};
  const Eigen::VectorXd y = Eigen::Vector3d(-50, -50, -55);
  const GaussianProcess gp = GaussianProcess::WithHyperparameters(x, y, Hyperparameters{5, 2, 0}, FitParams{});
  EXPECT_GT(gp.summary().jitter, 0.0);
  EXPECT_NEAR(gp.Predict(Point2d(0, 0)).mean_db, -50, 1e-3);
}

// A start where the kernel matrix cannot be factorised (readings at the same places, almost no
// noise) still ends in a fit, with either search.
TEST(GaussianProcess, AnUnfactorisableStartStillFits) {
  Rng rng(9);
  std::vector<Point2d> x;
  Eigen::VectorXd y(60);
  for (int i = 0; i < 60; ++i) {
    x.emplace_back(static_cast<double>(i / 2), 0.0);  // every place twice
    y(i) = -60 + 5 * std::sin(i / 6.0) + rng.Normal(0, 1.5);
  }
  for (const bool profile : {true, false}) {
    FitParams p;
    p.profile_signal = profile;
    p.noise_sigma_min_db = 1e-9;
    p.initial = Hyperparameters{20, 40, 1e-9};
    p.restarts = 0;
    const HyperparameterFit fit = FitHyperparameters(x, y, p);
    EXPECT_GT(fit.summary.log_marginal_likelihood, -1e6) << profile;  // not the -1e30 of an unfactorisable end
    EXPECT_GT(fit.hyperparameters.noise_sigma_db, 0.5) << profile;
    EXPECT_LT(fit.hyperparameters.noise_sigma_db, 3.0) << profile;
  }
}

TEST(GaussianProcess, BadInputIsNamed) {
  const std::vector<Point2d> x{{0, 0}, {1, 0}, {2, 0}};
  Eigen::VectorXd y = Eigen::Vector3d(-50, std::numeric_limits<double>::quiet_NaN(), -55);
  try {
    GaussianProcess::Fit(x, y, FitParams{});
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reading 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GaussianProcess::Fit({Point2d(0, 0)}, Eigen::VectorXd::Constant(1, -50), FitParams{}), InputError);
  EXPECT_THROW(GaussianProcess::Fit(x, Eigen::Vector2d(-50, -51), FitParams{}), InputError);
  FitParams bad;
  bad.length_scale_min_m = 60;
  EXPECT_THROW(GaussianProcess::Fit(x, Eigen::Vector3d(-50, -51, -52), bad), ConfigError);
  FitParams no_ap;
  no_ap.mean = MeanFunction::kLogDistance;
  EXPECT_THROW(GaussianProcess::Fit(x, Eigen::Vector3d(-50, -51, -52), no_ap), ConfigError);
}

}  // namespace
}  // namespace auf::gp
