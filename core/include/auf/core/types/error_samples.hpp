#pragma once
/// \file
/// Localization errors of one (floor, database, algorithm) combination, one per localized scan:
/// what the localization stage writes and what reports and comparisons draw as CDFs.

#include <string>
#include <vector>

namespace auf {

struct ErrorSamples {
  std::string floor;      ///< e.g. "3F", or an imported site name.
  std::string database;   ///< raw, lost_recovered, abnormal_recovered, auf, baseline.
  std::string algorithm;  ///< knn, bayes, knn_pf, bayes_pf.
  std::vector<double> errors_m;  ///< Horizontal error per test scan, metres.
  bool operator==(const ErrorSamples&) const = default;
};

}  // namespace auf
