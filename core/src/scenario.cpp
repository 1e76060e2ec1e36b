#include "auf/core/scenario.hpp"

#include <cmath>
#include <set>

#include "auf/core/error.hpp"

namespace auf {

std::string_view FloorLayoutName(FloorLayout layout) {
  switch (layout) {
    case FloorLayout::kCorridors:
      return "corridors";
    case FloorLayout::kSquare:
      return "square";
    case FloorLayout::kMap:
      return "map";
  }
  return "unknown";
}

std::optional<FloorLayout> ParseFloorLayout(std::string_view name) {
  for (FloorLayout layout : {FloorLayout::kCorridors, FloorLayout::kSquare, FloorLayout::kMap}) {
    if (FloorLayoutName(layout) == name) return layout;
  }
  return std::nullopt;
}

namespace {
void Require(bool ok, const std::string& source, const std::string& field, double value,
             const char* rule) {
  if (!ok) {
    throw ConfigError(source + ": " + field + " = " + std::to_string(value) + ": " + rule);
  }
}
}  // namespace

void ScenarioParams::Validate(const std::string& source) const {
  if (floors.empty()) throw ConfigError(source + ": floors: at least one floor is required");
  std::set<std::string> names;
  for (std::size_t i = 0; i < floors.size(); ++i) {
    const FloorSpec& f = floors[i];
    const std::string at = "floors[" + std::to_string(i) + "]";
    if (f.name.empty()) throw ConfigError(source + ": " + at + ".name: is required");
    if (f.name.find_first_of("/\\. \t\"'<>&") != std::string::npos) {
      throw ConfigError(source + ": " + at + ".name = '" + f.name +
                        "': use letters, digits, '-' and '_' only");
    }
    if (!names.insert(f.name).second) {
      throw ConfigError(source + ": " + at + ".name = '" + f.name + "': used by another floor");
    }
    if (f.layout == FloorLayout::kMap) {
      if (f.map_file.empty()) {
        throw ConfigError(source + ": " + at + ".map_file: is required with layout 'map'");
      }
    } else {
      if (!f.map_file.empty()) {
        throw ConfigError(source + ": " + at +
                          ".map_file: only allowed with layout 'map' (a generated floor has none)");
      }
      Require(f.width_m >= 20.0 && f.width_m <= 300.0, source, at + ".width_m", f.width_m,
              "must be in [20, 300]");
      Require(f.height_m >= 20.0 && f.height_m <= 300.0, source, at + ".height_m", f.height_m,
              "must be in [20, 300]");
      Require(f.resolution_m >= 0.01 && f.resolution_m <= 0.5, source, at + ".resolution_m",
              f.resolution_m, "must be in [0.01, 0.5]");
      Require(f.access_points >= 1 && f.access_points <= 200, source, at + ".access_points",
              f.access_points, "must be in [1, 200]");
    }
  }
}

std::string_view DefaultScenarioYaml() {
  return R"(# auf default scenario: a department building like the AuF paper's.
# Every value here can be overridden in a scenario file passed to `auf run`.
name: department
seed: 1
floors:
  - name: 3F              # long corridors lined with offices, as the paper's 3rd floor
    layout: corridors
    width_m: 70
    height_m: 90
    resolution_m: 0.05
    access_points: 16
  - name: 6F              # offices around a large open square, as the paper's 6th floor
    layout: square
    width_m: 70
    height_m: 90
    resolution_m: 0.05
    access_points: 14
)";
}

}  // namespace auf
