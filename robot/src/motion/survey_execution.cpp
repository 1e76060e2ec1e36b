#include "auf/robot/motion/survey_execution.hpp"

#include <cmath>
#include <string>

#include "auf/core/error.hpp"

namespace auf::robot {

void SurveyExecutionParams::Validate() const {
  scanner.Validate();
  energy.Validate();
  if (!(trajectory_log_period_s > 0)) {
    throw ConfigError("SurveyExecutionParams.trajectory_log_period_s = " + std::to_string(trajectory_log_period_s) +
                      ": must be > 0");
  }
}

ExecutedSurvey ExecuteSurvey(const Trajectory& trajectory, SurveyMethod method, const std::string& floor, int day,
                             const RadioWorld& world, const SurveyExecutionParams& params, Rng rng) {
  params.Validate();
  if (method == SurveyMethod::kUnspecified) throw ConfigError("ExecuteSurvey: the method must be stated");
  ExecutedSurvey out;
  Survey& survey = out.survey;
  survey.floor = floor;
  survey.day = day;
  survey.method = method;
  survey.duration_s = trajectory.duration_s();
  survey.energy = IntegrateEnergy(trajectory, params.energy);
  const double end = trajectory.duration_s();
  for (double t = 0; t < end; t += params.trajectory_log_period_s) survey.trajectory.push_back({t, trajectory.PoseAt(t)});
  survey.trajectory.push_back({end, trajectory.PoseAt(end)});
  Scanner scanner(world, params.scanner, rng.Fork("survey-scanner/" + floor + "/" + std::to_string(day)));
  const PoseAtTime pose_at = [&trajectory](double t) { return trajectory.PoseAt(t); };
  auto append = [&](std::vector<Scan> scans, std::size_t truth_from) {
    // Scanner numbers each call's scans from 0: make truth point into the whole survey.
    for (std::size_t k = truth_from; k < out.truth.size(); ++k) out.truth[k].scan += static_cast<int>(survey.scans.size());
    for (Scan& scan : scans) survey.scans.push_back(std::move(scan));
  };
  if (method == SurveyMethod::kWithoutSojourn) {
    const std::size_t from = out.truth.size();
    append(scanner.ScanAlong(0.0, end, pose_at, day, &out.truth), from);
  } else {
    for (const MotionPhase& phase : trajectory.phases()) {
      if (phase.kind != PhaseKind::kWait) continue;
      const std::size_t from = out.truth.size();
      append(scanner.ScanAlong(phase.t0_s, phase.t0_s + phase.duration_s, pose_at, day, &out.truth), from);
    }
  }
  return out;
}

}  // namespace auf::robot
