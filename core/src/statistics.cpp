#include "auf/core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace auf {

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

double Percentile(std::vector<double> values, double p) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (rank - static_cast<double>(below)) * (values[above] - values[below]);
}

ErrorSummary SummarizeErrors(const std::vector<double>& errors_m) {
  ErrorSummary s;
  s.count = errors_m.size();
  if (errors_m.empty()) return s;
  double sum = 0;
  for (const double e : errors_m) sum += e;
  s.mean_m = sum / static_cast<double>(errors_m.size());
  s.median_m = Percentile(errors_m, 50);
  s.p75_m = Percentile(errors_m, 75);
  s.p80_m = Percentile(errors_m, 80);
  s.p95_m = Percentile(errors_m, 95);
  s.max_m = *std::max_element(errors_m.begin(), errors_m.end());
  return s;
}

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double PearsonR(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<std::pair<double, double>> pairs;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) pairs.emplace_back(a[i], b[i]);
  }
  if (pairs.size() < 3) return kNan;
  double ma = 0, mb = 0;
  for (const auto& [x, y] : pairs) {
    ma += x;
    mb += y;
  }
  ma /= static_cast<double>(pairs.size());
  mb /= static_cast<double>(pairs.size());
  double sab = 0, saa = 0, sbb = 0;
  for (const auto& [x, y] : pairs) {
    sab += (x - ma) * (y - mb);
    saa += (x - ma) * (x - ma);
    sbb += (y - mb) * (y - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : kNan;
}

double NormalFitR2(const std::vector<double>& samples, double bin_width) {
  if (samples.size() < 10) return kNan;
  const double n = static_cast<double>(samples.size());
  const double mean = std::accumulate(samples.begin(), samples.end(), 0.0) / n;
  double var = 0;
  for (double s : samples) var += (s - mean) * (s - mean);
  const double sd = std::sqrt(var / (n - 1));
  if (!(sd > 0)) return kNan;
  const double lo = std::floor(*std::min_element(samples.begin(), samples.end()) / bin_width) * bin_width;
  const double hi = std::ceil(*std::max_element(samples.begin(), samples.end()) / bin_width) * bin_width + bin_width;
  const int bins = static_cast<int>(std::lround((hi - lo) / bin_width));
  std::vector<double> density(static_cast<std::size_t>(bins), 0.0);
  for (double s : samples) {
    const int bin = std::clamp(static_cast<int>(std::floor((s - lo) / bin_width)), 0, bins - 1);
    density[static_cast<std::size_t>(bin)] += 1.0 / (n * bin_width);
  }
  const double mean_density = std::accumulate(density.begin(), density.end(), 0.0) / bins;
  double ss_res = 0, ss_tot = 0;
  for (int i = 0; i < bins; ++i) {
    // The normal probability of the bin (not its density at the centre): exact for wide bins.
    const double a = lo + i * bin_width, b = a + bin_width;
    const double p = 0.5 * (std::erf((b - mean) / (sd * std::sqrt(2.0))) - std::erf((a - mean) / (sd * std::sqrt(2.0))));
    const double d = density[static_cast<std::size_t>(i)];
    ss_res += (d - p / bin_width) * (d - p / bin_width);
    ss_tot += (d - mean_density) * (d - mean_density);
  }
  return ss_tot > 0 ? 1.0 - ss_res / ss_tot : kNan;
}

SurveyRadioStatistics ComputeSurveyRadioStatistics(const std::vector<Scan>& scans, const ApTable& aps) {
  SurveyRadioStatistics stats;
  stats.scans = scans.size();
  std::vector<std::vector<double>> v24(aps.size()), v5(aps.size());
  std::size_t heard5 = 0, lost24_heard5 = 0, heard24 = 0, lost5_heard24 = 0;
  for (const Scan& scan : scans) {
    for (std::size_t ap = 0; ap < aps.size(); ++ap) {
      if (!aps[ap].IsDualBand()) continue;
      const Reading* a = scan.Find(static_cast<int>(ap), Band::k2G4);
      const Reading* b = scan.Find(static_cast<int>(ap), Band::k5G);
      const bool has24 = a && a->rssi_dbm, has5 = b && b->rssi_dbm;
      if (has5) {
        ++heard5;
        lost24_heard5 += has24 ? 0 : 1;
      }
      if (has24) {
        ++heard24;
        lost5_heard24 += has5 ? 0 : 1;
      }
      if (has24 && has5) {
        v24[ap].push_back(*a->rssi_dbm);
        v5[ap].push_back(*b->rssi_dbm);
      }
    }
  }
  std::vector<double> all24, all5, differences, per_ap_r;
  std::size_t best_ap = 0;
  for (std::size_t ap = 0; ap < aps.size(); ++ap) {
    stats.dual_band_aps += aps[ap].IsDualBand() ? 1 : 0;
    all24.insert(all24.end(), v24[ap].begin(), v24[ap].end());
    all5.insert(all5.end(), v5[ap].begin(), v5[ap].end());
    for (std::size_t i = 0; i < v24[ap].size(); ++i) differences.push_back(v24[ap][i] - v5[ap][i]);
    if (v24[ap].size() >= 10) {
      const double r = PearsonR(v24[ap], v5[ap]);
      if (std::isfinite(r)) per_ap_r.push_back(r);
    }
    if (v24[ap].size() > v24[best_ap].size()) best_ap = ap;
  }
  stats.pairs = all24.size();
  stats.pooled_r = PearsonR(all24, all5);
  if (!per_ap_r.empty()) {
    std::sort(per_ap_r.begin(), per_ap_r.end());
    const std::size_t mid = per_ap_r.size() / 2;
    stats.median_ap_r = per_ap_r.size() % 2 ? per_ap_r[mid] : 0.5 * (per_ap_r[mid - 1] + per_ap_r[mid]);
  } else {
    stats.median_ap_r = kNan;
  }
  stats.p_24_lost_given_5 = heard5 ? static_cast<double>(lost24_heard5) / static_cast<double>(heard5) : kNan;
  stats.p_5_lost_given_24 = heard24 ? static_cast<double>(lost5_heard24) / static_cast<double>(heard24) : kNan;
  if (!differences.empty()) {
    const double n = static_cast<double>(differences.size());
    stats.mean_difference_db = std::accumulate(differences.begin(), differences.end(), 0.0) / n;
    double var = 0;
    for (double d : differences) var += (d - stats.mean_difference_db) * (d - stats.mean_difference_db);
    stats.sd_difference_db = n > 1 ? std::sqrt(var / (n - 1)) : kNan;
  } else {
    stats.mean_difference_db = stats.sd_difference_db = kNan;
  }
  if (!aps.empty() && !v24[best_ap].empty()) {
    stats.fit_ap = aps[best_ap].name;
    std::vector<double> d;
    for (std::size_t i = 0; i < v24[best_ap].size(); ++i) d.push_back(v24[best_ap][i] - v5[best_ap][i]);
    stats.fit_r2 = NormalFitR2(d, 2.0);
  } else {
    stats.fit_r2 = kNan;
  }
  return stats;
}

}  // namespace auf
