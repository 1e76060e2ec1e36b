#include "auf/core/recovery/lost_recovery.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"

namespace auf::recovery {
namespace {

AccessPoint MakeAp(const std::string& name, std::uint64_t mac, bool dual) {
  AccessPoint ap;
  ap.name = name;
  ap.bssid[BandIndex(Band::k2G4)] = Bssid(mac);
  if (dual) ap.bssid[BandIndex(Band::k5G)] = Bssid(mac + 1);
  return ap;
}

struct Floor {
  FingerprintDatabase db;
  std::vector<int> regions;
  ApTable aps;
  std::vector<double> truth24, truth5;  // AP 0's noise-free signal per location
  std::vector<bool> lost24, lost5;
};

// 300 scans on a 30 x 12 m floor in two regions. AP 0 is dual band: 2.4 GHz follows
// -38 - 22 log10(d) plus shadowing, 5 GHz lies 6 + 7 log10(d) dB below with the same shadowing;
// readings carry 2 dB noise and are lost at random (15 % on 2.4, 20 % on 5). AP 1 is single
// band; AP 2 is dual band but its 5 GHz radio is never heard with its 2.4 GHz one.
Floor MakeFloor(Rng& rng) {
  Floor f;
  std::vector<Point2d> locations;
  for (int i = 0; i < 300; ++i) locations.emplace_back(rng.Uniform(0, 30), rng.Uniform(0, 12));
  f.db = FingerprintDatabase(locations, 3);
  f.aps.Add(MakeAp("A0", 0x10, true));
  f.aps.Add(MakeAp("A1", 0x20, false));
  f.aps.Add(MakeAp("A2", 0x30, true));
  const Point2d ap(12, 6);
  for (int i = 0; i < 300; ++i) {
    const Point2d p = locations[static_cast<std::size_t>(i)];
    f.regions.push_back(p.x() < 15 ? 0 : 1);
    const double d = std::max(1.0, (p - ap).norm());
    const double shadow = 3 * std::sin(p.x() / 2.5) * std::cos(p.y() / 3.0);
    const double c24 = -38 - 22 * std::log10(d) + shadow, c5 = c24 - 6 - 7 * std::log10(d);
    f.truth24.push_back(c24);
    f.truth5.push_back(c5);
    f.lost24.push_back(rng.Bernoulli(0.15));
    f.lost5.push_back(rng.Bernoulli(0.20));
    const auto at = static_cast<std::size_t>(i);
    if (!f.lost24.back()) f.db.Set(at, 0, Band::k2G4, std::round(c24 + rng.Normal(0, 2)), Provenance::kMeasured);
    if (!f.lost5.back()) f.db.Set(at, 0, Band::k5G, std::round(c5 + rng.Normal(0, 2)), Provenance::kMeasured);
    if (rng.Bernoulli(0.7)) f.db.Set(at, 1, Band::k2G4, -70, Provenance::kMeasured);
    if (i % 2) f.db.Set(at, 2, Band::k2G4, -75, Provenance::kMeasured);
    else f.db.Set(at, 2, Band::k5G, -82, Provenance::kMeasured);
  }
  return f;
}

// n samples at uniform random places on a 20 x 10 m floor: f(x) plus Gaussian noise.
template <typename F>
void SmoothSamples(std::uint64_t seed, int n, double noise_sigma, const F& f, std::vector<Point2d>& x,
                   std::vector<double>& y) {
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    x.emplace_back(rng.Uniform(0, 20), rng.Uniform(0, 10));
    y.push_back(f(x.back()) + rng.Normal(0, noise_sigma));
  }
}

TEST(Svr, FitsASmoothFunctionAndCrossValidates) {
  std::vector<Point2d> x;
  std::vector<double> y;
  SmoothSamples(1, 200, 0.5, [](const Point2d& p) { return 5 + 2 * std::sin(p.x() / 3); }, x, y);
  const SvrModel model = SvrModel::Train(x, y, SvrSettings{});
  EXPECT_GT(model.support_vectors(), 0u);
  EXPECT_NEAR(model.Predict(Point2d(4.71, 5)), 5 + 2 * std::sin(4.71 / 3), 0.6);
  const double rmse = CrossValidationRmse(x, y, SvrSettings{}, 5, 1);
  EXPECT_GT(rmse, 0.3);
  EXPECT_LT(rmse, 1.0);
  EXPECT_EQ(rmse, CrossValidationRmse(x, y, SvrSettings{}, 5, 1));  // deterministic
  EXPECT_THROW(SvrModel::Train({}, {}, SvrSettings{}), InputError);
  SvrSettings bad;
  bad.c = -1;
  EXPECT_THROW(SvrModel::Train(x, y, bad), ConfigError);
}

TEST(Svr, PrecomputedKernelGivesLibsvmsOwnModel) {
  std::vector<Point2d> x;
  std::vector<double> y;
  SmoothSamples(4, 150, 1.0, [](const Point2d& p) { return 8 + 3 * std::cos(p.y() / 2); }, x, y);
  SvrSettings own;
  own.max_precomputed_samples = 0;  // libsvm's RBF kernel
  SvrSettings precomputed;
  ASSERT_GE(precomputed.max_precomputed_samples, 150);
  const SvrModel a = SvrModel::Train(x, y, own), b = SvrModel::Train(x, y, precomputed);
  EXPECT_EQ(a.support_vectors(), b.support_vectors());
  for (double px = 0.5; px < 20; px += 1.7) {
    for (double py = 0.5; py < 10; py += 1.3) EXPECT_NEAR(a.Predict({px, py}), b.Predict({px, py}), 1e-6);
  }
  SvrSettings bad;
  bad.max_precomputed_samples = -1;
  EXPECT_THROW(SvrModel::Train(x, y, bad), ConfigError);
}

TEST(LostRecovery, RecoversOneBandFromTheOtherWithinTheNoise) {
  Rng rng(2);
  Floor f = MakeFloor(rng);
  const LostRecoveryReport report = RecoverLostSignals(f.db, f.regions, f.aps, LostRecoveryParams{});
  ASSERT_EQ(report.aps.size(), 3u);
  const ApLostRecovery& a0 = report.aps[0];
  EXPECT_EQ(a0.model, DifferenceModel::kSvr);
  EXPECT_GT(a0.pairs, 150);
  EXPECT_GT(a0.cv_rmse_db, 0.0);
  EXPECT_EQ(a0.regions_on_floor_model, 0);
  double squared = 0;
  int recovered = 0;
  for (std::size_t i = 0; i < 300; ++i) {
    const bool one_lost = f.lost24[i] != f.lost5[i];
    if (!one_lost) continue;
    const Band band = f.lost24[i] ? Band::k2G4 : Band::k5G;
    ASSERT_EQ(f.db.provenance(i, 0, band), Provenance::kRecoveredDualBand);
    const double e = f.db.rssi_dbm(i, 0, band) - (f.lost24[i] ? f.truth24[i] : f.truth5[i]);
    squared += e * e;
    ++recovered;
  }
  EXPECT_EQ(recovered, a0.recovered_2g4 + a0.recovered_5g);
  // The other band's 2 dB noise plus the difference model's error.
  EXPECT_LT(std::sqrt(squared / recovered), 3.0);
  // Both lost: the weak value on both bands.
  for (std::size_t i = 0; i < 300; ++i) {
    if (f.lost24[i] && f.lost5[i]) {
      EXPECT_EQ(f.db.rssi_dbm(i, 0, Band::k5G), kLostSignalDbm);
      EXPECT_EQ(f.db.provenance(i, 0, Band::k2G4), Provenance::kFilledWeak);
    }
  }
  // Single band: not heard is weak; the other band does not exist.
  EXPECT_EQ(report.aps[1].model, DifferenceModel::kSingleBand);
  EXPECT_GT(report.aps[1].filled_weak, 50);
  EXPECT_EQ(f.db.Count(Provenance::kLost), 300u);  // AP 1's missing 5 GHz radio only
  // No pairs: the floor's median difference (AP 0's pairs, about 12 dB here).
  EXPECT_EQ(report.aps[2].model, DifferenceModel::kFloorMedian);
  EXPECT_NEAR(f.db.rssi_dbm(0, 2, Band::k2G4), -82 + report.floor_median_difference_db, 1e-9);
  EXPECT_GT(report.floor_median_difference_db, 8);
}

TEST(LostRecovery, CrossValidatesTheRegionsModelsItChoosesFor) {
  // Six 5 m wide rooms in a row, the band difference 5 and 15 dB in turn (every other wall costs
  // 5 GHz more), flat within each room. The rooms' own models need no detail; a floor-wide model
  // must follow every step. Cross-validating the regions' models picks the
  // smoothest kernel, and their recovered readings are closer to the truth than with the
  // settings a floor-wide cross-validation picks for them (2.08 against 2.23 dB here).
  Rng rng(4);
  std::vector<Point2d> locations;
  for (int i = 0; i < 600; ++i) locations.emplace_back(rng.Uniform(0, 30), rng.Uniform(0, 12));
  FingerprintDatabase db(locations, 1);
  ApTable aps;
  aps.Add(MakeAp("A0", 0x10, true));
  std::vector<int> regions;
  std::vector<double> truth24, truth5;
  for (std::size_t i = 0; i < locations.size(); ++i) {
    const Point2d p = locations[i];
    const int room = std::min(5, static_cast<int>(p.x() / 5));
    regions.push_back(room);
    const double c24 = -45 - 20 * std::log10(std::max(1.0, (p - Point2d(15, 6)).norm()));
    const double c5 = c24 - (room % 2 == 0 ? 5.0 : 15.0);
    truth24.push_back(c24);
    truth5.push_back(c5);
    if (!rng.Bernoulli(0.2)) db.Set(i, 0, Band::k2G4, c24 + rng.Normal(0, 2), Provenance::kMeasured);
    if (!rng.Bernoulli(0.2)) db.Set(i, 0, Band::k5G, c5 + rng.Normal(0, 2), Provenance::kMeasured);
  }
  auto recover = [&](bool per_region, double* rmse) {
    FingerprintDatabase copy = db;
    LostRecoveryParams params;
    params.cv_per_region = per_region;
    const LostRecoveryReport report = RecoverLostSignals(copy, regions, aps, params);
    double squared = 0;
    int n = 0;
    for (std::size_t i = 0; i < locations.size(); ++i) {
      for (const Band band : kBands) {
        if (copy.provenance(i, 0, band) != Provenance::kRecoveredDualBand) continue;
        const double e = copy.rssi_dbm(i, 0, band) - (band == Band::k2G4 ? truth24[i] : truth5[i]);
        squared += e * e;
        ++n;
      }
    }
    EXPECT_GT(n, 100);
    *rmse = std::sqrt(squared / n);
    return report.aps[0].settings;
  };
  double per_region_rmse = 0, floor_rmse = 0;
  const SvrSettings per_region = recover(true, &per_region_rmse);
  const SvrSettings floor = recover(false, &floor_rmse);
  EXPECT_EQ(per_region.gamma_per_m2, LostRecoveryParams{}.gamma_grid_per_m2.front());
  EXPECT_GT(floor.gamma_per_m2, per_region.gamma_per_m2);
  EXPECT_LT(per_region_rmse, floor_rmse);
}

TEST(LostRecovery, FixedSettingsAndRegionFallback) {
  Rng rng(3);
  Floor f = MakeFloor(rng);
  // Region 2 holds a single scan: too few pairs for its own model.
  f.regions[0] = 2;
  LostRecoveryParams fixed;
  fixed.cross_validate = false;
  const LostRecoveryReport report = RecoverLostSignals(f.db, f.regions, f.aps, fixed);
  EXPECT_EQ(report.aps[0].settings.c, 10.0);
  EXPECT_EQ(report.aps[0].cv_rmse_db, 0.0);
  EXPECT_EQ(report.aps[0].regions_on_floor_model, f.lost24[0] != f.lost5[0] ? 1 : 0);
  EXPECT_THROW(RecoverLostSignals(f.db, {0, 1}, f.aps, fixed), InputError);
  LostRecoveryParams bad;
  bad.folds = 1;
  EXPECT_THROW(RecoverLostSignals(f.db, f.regions, f.aps, bad), ConfigError);
}

}  // namespace
}  // namespace auf::recovery
