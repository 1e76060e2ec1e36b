#include "auf/core/recovery/signal_recovery.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <set>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"

namespace auf::recovery {
namespace {

// The peer generator's model in small: two dual-band APs on a 20 x 8 m floor split in two
// regions, log-distance path loss plus a smooth shadowing field, 2 dB noise, random losses and
// 4 % outliers of 10-25 dB; the previous day is the same field 3 dB weaker (the day shift).
struct World {
  SignalRecoveryInput input;
  std::vector<std::array<double, 4>> clean;  // per scan: AP0 2.4, AP0 5, AP1 2.4, AP1 5
  std::set<std::tuple<std::size_t, std::size_t, int>> outliers;
};

double Clean(const Point2d& p, int ap, Band band) {
  const Point2d at = ap == 0 ? Point2d(4, 4) : Point2d(16, 4);
  const double d = std::max(1.0, std::hypot((p - at).norm(), 2.0));
  const double shadow = 3 * std::sin(p.x() / 2.2 + ap) * std::cos(p.y() / 1.8);
  return band == Band::k2G4 ? -38 - 22 * std::log10(d) + shadow : -44 - 29 * std::log10(d) + 0.7 * shadow;
}

World MakeWorld(Rng& rng, bool with_previous) {
  World w;
  std::vector<Point2d> scans, previous;
  for (int lane = 0; lane < 5; ++lane) {
    for (int k = 0; k < 40; ++k) {
      scans.emplace_back(0.25 + k * 0.5, 0.8 + lane * 1.6);
      previous.emplace_back(0.25 + k * 0.5 + 0.1, 0.8 + lane * 1.6 - 0.1);
    }
  }
  w.input.survey = FingerprintDatabase(scans, 2);
  for (int a = 0; a < 2; ++a) {
    AccessPoint ap;
    ap.name = "AP" + std::to_string(a);
    ap.bssid[0] = Bssid(0x100 + 2 * static_cast<std::uint64_t>(a));
    ap.bssid[1] = Bssid(0x101 + 2 * static_cast<std::uint64_t>(a));
    w.input.aps.Add(ap);
  }
  FingerprintDatabase before(previous, 2);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    w.input.region_of_location.push_back(scans[i].x() < 10 ? 0 : 1);
    std::array<double, 4> c{};
    for (int a = 0; a < 2; ++a) {
      for (const Band band : kBands) {
        const double clean = Clean(scans[i], a, band);
        c[static_cast<std::size_t>(2 * a + BandIndex(band))] = clean;
        before.Set(i, static_cast<std::size_t>(a), band, std::round(Clean(previous[i], a, band) - 3 + rng.Normal(0, 2)),
                   Provenance::kMeasured);
        if (rng.Bernoulli(band == Band::k2G4 ? 0.10 : 0.15)) continue;  // lost
        double v = std::round(clean + rng.Normal(0, 2));
        if (rng.Bernoulli(0.04)) {
          v += (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(10, 25);
          w.outliers.insert({i, static_cast<std::size_t>(a), BandIndex(band)});
        }
        w.input.survey.Set(i, static_cast<std::size_t>(a), band, v, Provenance::kMeasured);
      }
    }
    w.clean.push_back(c);
  }
  if (with_previous) w.input.previous = before;
  for (int gx = 0; gx < 25; ++gx) {
    for (int gy = 0; gy < 10; ++gy) {
      w.input.grid_m.emplace_back(0.4 + gx * 0.8, 0.4 + gy * 0.8);
      w.input.region_of_grid.push_back(w.input.grid_m.back().x() < 10 ? 0 : 1);
    }
  }
  return w;
}

TEST(SignalRecovery, MaintenanceReplacesAbnormalCellsFromThePreviousDayShifted) {
  Rng rng(1);
  const World w = MakeWorld(rng, true);
  const SignalRecoveryResult r = RecoverSignals(w.input, SignalRecoveryParams{});
  EXPECT_EQ(r.detection.size(), 8u);  // 2 regions x 2 APs x 2 bands
  EXPECT_TRUE(r.resurvey_locations.empty());
  ASSERT_EQ(r.shifts.size(), 4u);
  for (const DayShift& s : r.shifts) {
    EXPECT_NEAR(s.shift_db, 3.0, 0.7) << "AP " << s.ap;  // today is 3 dB stronger than the previous day
    EXPECT_GT(s.pairs, 100);
  }
  // Flags against the injected outliers, and the replaced values against the clean signal.
  std::size_t flagged = 0, hits = 0;
  double squared = 0;
  for (std::size_t i = 0; i < w.clean.size(); ++i) {
    for (std::size_t a = 0; a < 2; ++a) {
      for (const Band band : kBands) {
        if (r.recovered.provenance(i, a, band) != Provenance::kRecoveredFromPrevious) continue;
        ++flagged;
        hits += w.outliers.count({i, a, BandIndex(band)});
        const double e = r.recovered.rssi_dbm(i, a, band) - w.clean[i][2 * a + static_cast<std::size_t>(BandIndex(band))];
        squared += e * e;
      }
    }
  }
  ASSERT_GT(flagged, 0u);
  EXPECT_GE(static_cast<double>(hits) / static_cast<double>(flagged), 0.8);
  EXPECT_GE(static_cast<double>(hits) / static_cast<double>(w.outliers.size()), 0.85);
  EXPECT_LT(std::sqrt(squared / static_cast<double>(flagged)), 3.5);
  // The map against the clean field.
  double map_squared = 0;
  for (std::size_t g = 0; g < w.input.grid_m.size(); ++g) {
    const double e = r.map.mean(g, 0, Band::k2G4) - Clean(w.input.grid_m[g], 0, Band::k2G4);
    map_squared += e * e;
    EXPECT_GT(r.map.variance(g, 0, Band::k2G4), 0.5);
  }
  EXPECT_LT(std::sqrt(map_squared / static_cast<double>(w.input.grid_m.size())), 2.0);
  EXPECT_GT(r.times.detect_s, 0.0);
}

TEST(SignalRecovery, FirstSurveyListsResurveyPointsAndThreadsChangeNothing) {
  Rng rng(2);
  const World w = MakeWorld(rng, false);
  const SignalRecoveryResult one = RecoverSignals(w.input, SignalRecoveryParams{});
  EXPECT_FALSE(one.resurvey_locations.empty());
  EXPECT_GT(one.recovered.Count(Provenance::kPredictedByGp), 0u);
  EXPECT_EQ(one.recovered.Count(Provenance::kRecoveredFromPrevious), 0u);
  EXPECT_EQ(one.recovered.Count(Provenance::kLost), 0u);
  SignalRecoveryParams two_threads;
  two_threads.threads = 2;
  const SignalRecoveryResult two = RecoverSignals(w.input, two_threads);
  EXPECT_EQ(one.recovered, two.recovered);
  EXPECT_EQ(one.map.mean_dbm, two.map.mean_dbm);
  EXPECT_EQ(one.resurvey_locations, two.resurvey_locations);
}

// refine_lost: the band difference's estimates of lost readings take (b)'s posterior mean, nearer
// the clean signal; nothing else in the database moves.
TEST(SignalRecovery, RefiningLostReadingsWithTheBandsGpBringsThemNearerTheTruth) {
  Rng rng(3);
  const World w = MakeWorld(rng, false);
  SignalRecoveryParams refine;
  refine.refine_lost = true;
  const SignalRecoveryResult paper = RecoverSignals(w.input, SignalRecoveryParams{});
  const SignalRecoveryResult refined = RecoverSignals(w.input, refine);
  double paper_sq = 0, refined_sq = 0;
  std::size_t lost = 0, changed = 0;
  for (std::size_t i = 0; i < w.clean.size(); ++i) {
    for (std::size_t a = 0; a < 2; ++a) {
      for (const Band band : kBands) {
        const double before = paper.after_lost.rssi_dbm(i, a, band), after = refined.after_lost.rssi_dbm(i, a, band);
        EXPECT_EQ(paper.after_lost.provenance(i, a, band), refined.after_lost.provenance(i, a, band));
        changed += before != after && !(std::isnan(before) && std::isnan(after));
        if (paper.after_lost.provenance(i, a, band) != Provenance::kRecoveredDualBand) {
          if (!std::isnan(before)) {
            EXPECT_EQ(before, after) << i << " " << a;
          }
          continue;
        }
        ++lost;
        if (before == after) continue;  // flagged abnormal: (c) replaces it
        const double clean = w.clean[i][2 * a + static_cast<std::size_t>(BandIndex(band))];
        paper_sq += (before - clean) * (before - clean);
        refined_sq += (after - clean) * (after - clean);
      }
    }
  }
  ASSERT_GT(lost, 50u);
  EXPECT_GT(refined.lost_refined, lost / 2);
  EXPECT_LE(refined.lost_refined, lost);  // the flagged ones keep the SVR's value
  EXPECT_EQ(changed, refined.lost_refined);
  EXPECT_EQ(paper.lost_refined, 0u);
  const double paper_rmse = std::sqrt(paper_sq / static_cast<double>(changed));
  const double refined_rmse = std::sqrt(refined_sq / static_cast<double>(changed));
  EXPECT_LT(refined_rmse, 0.6 * paper_rmse) << refined_rmse << " dB against " << paper_rmse;  // 1.08 / 2.57
}

// First survey: the resurvey's sojourn readings (the clean signal plus 1 dB noise here) replace
// the GP's predictions at the listed locations, and the map refitted on the merged database is
// closer to the clean field. Stage (d) alone on RecoverSignals's database gives its map.
TEST(SignalRecovery, TheResurveyReplacesPredictionsAndTheMapIsRefittedAlone) {
  Rng rng(5);
  const World w = MakeWorld(rng, false);
  const SignalRecoveryParams params;
  const SignalRecoveryResult r = RecoverSignals(w.input, params);
  const FingerprintMap again = FitFingerprintMap(r.recovered, w.input.region_of_location, w.input.aps, w.input.grid_m,
                                                 w.input.region_of_grid, params, r.detection);
  EXPECT_EQ(again.mean_dbm, r.map.mean_dbm);
  EXPECT_EQ(again.variance_db2, r.map.variance_db2);

  // The robot stops at every listed location but the last; the last AP's 5 GHz radio is not heard.
  ASSERT_GT(r.resurvey_locations.size(), 2u);
  std::vector<std::size_t> visited(r.resurvey_locations.begin(), r.resurvey_locations.end() - 1);
  std::vector<Point2d> stops_m;
  std::vector<Scan> scans;
  for (const std::size_t i : visited) {
    stops_m.push_back(w.input.survey.locations_m()[i]);
    for (int k = 0; k < 3; ++k) {
      Scan scan;
      for (int a = 0; a < 2; ++a) {
        for (const Band band : kBands) {
          if (a == 1 && band == Band::k5G) continue;
          scan.readings.push_back({a, band, w.clean[i][static_cast<std::size_t>(2 * a + BandIndex(band))] + rng.Normal(0, 1)});
        }
      }
      scans.push_back(scan);
    }
  }
  std::vector<std::vector<const Scan*>> scans_of_stop(visited.size());
  for (std::size_t k = 0; k < visited.size(); ++k) {
    for (int j = 0; j < 3; ++j) scans_of_stop[k].push_back(&scans[3 * k + static_cast<std::size_t>(j)]);
  }
  const FingerprintDatabase stops = DatabaseFromStops(stops_m, scans_of_stop, 2);
  // The mean of a stop's three readings.
  EXPECT_NEAR(stops.rssi_dbm(0, 0, Band::k2G4),
              (*scans[0].readings[0].rssi_dbm + *scans[1].readings[0].rssi_dbm + *scans[2].readings[0].rssi_dbm) / 3, 1e-12);
  EXPECT_EQ(stops.provenance(0, 1, Band::k5G), Provenance::kLost);

  FingerprintDatabase merged = r.recovered;
  const ResurveyMerge merge = MergeResurvey(merged, stops, visited);
  const std::size_t predicted_before = r.recovered.Count(Provenance::kPredictedByGp);
  EXPECT_GT(merge.replaced, 0u);
  EXPECT_EQ(merged.Count(Provenance::kResurveyed), merge.replaced);
  EXPECT_EQ(merged.Count(Provenance::kPredictedByGp), predicted_before - merge.replaced);
  double squared_before = 0, squared_after = 0;
  for (std::size_t k = 0; k < visited.size(); ++k) {
    const std::size_t i = visited[k];
    for (std::size_t a = 0; a < 2; ++a) {
      for (const Band band : kBands) {
        if (merged.provenance(i, a, band) != Provenance::kResurveyed) continue;
        EXPECT_EQ(merged.rssi_dbm(i, a, band), stops.rssi_dbm(k, a, band));
        const double clean = w.clean[i][2 * a + static_cast<std::size_t>(BandIndex(band))];
        squared_before += std::pow(r.recovered.rssi_dbm(i, a, band) - clean, 2);
        squared_after += std::pow(merged.rssi_dbm(i, a, band) - clean, 2);
      }
    }
  }
  EXPECT_LT(squared_after, 0.5 * squared_before);
  // A reading not heard at its stop keeps the prediction and is counted; the unvisited location too.
  for (std::size_t k = 0; k < visited.size(); ++k) {
    if (r.recovered.provenance(visited[k], 1, Band::k5G) == Provenance::kPredictedByGp) {
      EXPECT_EQ(merged.provenance(visited[k], 1, Band::k5G), Provenance::kPredictedByGp);
    }
  }
  EXPECT_GT(merge.not_heard, 0u);
  const FingerprintMap refitted = FitFingerprintMap(merged, w.input.region_of_location, w.input.aps, w.input.grid_m,
                                                    w.input.region_of_grid, params, r.detection);
  EXPECT_NE(refitted.mean_dbm, r.map.mean_dbm);
  EXPECT_THROW(MergeResurvey(merged, stops, std::vector<std::size_t>(visited.size(), merged.location_count())), InputError);
  EXPECT_THROW(MergeResurvey(merged, stops, {}), InputError);
}

// A region's map takes its neighbour's cells within the border margin into the posterior only:
// its hyperparameters are fitted on its own cells. Far from the border its variance (which the
// noise estimate sets) is then the same with or without the margin, even when the neighbour's
// readings are much noisier; its mean moves a little with the mean function, which all cells fit.
TEST(SignalRecovery, BorderCellsEnterTheMapButNotItsHyperparameters) {
  Rng rng(6);
  World w = MakeWorld(rng, false);
  FingerprintDatabase& db = w.input.survey;
  for (std::size_t i = 0; i < db.location_count(); ++i) {
    const double v = db.rssi_dbm(i, 0, Band::k2G4);
    if (w.input.region_of_location[i] == 1 && std::isfinite(v)) {
      db.Set(i, 0, Band::k2G4, v + rng.Normal(0, 12), Provenance::kMeasured);
    }
  }
  SignalRecoveryParams with_margin, without;
  without.border_margin_m = 0;
  const FingerprintMap a = FitFingerprintMap(db, w.input.region_of_location, w.input.aps, w.input.grid_m,
                                             w.input.region_of_grid, with_margin, {});
  const FingerprintMap b = FitFingerprintMap(db, w.input.region_of_location, w.input.aps, w.input.grid_m,
                                             w.input.region_of_grid, without, {});
  int far = 0, near = 0;
  for (std::size_t g = 0; g < w.input.grid_m.size(); ++g) {
    const double x = w.input.grid_m[g].x();
    if (x < 3.5) {
      ++far;
      EXPECT_NEAR(a.variance(g, 0, Band::k2G4), b.variance(g, 0, Band::k2G4), 0.01 * b.variance(g, 0, Band::k2G4)) << g;
      EXPECT_NEAR(a.mean(g, 0, Band::k2G4), b.mean(g, 0, Band::k2G4), 0.5) << g;
    } else if (x > 8.5 && x < 10) {
      // At the border the neighbour's cells do enter.
      near += std::abs(a.mean(g, 0, Band::k2G4) - b.mean(g, 0, Band::k2G4)) > 0.05;
    }
  }
  EXPECT_EQ(far, 40);
  EXPECT_GT(near, 0);
}

// The map fits warm-started from detection stop by map_warm_relative_tolerance; the cold ones
// (no detection to start from) keep the fit's own rule, whatever that parameter says.
TEST(SignalRecovery, OnlyWarmStartedMapFitsTakeTheLooserStoppingRule) {
  Rng rng(8);
  const World w = MakeWorld(rng, false);
  const SignalRecoveryResult r = RecoverSignals(w.input, SignalRecoveryParams{});
  SignalRecoveryParams loose, tight;
  loose.map_warm_relative_tolerance = 1e-2;
  tight.map_warm_relative_tolerance = 1e-8;
  auto map = [&](const SignalRecoveryParams& p, const std::vector<DetectionTask>& warm) {
    return FitFingerprintMap(r.recovered, w.input.region_of_location, w.input.aps, w.input.grid_m, w.input.region_of_grid,
                             p, warm);
  };
  EXPECT_EQ(map(loose, {}).mean_dbm, map(tight, {}).mean_dbm) << "cold fits ignore it";
  const FingerprintMap a = map(loose, r.detection), b = map(tight, r.detection);
  double largest = 0;
  for (std::size_t k = 0; k < a.mean_dbm.size(); ++k) {
    if (std::isfinite(a.mean_dbm[k])) largest = std::max(largest, std::abs(a.mean_dbm[k] - b.mean_dbm[k]));
  }
  EXPECT_GT(largest, 0) << "warm fits take it";
  EXPECT_LT(largest, 0.5) << "and stop near the same optimum";
  SignalRecoveryParams bad;
  bad.map_warm_relative_tolerance = 0;
  EXPECT_THROW(bad.Validate(), ConfigError);
}

// map_variance_single reaches the map: the same means, variances within a thousandth.
TEST(SignalRecovery, TheMapsSinglePrecisionVariancesAreDoublesToAThousandth) {
  Rng rng(8);
  const World w = MakeWorld(rng, false);
  const SignalRecoveryResult r = RecoverSignals(w.input, SignalRecoveryParams{});
  SignalRecoveryParams single, twice;
  twice.map_variance_single = false;
  auto map = [&](const SignalRecoveryParams& p) {
    return FitFingerprintMap(r.recovered, w.input.region_of_location, w.input.aps, w.input.grid_m, w.input.region_of_grid,
                             p, r.detection);
  };
  const FingerprintMap a = map(single), b = map(twice);
  EXPECT_EQ(a.mean_dbm, b.mean_dbm);
  double worst_share = 0;
  for (std::size_t k = 0; k < a.variance_db2.size(); ++k) {
    worst_share = std::max(worst_share, std::abs(a.variance_db2[k] - b.variance_db2[k]) / b.variance_db2[k]);
  }
  EXPECT_GT(worst_share, 0) << "the option reaches the map";
  EXPECT_LT(worst_share, 1e-3);
}

// A region with more readings than map_tile_readings computes its posterior in tiles, each from
// the readings within 3 length scales: the map is the whole posterior's to rounding.
TEST(SignalRecovery, ALargeRegionsTiledMapIsTheWholePosterior) {
  Rng rng(9);
  std::vector<Point2d> scans;
  for (int k = 0; k < 600; ++k) {
    for (int lane = 0; lane < 2; ++lane) scans.emplace_back(0.05 + 0.1 * k, 0.5 + lane);  // a 60 m corridor
  }
  FingerprintDatabase db(scans, 1);
  ApTable aps;
  AccessPoint ap;
  ap.name = "AP";
  ap.bssid[0] = Bssid(0x100);
  aps.Add(ap);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const Point2d& p = scans[i];
    const double clean = -40 - 20 * std::log10(std::max(1.0, (p - Point2d(30, 1)).norm())) + 3 * std::sin(p.x() / 2);
    db.Set(i, 0, Band::k2G4, std::round(clean + rng.Normal(0, 2)), Provenance::kMeasured);
  }
  std::vector<Point2d> grid;
  for (double x = 0.4; x < 60; x += 0.8) grid.emplace_back(x, 1.0);
  const std::vector<int> region_of_location(scans.size(), 0), region_of_grid(grid.size(), 0);
  SignalRecoveryParams whole, tiled;
  whole.map_tile_readings = 0;
  tiled.map_tile_readings = 200;
  const FingerprintMap a = FitFingerprintMap(db, region_of_location, aps, grid, region_of_grid, whole, {});
  const FingerprintMap b = FitFingerprintMap(db, region_of_location, aps, grid, region_of_grid, tiled, {});
  EXPECT_NE(a.mean_dbm, b.mean_dbm);  // the tiles were used
  for (std::size_t g = 0; g < grid.size(); ++g) {
    EXPECT_NEAR(a.mean(g, 0, Band::k2G4), b.mean(g, 0, Band::k2G4), 0.02) << g;
    EXPECT_NEAR(a.variance(g, 0, Band::k2G4), b.variance(g, 0, Band::k2G4), 0.01 * a.variance(g, 0, Band::k2G4)) << g;
  }
  tiled.map_tile_readings = 10;
  EXPECT_THROW(FitFingerprintMap(db, region_of_location, aps, grid, region_of_grid, tiled, {}), ConfigError);
}

// One region, 20 x 8 m at 0.1 m, split by a wall at x = 10 m with a 1 m door at y = 3.5-4.5 m;
// AP0 at (4, 4) is placed, AP1 at (16, 4) is not. Readings: log-distance path loss, 10 dB per
// wall crossed, 2 dB noise.
TEST(SignalRecovery, TheMultiWallMeanFollowsTheWallsOfAPlacedAp) {
  OccupancyGrid grid(200, 80, 0.1, {}, OccupancyGrid::kFree);
  for (int row = 0; row < 80; ++row) {
    if (row < 35 || row >= 45) grid.at({100, row}) = OccupancyGrid::kOccupied;
  }
  const auto walls = std::make_shared<const gp::WallCrossings>(grid);
  const std::array<Point2d, 2> at = {Point2d(4, 4), Point2d(16, 4)};
  auto clean = [&](const Point2d& p, int a) {
    return -38 - 22 * std::log10(std::max(1.0, (p - at[static_cast<std::size_t>(a)]).norm())) -
           10.0 * walls->Count(at[static_cast<std::size_t>(a)], p);
  };
  Rng rng(21);
  std::vector<Point2d> scans;
  for (int lane = 0; lane < 5; ++lane) {
    for (int k = 0; k < 40; ++k) scans.emplace_back(0.25 + k * 0.5, 0.8 + lane * 1.6);
  }
  SignalRecoveryInput input;
  input.survey = FingerprintDatabase(scans, 2);
  for (int a = 0; a < 2; ++a) {
    AccessPoint ap;
    ap.name = "AP" + std::to_string(a);
    ap.bssid[0] = Bssid(0x100 + static_cast<std::uint64_t>(a));
    if (a == 0) ap.position_m = at[0];
    input.aps.Add(ap);
  }
  for (std::size_t i = 0; i < scans.size(); ++i) {
    input.region_of_location.push_back(0);
    for (int a = 0; a < 2; ++a) {
      input.survey.Set(i, static_cast<std::size_t>(a), Band::k2G4, std::round(clean(scans[i], a) + rng.Normal(0, 2)),
                       Provenance::kMeasured);
    }
  }
  for (int gx = 0; gx < 25; ++gx) {
    for (int gy = 0; gy < 10; ++gy) {
      input.grid_m.emplace_back(0.4 + gx * 0.8, 0.4 + gy * 0.8);
      input.region_of_grid.push_back(0);
    }
  }
  SignalRecoveryParams constant, multi_wall;
  multi_wall.mean = gp::MeanFunction::kMultiWall;
  multi_wall.walls = walls;
  const SignalRecoveryResult c = RecoverSignals(input, constant);
  const SignalRecoveryResult m = RecoverSignals(input, multi_wall);
  auto rmse = [&](const FingerprintMap& map, int a) {
    double sum = 0;
    for (std::size_t g = 0; g < input.grid_m.size(); ++g) {
      sum += std::pow(map.mean(g, static_cast<std::size_t>(a), Band::k2G4) - clean(input.grid_m[g], a), 2);
    }
    return std::sqrt(sum / static_cast<double>(input.grid_m.size()));
  };
  // The placed AP's map keeps the 10 dB step at the wall; the constant mean blurs it.
  EXPECT_LT(rmse(m.map, 0), 0.25 * rmse(c.map, 0)) << rmse(m.map, 0) << " dB against " << rmse(c.map, 0);  // 0.29 / 2.37
  EXPECT_LT(rmse(m.map, 0), 0.8);
  // The AP without a position keeps the constant mean: the same map.
  for (std::size_t g = 0; g < input.grid_m.size(); ++g) {
    EXPECT_EQ(m.map.mean(g, 1, Band::k2G4), c.map.mean(g, 1, Band::k2G4)) << g;
  }
  // Without walls the multi-wall mean is the log-distance one.
  SignalRecoveryParams log_distance, no_walls = multi_wall;
  log_distance.mean = gp::MeanFunction::kLogDistance;
  no_walls.walls = nullptr;
  const FingerprintMap a = RecoverSignals(input, no_walls).map, b = RecoverSignals(input, log_distance).map;
  for (std::size_t g = 0; g < input.grid_m.size(); ++g) EXPECT_EQ(a.mean(g, 0, Band::k2G4), b.mean(g, 0, Band::k2G4)) << g;
  EXPECT_NE(a.mean(0, 0, Band::k2G4), m.map.mean(0, 0, Band::k2G4));
}

// Weak fills in range: a reading lost on both bands among readings of -50 to -70 dBm was a
// random loss, and weak_in_range takes its -100 dBm out (lost, no value). Where a wall cuts
// AP 0 off (every reading beyond x = 13 m unheard), the fills more than 3 m past the last heard
// reading stay weak: the GP there is an extrapolation.
TEST(SignalRecovery, WeakFillsAmongHeardReadingsLoseTheirWeakValue) {
  Rng rng(5);
  World w = MakeWorld(rng, false);
  for (std::size_t i = 0; i < w.clean.size(); ++i) {
    if (w.input.survey.locations_m()[i].x() <= 13) continue;
    for (const Band band : kBands) w.input.survey.Set(i, 0, band, std::numeric_limits<double>::quiet_NaN(), Provenance::kLost);
  }
  SignalRecoveryParams params;
  params.weak_in_range = true;
  const SignalRecoveryResult paper = RecoverSignals(w.input, SignalRecoveryParams{});
  const SignalRecoveryResult r = RecoverSignals(w.input, params);
  EXPECT_EQ(paper.weak_in_range, 0u);
  std::size_t amid = 0, amid_dropped = 0, cut_off = 0, dropped = 0;
  for (std::size_t i = 0; i < w.clean.size(); ++i) {
    const double x = w.input.survey.locations_m()[i].x();
    for (std::size_t a = 0; a < 2; ++a) {
      for (const Band band : kBands) {
        if (paper.recovered.provenance(i, a, band) != Provenance::kFilledWeak) {
          EXPECT_EQ(r.recovered.provenance(i, a, band), paper.recovered.provenance(i, a, band));
          continue;
        }
        EXPECT_EQ(paper.recovered.rssi_dbm(i, a, band), kLostSignalDbm);
        const bool lost = r.recovered.provenance(i, a, band) == Provenance::kLost;
        EXPECT_EQ(r.after_lost.provenance(i, a, band), r.recovered.provenance(i, a, band));
        if (lost) {
          EXPECT_TRUE(std::isnan(r.recovered.rssi_dbm(i, a, band)));
        } else {
          EXPECT_EQ(r.recovered.provenance(i, a, band), Provenance::kFilledWeak);
        }
        dropped += lost;
        if (a == 1 || x < 12) {
          ++amid;
          amid_dropped += lost;
        } else if (a == 0 && x >= 16) {
          ++cut_off;
          EXPECT_FALSE(lost) << "scan " << i << " at x = " << x;
        }
      }
    }
  }
  EXPECT_EQ(dropped, r.weak_in_range);
  ASSERT_GE(amid, 4u);
  EXPECT_GE(amid_dropped, amid - 1) << amid_dropped << " of " << amid;
  EXPECT_GT(cut_off, 50u);
  // The floor: the 1 % quantile of the heard readings, per band (the weakest of -65 dBm, some
  // pushed 10-25 dB down by the outliers).
  EXPECT_LT(r.heard_floor_dbm[0], -64);
  EXPECT_GT(r.heard_floor_dbm[0], -90);
  EXPECT_LT(r.heard_floor_dbm[1], r.heard_floor_dbm[0]);
  EXPECT_TRUE(std::isnan(paper.heard_floor_dbm[0]));
  // Nothing else changes: the flags are the paper's.
  for (std::size_t t = 0; t < r.detection.size(); ++t) {
    EXPECT_EQ(r.detection[t].detection.abnormal, paper.detection[t].detection.abnormal);
  }
}

TEST(SignalRecovery, AGridRegionWithoutScansGetsTheWeakValue) {
  Rng rng(4);
  World w = MakeWorld(rng, false);
  // A room whose grid the survey never reached, mapped by parallel tasks.
  w.input.grid_m.emplace_back(25, 4);
  w.input.region_of_grid.push_back(7);
  SignalRecoveryParams params;
  params.threads = 2;
  params.border_margin_m = 0;
  const SignalRecoveryResult r = RecoverSignals(w.input, params);
  const std::size_t g = w.input.grid_m.size() - 1;
  EXPECT_EQ(r.map.mean(g, 0, Band::k2G4), kLostSignalDbm);
  EXPECT_EQ(r.map.variance(g, 0, Band::k2G4), 25.0);
  EXPECT_EQ(r.detection.size(), 12u);  // 3 regions x 2 APs x 2 bands
}

TEST(SignalRecovery, BadInputIsNamed) {
  Rng rng(3);
  World w = MakeWorld(rng, false);
  w.input.region_of_location.pop_back();
  EXPECT_THROW(RecoverSignals(w.input, SignalRecoveryParams{}), InputError);
  w = MakeWorld(rng, false);
  SignalRecoveryParams bad;
  bad.threads = 0;
  EXPECT_THROW(RecoverSignals(w.input, bad), ConfigError);
}

}  // namespace
}  // namespace auf::recovery
