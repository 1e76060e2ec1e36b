#pragma once
/// \file
/// A survey executed in the simulated world: the robot drives a trajectory while the phone scans.
/// Without sojourn the phone scans all along (every scan_period_s); with sojourn or on a resurvey
/// it scans while the robot stands at each stop. Each scan is taken at its true times and places
/// (every radio at its own moment of the channel sweep, so the robot's motion during a scan is in
/// the data) and logged with the pose at its completion, as a real robot logs it.

#include <string>
#include <vector>

#include "auf/core/rng.hpp"
#include "auf/core/types/reading_truth.hpp"
#include "auf/core/types/survey.hpp"
#include "auf/robot/motion/motion.hpp"
#include "auf/robot/radio/radio_world.hpp"
#include "auf/robot/radio/scanner.hpp"

namespace auf::robot {

struct SurveyExecutionParams {
  ScannerParams scanner;
  EnergyParams energy;
  double trajectory_log_period_s = 1.0;  ///< Poses logged along the trajectory.
  void Validate() const;
};

struct ExecutedSurvey {
  Survey survey;                      ///< Trajectory, scans, duration and energy.
  std::vector<ReadingTruth> truth;    ///< Ground truth of every reading (`scan` indexes survey.scans).
};

/// Runs a survey on `day`. \throws ConfigError on bad params or a method that is not a survey.
ExecutedSurvey ExecuteSurvey(const Trajectory& trajectory, SurveyMethod method, const std::string& floor, int day,
                             const RadioWorld& world, const SurveyExecutionParams& params, Rng rng);

}  // namespace auf::robot
