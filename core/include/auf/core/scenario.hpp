#pragma once
/// \file
/// Scenario parameters: which floors to build or load and the seed every random draw derives
/// from. Loaded from YAML by LoadScenarioYaml (core/io/scenario_yaml.hpp); the default scenario
/// is embedded in the program (DefaultScenarioYaml) and goes through the same loader.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace auf {

/// How a floor's structure is obtained.
enum class FloorLayout {
  kCorridors,  ///< Generated: long corridors lined with offices (the paper's 3F).
  kSquare,     ///< Generated: offices plus a large open square (the paper's 6F).
  kMap,        ///< Loaded from a ROS map YAML given in `map_file`.
};
std::string_view FloorLayoutName(FloorLayout layout);
std::optional<FloorLayout> ParseFloorLayout(std::string_view name);

struct FloorSpec {
  std::string name;                          ///< Unique floor name, e.g. "3F". Required.
  FloorLayout layout = FloorLayout::kCorridors;  ///< Default corridors.
  double width_m = 70.0;        ///< Building extent along x for generated floors. Range [20, 300].
  double height_m = 90.0;       ///< Building extent along y for generated floors. Range [20, 300].
  double resolution_m = 0.05;   ///< Map cell size for generated floors. Range [0.01, 0.5].
  int access_points = 16;       ///< Dual-band APs to install on a generated floor. Range [1, 200].
  std::string map_file;         ///< ROS map YAML; required with layout `map`, else empty.
  std::string ap_table_file;    ///< Optional AP table CSV replacing generated placement.
};

struct ScenarioParams {
  std::string name = "department";  ///< Free text naming the scenario in reports.
  std::uint64_t seed = 1;           ///< Root seed of every random draw. Any 64-bit value.
  std::vector<FloorSpec> floors;    ///< At least one; names unique.

  /// \throws ConfigError naming the field and the rule. `source` names the file in messages.
  void Validate(const std::string& source = "scenario") const;
};

/// The YAML text of the embedded default scenario: a 70 x 90 m department building with floors
/// 3F (corridors and offices) and 6F (offices around a large open square).
std::string_view DefaultScenarioYaml();

}  // namespace auf
