#pragma once
/// \file
/// JSON form of the radio study results (studies/radio.json in a run folder).

#include <nlohmann/json.hpp>
#include <string>

#include "auf/core/types/radio_study.hpp"

namespace auf {

nlohmann::json RadioStudiesToJson(const RadioStudyResults& results);
/// \throws InputError naming `label` on a malformed document.
RadioStudyResults RadioStudiesFromJson(const nlohmann::json& json, const std::string& label);

}  // namespace auf
