#pragma once
/// \file
/// Flat metrics with dotted keys (e.g. `survey.3F.auf.time_min`), written sorted to
/// metrics.json. Measured computation times live under `compute.*`: they are the only keys that
/// may differ between two runs of the same scenario and seed.

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace auf {

class Metrics {
 public:
  /// Sets a metric. \pre key matches [a-z0-9_]+(\.[A-Za-z0-9_]+)*; value finite.
  /// \throws ConfigError on a bad key or a non-finite value.
  void Set(std::string_view key, double value);
  std::optional<double> Get(std::string_view key) const;
  const std::map<std::string, double, std::less<>>& values() const { return values_; }
  /// Sorted JSON object, 2-space indented, newline-terminated; the same values give the same bytes.
  std::string ToJson() const;
  /// Parses what ToJson wrote. \throws InputError naming `label`.
  static Metrics FromJson(const std::string& text, const std::string& label);
  /// True for keys under `compute.`.
  static bool IsComputeKey(std::string_view key) { return key.rfind("compute.", 0) == 0; }

 private:
  std::map<std::string, double, std::less<>> values_;
};

}  // namespace auf
