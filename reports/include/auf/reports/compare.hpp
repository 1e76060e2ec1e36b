#pragma once
/// \file
/// Comparison of survey runs on one self-contained page: the same figures side by side (on the
/// reports' shared colour scales), metric tables with absolute and relative deltas against the
/// first run and a "changed only" view, and localization error CDFs of all runs overlaid.

#include <string>
#include <vector>

#include "auf/core/store/run_store.hpp"

namespace auf::reports {

struct ComparedRun {
  std::string label;     ///< Column title (the folder name, made unique).
  const RunFolder* run;  ///< Open run folder.
};

struct Comparison {
  std::string html;
  std::string metrics_csv;        ///< key, value per run, delta and relative delta per run.
  std::size_t changed_metrics = 0;
  std::size_t compared_metrics = 0;
};

/// Builds the comparison of at least two runs; the first is the reference for deltas.
/// \throws ConfigError with fewer than two runs.
Comparison CompareRuns(const std::vector<ComparedRun>& runs);

}  // namespace auf::reports
