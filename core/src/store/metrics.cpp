#include "auf/core/store/metrics.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "auf/core/error.hpp"

namespace auf {

namespace {
// [a-z0-9_]+(\.[A-Za-z0-9_-]+)*: a lower-case first word, then dotted words (floor names such as
// "3F" keep their case).
bool ValidKey(std::string_view key) {
  bool first_word = true;
  std::size_t word_length = 0;
  for (char c : key) {
    if (c == '.') {
      if (word_length == 0) return false;
      first_word = false;
      word_length = 0;
      continue;
    }
    const bool lower_or_digit = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    const bool allowed = lower_or_digit || (!first_word && ((c >= 'A' && c <= 'Z') || c == '-'));
    if (!allowed) return false;
    ++word_length;
  }
  return word_length > 0;
}
}  // namespace

void Metrics::Set(std::string_view key, double value) {
  if (!ValidKey(key)) {
    throw ConfigError("metric key '" + std::string(key) +
                      "': must be dotted lower-case words, e.g. survey.3F.auf.time_min");
  }
  if (!std::isfinite(value)) {
    throw ConfigError("metric '" + std::string(key) + "' = " + std::to_string(value) +
                      ": must be finite");
  }
  values_[std::string(key)] = value;
}

std::optional<double> Metrics::Get(std::string_view key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? std::nullopt : std::optional<double>(it->second);
}

std::string Metrics::ToJson() const {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (const auto& [key, value] : values_) json[key] = value;
  return json.dump(2) + "\n";
}

Metrics Metrics::FromJson(const std::string& text, const std::string& label) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(label, 0, "", std::string("invalid JSON: ") + e.what());
  }
  if (!json.is_object()) throw InputError(label, 0, "", "must be a JSON object of metrics");
  Metrics metrics;
  for (const auto& [key, value] : json.items()) {
    if (!value.is_number()) throw InputError(label, 0, key, "must be a number");
    try {
      metrics.Set(key, value.get<double>());
    } catch (const ConfigError& e) {
      throw InputError(label, 0, key, e.what());
    }
  }
  return metrics;
}

}  // namespace auf
