#include <gtest/gtest.h>

#include "auf/core/error.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "support/test_support.hpp"

namespace auf {
namespace {

using test::ThrowsInputError;

bool SameScenario(const ScenarioParams& a, const ScenarioParams& b) {
  if (a.name != b.name || a.seed != b.seed || a.floors.size() != b.floors.size()) return false;
  for (std::size_t i = 0; i < a.floors.size(); ++i) {
    const FloorSpec &x = a.floors[i], &y = b.floors[i];
    if (x.name != y.name || x.layout != y.layout || x.width_m != y.width_m ||
        x.height_m != y.height_m || x.resolution_m != y.resolution_m ||
        x.access_points != y.access_points || x.map_file != y.map_file ||
        x.ap_table_file != y.ap_table_file) {
      return false;
    }
  }
  return true;
}

TEST(ScenarioYaml, DefaultScenarioIsTheDepartmentBuilding) {
  const ScenarioParams params = DefaultScenario();
  ASSERT_EQ(params.floors.size(), 2u);
  EXPECT_EQ(params.floors[0].name, "3F");
  EXPECT_EQ(params.floors[0].layout, FloorLayout::kCorridors);
  EXPECT_EQ(params.floors[1].name, "6F");
  EXPECT_EQ(params.floors[1].layout, FloorLayout::kSquare);
  for (const FloorSpec& f : params.floors) {
    EXPECT_EQ(f.width_m, 70.0);
    EXPECT_EQ(f.height_m, 90.0);
    EXPECT_GE(f.access_points, 10);
    EXPECT_LE(f.access_points, 20);
  }
}

TEST(ScenarioYaml, MissingKeysKeepDefaultsAndEmittedYamlRoundTrips) {
  const ScenarioParams params =
      ParseScenarioYaml("floors:\n  - name: A\n  - name: B\n    layout: square\n    width_m: 40\n",
                        "s.yaml");
  EXPECT_EQ(params.seed, 1u);
  EXPECT_EQ(params.floors[0].width_m, 70.0);
  EXPECT_EQ(params.floors[1].width_m, 40.0);
  EXPECT_TRUE(SameScenario(ParseScenarioYaml(ScenarioToYaml(params), "again.yaml"), params));
  const ScenarioParams def = DefaultScenario();
  EXPECT_TRUE(SameScenario(ParseScenarioYaml(ScenarioToYaml(def), "again.yaml"), def));
  EXPECT_EQ(ScenarioToJson(def)["floors"][1]["layout"], "square");
}

TEST(ScenarioYaml, RelativePathsResolveAgainstTheScenarioFolder) {
  const ScenarioParams params = ParseScenarioYaml(
      "floors:\n  - name: L\n    layout: map\n    map_file: maps/l.yaml\n    ap_table_file: aps.csv\n",
      "s.yaml", "/data/site");
  EXPECT_EQ(params.floors[0].map_file, "/data/site/maps/l.yaml");
  EXPECT_EQ(params.floors[0].ap_table_file, "/data/site/aps.csv");
}

TEST(ScenarioYamlBadInput, EveryProblemNamesItsLine) {
  struct Case {
    std::string yaml;
    int line;
    const char* field;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {"", 0, "", "file is empty"},
      {"name: x\nsed: 3\nfloors: []\n", 2, "sed", "unknown key"},
      {"floors:\n  - name: A\n    widht_m: 30\n", 3, "floors[0].widht_m", "unknown key"},
      {"floors:\n  - name: A\n    width_m: wide\n", 3, "floors[0].width_m", "must be a number"},
      {"floors:\n  - name: A\n    access_points: 2.5\n", 3, "floors[0].access_points", "integer"},
      {"seed: -4\nfloors:\n  - name: A\n", 1, "seed", "non-negative"},
      {"floors:\n  - name: A\n    layout: tower\n", 3, "floors[0].layout", "corridors, square or map"},
      {"floors:\n  - name: A\n  - name: B\n    width_m: 5\n", 3, "", "[20, 300]"},
      {"floors:\n  - name: A\n  - name: A\n", 3, "", "used by another floor"},
      {"floors:\n  - layout: square\n", 2, "floors[0].name", "is required"},
      {"floors:\n  - name: A\n    layout: map\n", 2, "", "map_file: is required"},
      {"floors:\n  - name: A\n    map_file: x.yaml\n", 2, "", "only allowed with layout 'map'"},
      {"name: x\n", 1, "floors", "is required"},
      {"floors: {a: 1}\n", 1, "floors", "must be a list"},
      {"floors: []\n", 1, "", "at least one floor"},
      {"floors:\n  - name: A/B\n", 2, "", "letters, digits"},
      {"floors:\n  - name: A\n    resolution_m: .nan\n", 3, "floors[0].resolution_m", "finite"},
      {"floors: [\n", -1, "", "YAML syntax error"},
  };
  for (const Case& c : cases) {
    EXPECT_TRUE(ThrowsInputError([&] { ParseScenarioYaml(c.yaml, "s.yaml"); }, c.line, c.field,
                                 {"s.yaml", c.fragment}))
        << c.yaml;
  }
}

TEST(ScenarioYamlBadInput, MissingFileIsIoError) {
  EXPECT_THROW(LoadScenarioYaml("/nonexistent/scenario.yaml"), IoError);
}

}  // namespace
}  // namespace auf
