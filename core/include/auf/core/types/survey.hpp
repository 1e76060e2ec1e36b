#pragma once
/// \file
/// A survey: one drive (or walk) over a floor on one day, with its trajectory, scans, duration
/// and energy per component.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "auf/core/types/geometry.hpp"
#include "auf/core/types/scan.hpp"

namespace auf {

enum class SurveyMethod : std::uint8_t {
  kWithoutSojourn = 0,  ///< AuF: drive the path continuously, scanning on the move.
  kWithSojourn = 1,     ///< Baseline: stop at every grid point (10 s in the paper).
  kResurvey = 2,        ///< Drive to a list of points and sojourn there (abnormal recovery).
  kUnspecified = 3,     ///< Imported log whose method the user did not state.
};
std::string_view SurveyMethodName(SurveyMethod method);  ///< "without-sojourn", ...
std::optional<SurveyMethod> ParseSurveyMethod(std::string_view name);

/// Energy spent per component, watt-hours.
struct EnergyBreakdown {
  double robot_wh = 0.0;   ///< Drive train and base electronics.
  double laser_wh = 0.0;   ///< Laser range finder.
  double laptop_wh = 0.0;  ///< On-board computer.
  double total_wh() const { return robot_wh + laser_wh + laptop_wh; }
  bool operator==(const EnergyBreakdown&) const = default;
};

struct Survey {
  std::string floor;                   ///< Floor name, e.g. "3F".
  int day = 0;                         ///< Survey day (0 = first survey).
  SurveyMethod method = SurveyMethod::kUnspecified;
  std::vector<TimedPose> trajectory;   ///< Driven trajectory, time-ordered; may be empty.
  std::vector<Scan> scans;             ///< Time-ordered.
  double duration_s = 0.0;             ///< Wall-clock duration of the survey.
  std::optional<EnergyBreakdown> energy;  ///< Known for simulated robot surveys.
  bool operator==(const Survey&) const = default;
};

}  // namespace auf
