#include <gtest/gtest.h>

#include <cmath>

#include "auf/core/error.hpp"
#include "auf/core/io/radio_study_json.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/robot/radio/studies.hpp"
#include "auf/robot/world/ap_placement.hpp"

namespace auf::robot {
namespace {

// A small building keeps the studies quick; shorter observations than the paper's.
struct SmallWorld {
  Floor corridors, square;
  RadioStudyParams params;
  SmallWorld() {
    FloorSpec a;
    a.name = "A";
    a.layout = FloorLayout::kCorridors;
    a.width_m = 50;
    a.height_m = 60;
    a.resolution_m = 0.2;
    a.access_points = 6;
    FloorSpec b = a;
    b.name = "B";
    b.layout = FloorLayout::kSquare;
    Rng rng(4);
    corridors = GenerateFloor(a, 0, rng);
    square = GenerateFloor(b, 1, rng);
    params.fixed_duration_s = 600;
    params.corridor_length_m = 40;
    params.corridor_points = 41;
    params.floor_survey_step_m = 3.0;
    params.heatmap_step_m = 2.0;
  }
};

TEST(RadioStudies, ProduceEverySeriesWithPlausibleStatistics) {
  const SmallWorld world;
  Rng rng(8);
  const RadioStudyResults r = RunRadioStudies(world.corridors, world.square, RadioParams{}, ScannerParams{}, world.params, rng);
  ASSERT_EQ(r.fixed.size(), 2u);
  for (const FixedLocationResult& f : r.fixed) {
    ASSERT_EQ(f.loss_ratio_24.size(), 6u);
    for (double ratio : f.loss_ratio_24) {
      EXPECT_GE(ratio, 0.0);
      EXPECT_LE(ratio, 1.0);
    }
  }
  EXPECT_EQ(r.corridor.distance_m.size(), 41u);
  EXPECT_DOUBLE_EQ(r.corridor.distance_m.back(), 40.0);  // the 44 m corridors hold the whole path
  EXPECT_GT(r.corridor.correlation, 0.6);
  EXPECT_LT(r.corridor.correlation, 1.0);
  EXPECT_EQ(r.corridor.later_day, 3);
  EXPECT_TRUE(std::isfinite(r.corridor.day_shift_residual_db));
  ASSERT_EQ(r.band_difference.size(), 2u);
  EXPECT_GT(r.band_difference[0].differences_db.size(), 50u);
  EXPECT_GT(r.band_difference[0].mean_db, 3.0);  // 2.4 GHz is the stronger band
  EXPECT_EQ(r.heatmap.sojourn_9s.size(), r.heatmap.grid.size());
  // Moving, a 1.6 m cell of this small world's heat map holds few 2.4 GHz readings (a quarter are
  // lost, as in the authors' data): 0.32 here, 0.77 on the default scenario's 6F.
  EXPECT_GT(r.heatmap.sojourn_vs_moving_r, 0.25) << r.heatmap.sojourn_vs_moving_r;
  EXPECT_GT(r.loss_ratio_strong_24, r.loss_ratio_strong_5);  // 2.4 GHz loses more, as on the robot
  EXPECT_GT(r.both_lost_weak_share, 0.5);
  EXPECT_GT(r.readings, 10000u);
  EXPECT_GT(r.floor_survey.pairs, 100u);
  EXPECT_GT(r.floor_survey.pooled_r, 0.5);
  EXPECT_GT(r.floor_survey.mean_difference_db, 3.0);
  EXPECT_TRUE(r.real.empty());
}

TEST(RadioStudies, DeterministicAndRoundTripThroughJson) {
  const SmallWorld world;
  Rng a(8), b(8);
  const RadioStudyResults ra = RunRadioStudies(world.corridors, world.square, RadioParams{}, ScannerParams{}, world.params, a);
  const RadioStudyResults rb = RunRadioStudies(world.corridors, world.square, RadioParams{}, ScannerParams{}, world.params, b);
  EXPECT_EQ(RadioStudiesToJson(ra).dump(), RadioStudiesToJson(rb).dump());
  const RadioStudyResults back = RadioStudiesFromJson(RadioStudiesToJson(ra), "radio.json");
  EXPECT_EQ(RadioStudiesToJson(back).dump(), RadioStudiesToJson(ra).dump());
  EXPECT_THROW(RadioStudiesFromJson(nlohmann::json::object(), "radio.json"), InputError);
  RadioStudyParams bad = world.params;
  bad.corridor_points = 2;
  Rng c(1);
  EXPECT_THROW(RunRadioStudies(world.corridors, world.square, RadioParams{}, ScannerParams{}, bad, c), ConfigError);
}

TEST(Statistics, PearsonAndNormalFit) {
  EXPECT_NEAR(PearsonR({1, 2, 3, 4}, {2, 4, 6, 8}), 1.0, 1e-12);
  EXPECT_NEAR(PearsonR({1, 2, 3, 4}, {8, 6, 4, 2}), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(PearsonR({1, 2}, {1, 2})));
  EXPECT_NEAR(PearsonR({1, NAN, 3, 4, 5}, {1, 100, 3, 4, 5}), 1.0, 1e-12);  // NaN pairs skipped
  Rng rng(2);
  std::vector<double> normal, uniform;
  for (int i = 0; i < 2000; ++i) {
    normal.push_back(rng.Normal(7, 4));
    uniform.push_back(rng.Uniform(-10, 25));
  }
  EXPECT_GT(NormalFitR2(normal, 2.0), 0.95);
  EXPECT_LT(NormalFitR2(uniform, 2.0), 0.6);
  EXPECT_TRUE(std::isnan(NormalFitR2({1, 2, 3})));
}

}  // namespace
}  // namespace auf::robot
