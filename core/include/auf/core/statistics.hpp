#pragma once
/// \file
/// Statistics shared by studies and reports, and the radio statistics of any survey (simulated
/// or real): how the two bands of dual-band APs relate and how often one is lost.

#include <string>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/radio_study.hpp"
#include "auf/core/types/scan.hpp"

namespace auf {

/// The median (the mean of the two middle values for an even count); 0 for no values.
double Median(std::vector<double> values);
/// The p-th percentile (0..100), linear interpolation between order statistics; NaN dropped;
/// NaN for no values.
double Percentile(std::vector<double> values, double p);

/// Localization error statistics (AuF §VI-D; the IPIN convention adds p75).
struct ErrorSummary {
  std::size_t count = 0;
  double mean_m = 0, median_m = 0, p75_m = 0, p80_m = 0, p95_m = 0, max_m = 0;
};
/// \pre no NaN (errors are distances).
ErrorSummary SummarizeErrors(const std::vector<double>& errors_m);

/// Pearson correlation over pairs where both are finite; NaN with fewer than 3 pairs.
double PearsonR(const std::vector<double>& a, const std::vector<double>& b);
/// R^2 of a density histogram (bins of `bin_width` over the data range) against the normal
/// distribution with the samples' mean and standard deviation; NaN with fewer than 10 samples.
double NormalFitR2(const std::vector<double>& samples, double bin_width = 1.0);

/// \pre readings refer to APs of `aps`.
SurveyRadioStatistics ComputeSurveyRadioStatistics(const std::vector<Scan>& scans, const ApTable& aps);

}  // namespace auf
