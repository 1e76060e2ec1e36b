#pragma once
/// \file
/// Scenario YAML. A key overrides the default, a missing key keeps it, an unknown key is an
/// InputError naming the file and its line. Relative file paths in a scenario are resolved
/// against the scenario file's folder.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "auf/core/scenario.hpp"

namespace auf {

/// Loads and validates a scenario file. \throws IoError, InputError.
ScenarioParams LoadScenarioYaml(const std::filesystem::path& path);
/// Parses scenario YAML text. `label` names the source in messages; relative paths are resolved
/// against `base_dir`. \throws InputError.
ScenarioParams ParseScenarioYaml(const std::string& text, const std::string& label,
                                 const std::filesystem::path& base_dir = {});
/// The embedded default scenario, parsed.
ScenarioParams DefaultScenario();
/// Writes the effective parameters as YAML that ParseScenarioYaml reads back to equal values.
std::string ScenarioToYaml(const ScenarioParams& params);
/// The effective parameters as JSON (for manifest.json).
nlohmann::json ScenarioToJson(const ScenarioParams& params);

}  // namespace auf
