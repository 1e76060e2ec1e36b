#include "auf/core/localization/fingerprint_localizer.hpp"
#include "auf/core/localization/particle_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"
#include "auf/core/statistics.hpp"

namespace auf::localization {
namespace {

// Three dual-band APs over a 20 x 10 m area, a grid every metre, log-distance means and 3 dB
// reading deviations; the third AP's 5 GHz radio does not reach the right half.
Point2d ApAt(int ap) { return ap == 0 ? Point2d(2, 2) : ap == 1 ? Point2d(18, 3) : Point2d(10, 9); }

double MeanAt(const Point2d& p, int ap, Band band) {
  const double d = std::max(1.0, (p - ApAt(ap)).norm());
  return (band == Band::k2G4 ? -35.0 : -42.0) - 25.0 * std::log10(d);
}

FingerprintMap MakeMap() {
  std::vector<Point2d> points;
  for (int x = 0; x <= 20; ++x) {
    for (int y = 0; y <= 10; ++y) points.emplace_back(x, y);
  }
  FingerprintMap map(points, std::vector<int>(points.size(), 1), 3);
  for (std::size_t g = 0; g < points.size(); ++g) {
    for (int a = 0; a < 3; ++a) {
      for (const Band band : kBands) {
        const std::size_t at = map.Offset(g, static_cast<std::size_t>(a), band);
        map.mean_dbm[at] = (a == 2 && band == Band::k5G && points[g].x() > 10) ? -100.0 : MeanAt(points[g], a, band);
        map.variance_db2[at] = 9.0;
      }
    }
  }
  return map;
}

Observation ObserveAt(const FingerprintMap& map, std::size_t point) {
  Observation o(static_cast<Eigen::Index>(map.ap_count * kBandCount));
  for (Eigen::Index s = 0; s < o.size(); ++s) {
    const double mu = map.mean_dbm[point * map.ap_count * kBandCount + static_cast<std::size_t>(s)];
    o(s) = mu <= -100 ? std::numeric_limits<double>::quiet_NaN() : mu;
  }
  return o;
}

// A scan at p: the map's law plus Gaussian noise of sigma_db, the unheard radio lost.
Observation NoisyObservation(const Point2d& p, double sigma_db, Rng& rng) {
  Observation o(6);
  for (int a = 0; a < 3; ++a) {
    for (const Band band : kBands) {
      const double mu = (a == 2 && band == Band::k5G && p.x() > 10) ? -100.0 : MeanAt(p, a, band);
      o(2 * a + BandIndex(band)) = mu <= -100 ? std::numeric_limits<double>::quiet_NaN() : mu + rng.Normal(0, sigma_db);
    }
  }
  return o;
}

TEST(FingerprintLocalizer, AnExactFingerprintIsFoundByBayesAndKnn) {
  const FingerprintMap map = MakeMap();
  LocalizerParams one;
  one.knn_k = 1;
  const FingerprintLocalizer localizer(map, one);
  for (const std::size_t g : {0u, 57u, 130u, 230u}) {
    const std::vector<Observation> o = {ObserveAt(map, g)};
    EXPECT_EQ(localizer.Bayes(o)[0], map.points_m[g]) << g;
    EXPECT_EQ(localizer.Knn(o)[0], map.points_m[g]) << g;
  }
  // K = 2 (the paper's): the mean of the point and its nearest fingerprint, within a grid step.
  const FingerprintLocalizer two(map, LocalizerParams{});
  EXPECT_LE((two.Knn({ObserveAt(map, 57)})[0] - map.points_m[57]).norm(), 1.0);
}

TEST(FingerprintLocalizer, MatrixScoresEqualTheDirectSums) {
  const FingerprintMap map = MakeMap();
  LocalizerParams params;
  LocalizerParams all_slots = params;
  all_slots.knn_heard_only = false;
  const FingerprintLocalizer localizer(map, params), knn_all(map, all_slots);
  Observation o = ObserveAt(map, 40);
  o(0) += 4.0;
  o(3) = std::numeric_limits<double>::quiet_NaN();  // AP 1 at 5 GHz not heard
  const Eigen::MatrixXd ll = localizer.BayesLogLikelihood({o});
  const Eigen::MatrixXd d2 = localizer.KnnSquaredDistance({o});
  const Eigen::MatrixXd d2_all = knn_all.KnnSquaredDistance({o});
  for (const std::size_t g : {3u, 40u, 200u}) {
    double direct = 0, heard_only = 0, every_slot = 0;
    for (Eigen::Index s = 0; s < o.size(); ++s) {
      const std::size_t at = g * map.ap_count * kBandCount + static_cast<std::size_t>(s);
      const double mu = map.mean_dbm[at], sigma = std::sqrt(map.variance_db2[at]);
      const double mu_floored = std::max(mu, params.not_heard_dbm);
      if (std::isfinite(o(s))) {
        direct += -0.5 * std::pow((o(s) - mu) / sigma, 2) - std::log(sigma) - 0.5 * std::log(2 * M_PI);
        heard_only += std::pow(o(s) - mu_floored, 2);
      } else {
        const double below = 0.5 * std::erfc(-((params.sensitivity_dbm - mu) / sigma) / std::sqrt(2.0));
        direct += std::log(params.drop_probability + (1 - params.drop_probability) * below);
      }
      const double heard = std::isfinite(o(s)) ? o(s) : params.not_heard_dbm;
      every_slot += std::pow(heard - mu_floored, 2);
    }
    EXPECT_NEAR(ll(0, static_cast<Eigen::Index>(g)), direct, 1e-6) << g;
    EXPECT_NEAR(d2(0, static_cast<Eigen::Index>(g)), heard_only, 1e-6) << g;
    EXPECT_NEAR(d2_all(0, static_cast<Eigen::Index>(g)), every_slot, 1e-6) << g;
  }
  // A scan that heard nothing is compared over every AP-band at not_heard_dbm.
  const Observation nothing = Observation::Constant(6, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(localizer.KnnSquaredDistance({nothing}).isApprox(knn_all.KnnSquaredDistance({nothing})));
}

// A strong AP the scan dropped costs the true point a bounded log(p_drop), not tens of nats: the
// scan is still placed at its point.
TEST(FingerprintLocalizer, ADroppedStrongReadingDoesNotMoveTheEstimate) {
  const FingerprintMap map = MakeMap();
  Observation o = ObserveAt(map, 13);  // (1, 2): next to AP 0
  o(0) = std::numeric_limits<double>::quiet_NaN();  // its 2.4 GHz radio dropped
  const FingerprintLocalizer localizer(map, LocalizerParams{});
  EXPECT_LE((localizer.Bayes({o})[0] - map.points_m[13]).norm(), 1.0);
  EXPECT_LE((localizer.Knn({o})[0] - map.points_m[13]).norm(), 1.0);
  LocalizerParams no_drops;
  no_drops.drop_probability = 0;
  const Eigen::MatrixXd with = localizer.BayesLogLikelihood({o}), without = FingerprintLocalizer(map, no_drops).BayesLogLikelihood({o});
  EXPECT_GT(with(0, 13) - without(0, 13), 5.0);
}

TEST(FingerprintLocalizer, AMissingReadingRulesOutWhereTheApIsStrong) {
  // Two points with the same fingerprint but for AP 2's 5 GHz radio, strong at one, absent at
  // the other: a scan that does not hear that radio is placed at the second.
  std::vector<Point2d> points = {Point2d(0, 0), Point2d(5, 0)};
  FingerprintMap map(points, {1, 1}, 1);
  for (std::size_t g = 0; g < 2; ++g) {
    map.mean_dbm[map.Offset(g, 0, Band::k2G4)] = -60;
    map.variance_db2[map.Offset(g, 0, Band::k2G4)] = 9;
    map.mean_dbm[map.Offset(g, 0, Band::k5G)] = g == 0 ? -50 : -100;
    map.variance_db2[map.Offset(g, 0, Band::k5G)] = 9;
  }
  const FingerprintLocalizer localizer(map, LocalizerParams{});
  Observation o(2);
  o << -60, std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(localizer.Bayes({o})[0], points[1]);
  o(1) = -51;
  EXPECT_EQ(localizer.Bayes({o})[0], points[0]);
}

// A phone reading 4 dB low (or 3 dB high) against the survey's: the walk's marginal likelihood
// finds its offset without knowing where the scans were taken, and taking it off brings the
// estimates back to those of a calibrated phone.
TEST(FingerprintLocalizer, AWalksDeviceOffsetIsFoundFromTheWalkAlone) {
  const FingerprintMap map = MakeMap();
  const FingerprintLocalizer localizer(map, LocalizerParams{});
  Rng rng(11);
  std::vector<Point2d> truth;
  std::vector<Observation> calibrated;
  for (int k = 0; k < 60; ++k) {
    truth.emplace_back(rng.Uniform(0, 20), rng.Uniform(0, 10));
    calibrated.push_back(NoisyObservation(truth.back(), 2.0, rng));
  }
  EXPECT_NEAR(localizer.DeviceOffsetDb(calibrated), 0.0, 0.5);
  auto mean_error = [&](const std::vector<Point2d>& estimates) {
    double sum = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) sum += (estimates[i] - truth[i]).norm();
    return sum / static_cast<double>(truth.size());
  };
  for (const double offset : {-4.0, 3.0}) {
    std::vector<Observation> walk = calibrated;
    for (Observation& o : walk) o.array() += offset;
    const double found = localizer.DeviceOffsetDb(walk);
    EXPECT_NEAR(found, offset, 0.5);
    const std::vector<Observation> corrected = WithoutOffset(walk, found);
    for (std::size_t i = 0; i < walk.size(); ++i) {
      for (Eigen::Index s = 0; s < walk[i].size(); ++s) {
        EXPECT_EQ(std::isnan(corrected[i](s)), std::isnan(calibrated[i](s)));
        if (!std::isnan(walk[i](s))) {
          EXPECT_DOUBLE_EQ(corrected[i](s), walk[i](s) - found);
        }
      }
    }
    const double raw_error = mean_error(localizer.Bayes(walk)), corrected_error = mean_error(localizer.Bayes(corrected));
    RecordProperty("offset_" + std::to_string(static_cast<int>(offset)),
                   std::to_string(found) + " dB; Bayes " + std::to_string(raw_error) + " -> " + std::to_string(corrected_error) + " m");
    EXPECT_LT(corrected_error, raw_error);
    EXPECT_LT(corrected_error, mean_error(localizer.Bayes(calibrated)) + 0.2);
  }
  // An offset beyond the search range ends on its bound; a walk that heard nothing has none.
  LocalizerParams narrow;
  narrow.max_device_offset_db = 2;
  std::vector<Observation> far = calibrated;
  for (Observation& o : far) o.array() -= 6;
  EXPECT_NEAR(FingerprintLocalizer(map, narrow).DeviceOffsetDb(far), -2.0, 0.01);
  EXPECT_EQ(localizer.DeviceOffsetDb({Observation::Constant(6, std::numeric_limits<double>::quiet_NaN())}), 0.0);
  EXPECT_EQ(localizer.DeviceOffsetDb({}), 0.0);
  // A long walk (its offset estimated from 1 000 evenly strided scans) still finds it.
  std::vector<Observation> long_walk;
  for (int k = 0; k < 1500; ++k) {
    long_walk.push_back(NoisyObservation(Point2d(rng.Uniform(0, 20), rng.Uniform(0, 10)), 2.0, rng));
    long_walk.back().array() -= 2.5;
  }
  EXPECT_NEAR(localizer.DeviceOffsetDb(long_walk), -2.5, 0.3);
}

TEST(ParticleFilter, RefinesANoisyWalkAndIsDeterministic) {
  const FingerprintMap map = MakeMap();
  const FingerprintLocalizer localizer(map, LocalizerParams{});
  // A walk along y = 5 at 1.2 m/s, a scan every 2.5 s, readings with 4 dB noise.
  Rng rng(11);
  std::vector<Observation> walk;
  std::vector<double> t;
  std::vector<Point2d> truth;
  for (int k = 0; k < 7; ++k) {
    const Point2d p(1.0 + 3.0 * k, 5.0);
    walk.push_back(NoisyObservation(p, 4.0, rng));
    t.push_back(2.5 * k);
    truth.push_back(p);
  }
  ParticleFilterParams params;
  params.particles = 1000;
  const ParticleFilter filter(localizer, nullptr, params);
  for (const PfLikelihood kind : {PfLikelihood::kBayes, PfLikelihood::kKnn}) {
    const std::vector<Point2d> tracked = filter.Track(walk, t, kind, Rng(5));
    const std::vector<Point2d> plain = kind == PfLikelihood::kBayes ? localizer.Bayes(walk) : localizer.Knn(walk);
    std::vector<double> pf_error, plain_error;
    for (std::size_t k = 0; k < walk.size(); ++k) {
      pf_error.push_back((tracked[k] - truth[k]).norm());
      plain_error.push_back((plain[k] - truth[k]).norm());
    }
    SCOPED_TRACE(kind == PfLikelihood::kBayes ? "bayes" : "knn");
    EXPECT_LT(SummarizeErrors(pf_error).mean_m, SummarizeErrors(plain_error).mean_m);
    EXPECT_LT(SummarizeErrors(pf_error).mean_m, 2.5);
    EXPECT_EQ(filter.Track(walk, t, kind, Rng(5)), tracked);
  }
  EXPECT_THROW(filter.Track(walk, {0.0}, PfLikelihood::kBayes, Rng(1)), InputError);
  std::vector<double> back = t;
  back[3] = 0.0;
  EXPECT_THROW(filter.Track(walk, back, PfLikelihood::kBayes, Rng(1)), InputError);
  ParticleFilterParams bad;
  bad.temperature = 0;
  EXPECT_THROW(ParticleFilter(localizer, nullptr, bad), ConfigError);
}

// A robot's odometry: the particles follow the measured moves. A stop-and-go walk (0.5 m/s,
// standing at two places) with noisy readings, which the walking model cannot follow as well.
TEST(ParticleFilter, OdometryFollowsTheMovesAndBeatsTheWalkingModel) {
  const FingerprintMap map = MakeMap();
  const FingerprintLocalizer localizer(map, LocalizerParams{});
  Rng rng(12);
  std::vector<Observation> walk;
  std::vector<double> t;
  std::vector<Point2d> truth, moves;
  Point2d p(1.0, 2.0);
  for (int k = 0; k < 24; ++k) {
    const bool standing = (k >= 6 && k < 10) || (k >= 16 && k < 19);
    const Point2d step = standing ? Point2d(0, 0) : (k < 12 ? Point2d(1.5, 0.0) : Point2d(0.5, 0.5));
    if (k > 0) p += step;
    walk.push_back(NoisyObservation(p, 5.0, rng));
    t.push_back(3.0 * k);
    truth.push_back(p);
    moves.push_back(k == 0 ? Point2d(0, 0) : step);
  }
  ParticleFilterParams params;
  params.particles = 1000;
  params.speed_mps = 0.5;
  params.speed_sigma_mps = 0.5;
  const ParticleFilter filter(localizer, nullptr, params);
  auto mean_error = [&](const std::vector<Point2d>& estimate) {
    std::vector<double> e;
    for (std::size_t k = 0; k < estimate.size(); ++k) e.push_back((estimate[k] - truth[k]).norm());
    return SummarizeErrors(e).mean_m;
  };
  const double walking = mean_error(filter.Track(walk, t, PfLikelihood::kBayes, Rng(5)));
  const std::vector<Point2d> followed = filter.Track(walk, t, PfLikelihood::kBayes, Rng(5), &moves);
  RecordProperty("mean_error", std::to_string(walking) + " walking, " + std::to_string(mean_error(followed)) + " odometry");
  EXPECT_LT(mean_error(followed), walking);
  EXPECT_LT(mean_error(followed), 1.5);
  EXPECT_EQ(filter.Track(walk, t, PfLikelihood::kBayes, Rng(5), &moves), followed);
  // The estimate moves as the odometry says between two scans, within its noise.
  EXPECT_LT((followed[8] - followed[7]).norm(), 0.5);
  std::vector<Point2d> short_moves(moves.begin(), moves.end() - 1);
  EXPECT_THROW(filter.Track(walk, t, PfLikelihood::kBayes, Rng(1), &short_moves), InputError);
  std::vector<Point2d> nan_moves = moves;
  nan_moves[4].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(filter.Track(walk, t, PfLikelihood::kBayes, Rng(1), &nan_moves), InputError);
}

// With odometry the likelihood is tempered by odometry_temperature: a stretch of scans that all
// point 4 m off the track (a map wrong over that stretch, alike from scan to scan) pulls a filter
// that trusts its moves less away when the scans weigh less.
TEST(ParticleFilter, OdometryTemperatureWeighsAStretchOfAlikeErrorsLess) {
  const FingerprintMap map = MakeMap();
  const FingerprintLocalizer localizer(map, LocalizerParams{});
  Rng rng(3);
  std::vector<Observation> walk;
  std::vector<double> t;
  std::vector<Point2d> truth, moves;
  for (int k = 0; k < 17; ++k) {
    const Point2d p(2.0 + k, 3.0);
    const bool wrong = k >= 6 && k < 12;
    walk.push_back(NoisyObservation(wrong ? Point2d(p + Point2d(0, 4)) : p, 2.0, rng));
    t.push_back(2.0 * k);
    truth.push_back(p);
    moves.push_back(k == 0 ? Point2d(0, 0) : Point2d(1, 0));
  }
  auto stretch_error = [&](const std::vector<Point2d>& estimate) {
    double sum = 0;
    for (int k = 6; k < 12; ++k) sum += (estimate[static_cast<std::size_t>(k)] - truth[static_cast<std::size_t>(k)]).norm();
    return sum / 6;
  };
  ParticleFilterParams params;
  params.particles = 1000;
  const ParticleFilter tempered(localizer, nullptr, params);
  ParticleFilterParams as_walking = params;
  as_walking.odometry_temperature = as_walking.temperature;
  const ParticleFilter untempered(localizer, nullptr, as_walking);
  const double with = stretch_error(tempered.Track(walk, t, PfLikelihood::kBayes, Rng(7), &moves));
  const double without = stretch_error(untempered.Track(walk, t, PfLikelihood::kBayes, Rng(7), &moves));
  RecordProperty("stretch_error", std::to_string(with) + " tempered, " + std::to_string(without) + " at the walking model's");
  EXPECT_LT(with, without - 1.0);
  // The walking model keeps its own temperature.
  EXPECT_EQ(tempered.Track(walk, t, PfLikelihood::kBayes, Rng(7)), untempered.Track(walk, t, PfLikelihood::kBayes, Rng(7)));
  ParticleFilterParams bad;
  bad.odometry_temperature = 0;
  EXPECT_THROW(ParticleFilter(localizer, nullptr, bad), ConfigError);
}

TEST(ParticleFilter, ParticlesDoNotWalkThroughWalls) {
  // Two rooms split by a wall at x = 10 with no door. The scans say (8, 5) three times, then
  // (12, 5): without the wall the filter follows to the right room; with it the particles
  // cannot cross (redrawing from the scans is off here), so the estimates stay on the left.
  const FingerprintMap map = MakeMap();
  const FingerprintLocalizer localizer(map, LocalizerParams{});
  OccupancyGrid walls(210, 110, 0.1, Pose2d{Point2d(-0.5, -0.5), 0.0});
  for (int r = 0; r < 110; ++r) {
    for (int c = 0; c < 210; ++c) walls.at({c, r}) = (c >= 103 && c <= 106) ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
  }
  std::vector<Observation> walk;
  std::vector<double> t;
  for (int k = 0; k < 6; ++k) {
    walk.push_back(ObserveAt(map, 11 * (k < 3 ? 8 : 12) + 5));
    t.push_back(2.5 * k);
  }
  ParticleFilterParams params;
  params.particles = 400;
  params.injection_fraction = 0;
  const std::vector<Point2d> free_walk = ParticleFilter(localizer, nullptr, params).Track(walk, t, PfLikelihood::kBayes, Rng(3));
  EXPECT_GT(free_walk.back().x(), 10.5);
  for (const Point2d& p : ParticleFilter(localizer, &walls, params).Track(walk, t, PfLikelihood::kBayes, Rng(3))) {
    EXPECT_LT(p.x(), 10.0);
  }
}

TEST(FingerprintLocalizer, BadInputIsNamed) {
  EXPECT_THROW(FingerprintLocalizer(FingerprintMap{}, LocalizerParams{}), InputError);
  FingerprintMap empty_values({Point2d(0, 0)}, {1}, 2);  // every mean NaN
  EXPECT_THROW(FingerprintLocalizer(empty_values, LocalizerParams{}), InputError);
  LocalizerParams bad;
  bad.knn_k = 0;
  EXPECT_THROW(FingerprintLocalizer(MakeMap(), bad), ConfigError);
  LocalizerParams bad_offset;
  bad_offset.max_device_offset_db = std::numeric_limits<double>::infinity();
  EXPECT_THROW(FingerprintLocalizer(MakeMap(), bad_offset), ConfigError);
}

TEST(Statistics, ErrorSummaryAndPercentile) {
  const ErrorSummary s = SummarizeErrors({1, 2, 3, 4, 10});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean_m, 4.0);
  EXPECT_DOUBLE_EQ(s.median_m, 3.0);
  EXPECT_DOUBLE_EQ(s.p80_m, 5.2);  // between 4 and 10 at rank 3.2
  EXPECT_DOUBLE_EQ(s.max_m, 10.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 50)));
}

}  // namespace
}  // namespace auf::localization
