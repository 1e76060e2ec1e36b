#pragma once
/// \file
/// JSON form of a survey plan (floors/NAME_plan.json in a run folder).

#include <nlohmann/json.hpp>
#include <string>

#include "auf/core/types/coverage_path.hpp"

namespace auf {

nlohmann::json CoveragePathToJson(const CoveragePath& path);
/// \throws InputError naming `label` on a malformed document.
CoveragePath CoveragePathFromJson(const nlohmann::json& json, const std::string& label);

}  // namespace auf
