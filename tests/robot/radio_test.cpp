#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numeric>

#include "auf/core/error.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/robot/radio/radio_world.hpp"
#include "auf/robot/radio/scanner.hpp"
#include "auf/robot/world/ap_placement.hpp"

namespace auf::robot {
namespace {

// One 20 x 10 m room split by a drywall at x = 10 with a 1 m door at y in [4, 5], one AP.
FloorPlan TwoRooms() {
  FloorPlan plan;
  plan.name = "T";
  plan.width_m = 20;
  plan.height_m = 10;
  plan.walls = {WallSegment{Point2d(10, 0), Point2d(10, 4), 0.12, WallMaterial::kDrywall},
                WallSegment{Point2d(10, 5), Point2d(10, 10), 0.12, WallMaterial::kDrywall},
                WallSegment{Point2d(0, 10), Point2d(20, 10), 0.3, WallMaterial::kConcrete}};
  return plan;
}

ApTable OneAp(const Point2d& at) {
  ApTable aps;
  AccessPoint ap;
  ap.name = "AP1";
  ap.bssid[0] = Bssid(0x10);
  ap.bssid[1] = Bssid(0x20);
  ap.position_m = at;
  aps.Add(ap);
  return aps;
}

// Deterministic large-scale signal only: no shadowing, no multipath.
RadioParams NoShadowing() {
  RadioParams params;
  params.shadowing_sigma_db = 0.0;
  params.multipath_sigma_db = 0.0;
  return params;
}

TEST(RadioWorld, TgaxPathLossAndWallsByMaterialAndBand) {
  const FloorPlan plan = TwoRooms();
  Rng rng(1);
  const RadioWorld world(plan, OneAp(Point2d(5, 4.5)), NoShadowing(), rng);
  // 4 m away in the same room: d = hypot(4, 1.8) m, below the 10 m breakpoint.
  const double d = std::hypot(4.0, 1.8);
  EXPECT_NEAR(world.MeanRssiDbm(0, Band::k2G4, Point2d(9, 4.5)),
              17 + 3 - (40.05 + 20 * std::log10(2.437 / 2.4) + 20 * std::log10(d)), 1e-9);
  // Through the door: no wall; through the drywall: 3 dB at 2.4, 4 dB at 5 GHz.
  EXPECT_EQ(world.WallsCrossed(0, Point2d(15, 4.5)), 0);
  EXPECT_EQ(world.WallsCrossed(0, Point2d(15, 8.0)), 1);
  EXPECT_DOUBLE_EQ(world.WallLossDb(0, Band::k2G4, Point2d(15, 8.0)), 3.0);
  EXPECT_DOUBLE_EQ(world.WallLossDb(0, Band::k5G, Point2d(15, 8.0)), 4.0);
  // Beyond the breakpoint the slope is 35 dB/decade.
  const RadioWorld open(FloorPlan{}, OneAp(Point2d(0, 0)), NoShadowing(), rng);
  const double at20 = open.MeanRssiDbm(0, Band::k2G4, Point2d(std::sqrt(400 - 1.8 * 1.8), 0));
  const double at200 = open.MeanRssiDbm(0, Band::k2G4, Point2d(std::sqrt(40000 - 1.8 * 1.8), 0));
  EXPECT_NEAR(at20 - at200, 35.0, 1e-6);
}

TEST(RadioWorld, FiveGigahertzIsSevenToNineDbWeakerOnTheDefaultFloor) {
  const ScenarioParams scenario = DefaultScenario();
  FloorSpec spec = scenario.floors[0];
  spec.resolution_m = 0.2;
  Rng rng(3);
  const Floor floor = GenerateFloor(spec, 0, rng);
  const RadioWorld world(floor.plan, floor.aps, NoShadowing(), rng);
  double sum = 0;
  int n = 0;
  for (double x = 2; x < 70; x += 6) {
    for (double y = 2; y < 90; y += 6) {
      for (int ap = 0; ap < 4; ++ap) {
        const double v24 = world.MeanRssiDbm(ap, Band::k2G4, Point2d(x, y));
        if (v24 < -90) continue;  // beyond reception the comparison means nothing
        sum += v24 - world.MeanRssiDbm(ap, Band::k5G, Point2d(x, y));
        ++n;
      }
    }
  }
  ASSERT_GT(n, 100);
  EXPECT_GT(sum / n, 7.0);
  EXPECT_LT(sum / n, 9.5);
  std::cout << "mean 2.4 - 5 GHz difference over the floor: " << sum / n << " dB\n";
}

TEST(CorrelatedField, UnitVarianceAndExponentialCorrelation) {
  constexpr int kFields = 300;
  double var = 0, corr5 = 0, corr1 = 0;
  for (int f = 0; f < kFields; ++f) {
    Rng rng(100 + f);
    const CorrelatedField field(5.0, 256, rng);
    const Point2d p(rng.Uniform(0, 50), rng.Uniform(0, 50));
    const double a = field(p), b = field(p + Point2d(5, 0)), c = field(p + Point2d(0, 1));
    var += a * a;
    corr5 += a * b;
    corr1 += a * c;
  }
  EXPECT_NEAR(var / kFields, 1.0, 0.2);
  EXPECT_NEAR(corr5 / kFields, std::exp(-1.0), 0.15);
  EXPECT_NEAR(corr1 / kFields, std::exp(-0.2), 0.15);
}

TEST(RadioWorld, BandShadowingCorrelationAndDayShift) {
  const FloorPlan plan;  // open space
  RadioParams params;
  params.shadowing_sigma_db = 5.0;
  params.multipath_sigma_db = 0.0;  // the shadowing fields alone
  Rng rng(7);
  const RadioWorld world(plan, OneAp(Point2d(0, 0)), params, rng);
  const RadioWorld flat(plan, OneAp(Point2d(0, 0)), NoShadowing(), rng);
  std::vector<double> a, b;
  for (int i = 0; i < 400; ++i) {
    const Point2d p(3.0 + (i % 20) * 7.0, 3.0 + (i / 20) * 7.0);
    a.push_back(world.MeanRssiDbm(0, Band::k2G4, p) - flat.MeanRssiDbm(0, Band::k2G4, p));
    b.push_back(world.MeanRssiDbm(0, Band::k5G, p) - flat.MeanRssiDbm(0, Band::k5G, p));
  }
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / a.size(), mb = std::accumulate(b.begin(), b.end(), 0.0) / b.size();
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  EXPECT_NEAR(sab / std::sqrt(saa * sbb), 0.7, 0.12);
  EXPECT_NEAR(std::sqrt(saa / a.size()), 5.0, 1.2);
  EXPECT_DOUBLE_EQ(world.DayShiftDb(0, Band::k2G4, 0), 0.0);
  const double shift = world.DayShiftDb(0, Band::k2G4, 3);
  EXPECT_GE(std::abs(shift), 1.0 - 1.6);
  EXPECT_LE(std::abs(shift), 4.0 + 1.6);
  EXPECT_DOUBLE_EQ(world.DayShiftDb(0, Band::k2G4, 3), world.DayShiftDb(0, Band::k2G4, 4));  // same epoch
}

TEST(RadioWorld, MultipathDiffersBetweenBandsAndFadesWithinAMetre) {
  RadioParams params = NoShadowing();
  params.multipath_sigma_db = 2.5;
  Rng rng(9);
  const RadioWorld world(FloorPlan{}, OneAp(Point2d(0, 0)), params, rng);
  const RadioWorld flat(FloorPlan{}, OneAp(Point2d(0, 0)), NoShadowing(), rng);
  double same_place = 0, metre_apart = 0, bands = 0, var = 0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const Point2d p(5.0 + (i % 20) * 4.0, 5.0 + (i / 20) * 4.0);
    const double a = world.MeanRssiDbm(0, Band::k2G4, p) - flat.MeanRssiDbm(0, Band::k2G4, p);
    const double b = world.MeanRssiDbm(0, Band::k5G, p) - flat.MeanRssiDbm(0, Band::k5G, p);
    const Point2d q = p + Point2d(2.0, 0);
    const double c = world.MeanRssiDbm(0, Band::k2G4, q) - flat.MeanRssiDbm(0, Band::k2G4, q);
    var += a * a;
    bands += a * b;
    metre_apart += a * c;
    same_place += a * (world.MeanRssiDbm(0, Band::k2G4, p) - flat.MeanRssiDbm(0, Band::k2G4, p));
  }
  EXPECT_NEAR(std::sqrt(var / n), 2.5, 0.6);
  EXPECT_DOUBLE_EQ(same_place, var);              // static in space
  EXPECT_LT(std::abs(bands / var), 0.2);          // independent between bands
  EXPECT_LT(metre_apart / var, std::exp(-2.0) + 0.15);  // decorrelated 2 m away
}

TEST(RadioWorld, ApEventsApplyFromTheirDayOn) {
  Rng rng(21);
  RadioWorld world(FloorPlan{}, OneAp(Point2d(0, 0)), NoShadowing(), rng);
  const Point2d p(10, 0);
  const double before = world.MeanRssiDbm(0, Band::k2G4, p, 3);
  const double day_before_event = world.MeanRssiDbm(0, Band::k2G4, p, 2);
  ApEvent power;
  power.ap = 0;
  power.from_day = 3;
  power.kind = ApEvent::Kind::kPowerChange;
  power.power_change_db = -4.0;
  world.AddEvents({power});
  EXPECT_DOUBLE_EQ(world.MeanRssiDbm(0, Band::k2G4, p, 2), day_before_event);  // not before its day
  EXPECT_DOUBLE_EQ(world.MeanRssiDbm(0, Band::k2G4, p, 3), before - 4.0);
  ApEvent moved;
  moved.ap = 0;
  moved.from_day = 6;
  moved.kind = ApEvent::Kind::kMoved;
  moved.new_position_m = Point2d(9, 0);
  ApEvent off;
  off.ap = 0;
  off.from_day = 9;
  world.AddEvents({off, moved});
  EXPECT_EQ(world.PositionOn(0, 5), Point2d(0, 0));
  EXPECT_EQ(world.PositionOn(0, 6), Point2d(9, 0));
  EXPECT_GT(world.MeanRssiDbm(0, Band::k2G4, p, 6), world.MeanRssiDbm(0, Band::k2G4, p, 5) + 10.0);
  EXPECT_TRUE(std::isinf(world.MeanRssiDbm(0, Band::k2G4, p, 9)));
  ASSERT_EQ(world.events().size(), 3u);
  EXPECT_EQ(world.events().back().kind, ApEvent::Kind::kSwitchedOff);  // ordered by day
  // A switched-off AP is never heard.
  Scanner scanner(world, ScannerParams{}, Rng(2));
  for (const Scan& scan : scanner.ScanAlong(0, 30, [&](double) { return Pose2d{p, 0.0}; }, 9, nullptr)) {
    for (const Reading& r : scan.readings) EXPECT_FALSE(r.rssi_dbm.has_value());
  }
  ApEvent unknown;
  unknown.ap = 5;
  EXPECT_THROW(world.AddEvents({unknown}), ConfigError);
}

TEST(RadioWorld, RandomApEventsComeFromTheSeed) {
  RadioParams params = NoShadowing();
  params.ap_event_probability = 0.3;
  Rng a(5), b(5);
  const RadioWorld wa(FloorPlan{}, OneAp(Point2d(0, 0)), params, a), wb(FloorPlan{}, OneAp(Point2d(0, 0)), params, b);
  ASSERT_EQ(wa.events().size(), wb.events().size());
  EXPECT_GT(wa.events().size(), 1u);  // 20 epochs at 0.3
  for (std::size_t i = 0; i < wa.events().size(); ++i) {
    EXPECT_EQ(wa.events()[i].from_day, wb.events()[i].from_day);
    EXPECT_EQ(wa.events()[i].from_day % 3, 0);
  }
  Rng c(5);
  EXPECT_TRUE(RadioWorld(FloorPlan{}, OneAp(Point2d(0, 0)), NoShadowing(), c).events().empty());  // default: none
}

TEST(RadioWorld, RejectsBadParamsAndApsWithoutPosition) {
  RadioParams bad;
  bad.band[1].random_loss_probability = 1.5;
  Rng rng(1);
  EXPECT_THROW(RadioWorld(FloorPlan{}, OneAp(Point2d(0, 0)), bad, rng), ConfigError);
  ApTable aps;
  AccessPoint nowhere;
  nowhere.name = "X";
  nowhere.bssid[0] = Bssid(1);
  aps.Add(nowhere);
  EXPECT_THROW(RadioWorld(FloorPlan{}, aps, RadioParams{}, rng), ConfigError);
}

TEST(Scanner, ScansSampleAlongTheTrajectoryAndLogTheCompletionPose) {
  const FloorPlan plan;
  Rng rng(11);
  const RadioWorld world(plan, OneAp(Point2d(0, 0)), RadioParams{}, rng);
  Scanner scanner(world, ScannerParams{}, Rng(5));
  const PoseAtTime walk = [](double t) { return Pose2d{Point2d(0.5 * t, 2.0), 0.0}; };
  std::vector<ReadingTruth> truth;
  const std::vector<Scan> scans = scanner.ScanAlong(0.0, 30.0, walk, 0, &truth);
  ASSERT_EQ(scans.size(), 10u);  // starts at 0, 3, ..., 27 s
  EXPECT_EQ(truth.size(), 20u);
  for (std::size_t s = 0; s < scans.size(); ++s) {
    EXPECT_GE(scans[s].t_s, 3.0 * s + 1.0);
    EXPECT_LE(scans[s].t_s, 3.0 * s + 2.5);
    EXPECT_DOUBLE_EQ(scans[s].pose_in_map.position_m.x(), 0.5 * scans[s].t_s);
    ASSERT_EQ(scans[s].readings.size(), 2u);
    // The 2.4 GHz channel is swept before the 5 GHz one: earlier, so further behind.
    EXPECT_LT(truth[2 * s].position_m.x(), truth[2 * s + 1].position_m.x());
    EXPECT_LT(truth[2 * s + 1].position_m.x(), scans[s].pose_in_map.position_m.x());
    for (const Reading& r : scans[s].readings) {
      if (r.rssi_dbm) {
        EXPECT_EQ(*r.rssi_dbm, std::round(*r.rssi_dbm));
      }
    }
  }
}

TEST(Scanner, LossAbnormalAndStaleSharesFollowTheParameters) {
  const FloorPlan plan;
  Rng rng(13);
  const RadioWorld world(plan, OneAp(Point2d(0, 0)), RadioParams{}, rng);
  Scanner scanner(world, ScannerParams{}, Rng(17));
  const PoseAtTime still = [](double) { return Pose2d{Point2d(6, 0), 0.0}; };  // strong signal
  std::vector<ReadingTruth> truth;
  scanner.ScanAlong(0.0, 3.0 * 6000, still, 0, &truth);
  std::array<int, 2> drops = {0, 0}, readings = {0, 0};
  int abnormal = 0, stale = 0;
  for (const ReadingTruth& t : truth) {
    const int b = BandIndex(t.band);
    ++readings[b];
    drops[b] += t.loss == LossCause::kRandomDrop ? 1 : 0;
    abnormal += t.abnormal_offset_db != 0.0 ? 1 : 0;
    stale += t.stale ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(drops[0]) / readings[0], RadioParams{}.band[0].random_loss_probability, 0.02);
  EXPECT_NEAR(static_cast<double>(drops[1]) / readings[1], RadioParams{}.band[1].random_loss_probability, 0.015);
  EXPECT_NEAR(static_cast<double>(abnormal) / truth.size(), 0.03, 0.012);
  EXPECT_NEAR(static_cast<double>(stale) / truth.size(), 0.05 * 0.85, 0.015);
  // Far away, readings fall below sensitivity.
  const PoseAtTime far = [](double) { return Pose2d{Point2d(3000, 0), 0.0}; };
  std::vector<ReadingTruth> far_truth;
  for (const Scan& s : scanner.ScanAlong(0.0, 60.0, far, 0, &far_truth)) {
    for (const Reading& r : s.readings) EXPECT_FALSE(r.rssi_dbm.has_value());
  }
  for (const ReadingTruth& t : far_truth) EXPECT_EQ(t.loss, LossCause::kBelowSensitivity);
}

TEST(Scanner, SameSeedSameScans) {
  const FloorPlan plan;
  Rng a(19), b(19);
  const RadioWorld wa(plan, OneAp(Point2d(0, 0)), RadioParams{}, a), wb(plan, OneAp(Point2d(0, 0)), RadioParams{}, b);
  Scanner sa(wa, ScannerParams{}, Rng(3)), sb(wb, ScannerParams{}, Rng(3));
  const PoseAtTime walk = [](double t) { return Pose2d{Point2d(0.5 * t, 2.0), 0.0}; };
  EXPECT_EQ(sa.ScanAlong(0, 60, walk, 3, nullptr), sb.ScanAlong(0, 60, walk, 3, nullptr));
}

}  // namespace
}  // namespace auf::robot
