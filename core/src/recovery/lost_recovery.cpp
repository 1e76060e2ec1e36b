#include "auf/core/recovery/lost_recovery.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <optional>
#include <tuple>
#include <string>

#include "auf/core/error.hpp"
#include "auf/core/statistics.hpp"
#include "recovery/parallel.hpp"

namespace auf::recovery {

void LostRecoveryParams::Validate() const {
  auto require = [](bool ok, const char* field, const std::string& rule) {
    if (!ok) throw ConfigError(std::string("LostRecoveryParams.") + field + ": " + rule);
  };
  fixed.Validate();
  require(!cross_validate || (!c_grid.empty() && !gamma_grid_per_m2.empty() && !epsilon_grid_db.empty()), "c_grid",
          "the grids must not be empty when cross-validating");
  for (const auto* grid : {&c_grid, &gamma_grid_per_m2, &epsilon_grid_db}) {
    for (const double v : *grid) require(v > 0 && std::isfinite(v), "c_grid", "grid values must be finite and > 0");
  }
  require(threads >= 1 && threads <= 64, "threads", "= " + std::to_string(threads) + ": must be in [1, 64]");
  require(folds >= 2, "folds", "= " + std::to_string(folds) + ": must be >= 2");
  require(max_cv_pairs >= folds, "max_cv_pairs", "= " + std::to_string(max_cv_pairs) + ": must be >= folds");
  require(min_region_pairs >= 1, "min_region_pairs", "= " + std::to_string(min_region_pairs) + ": must be >= 1");
  require(min_pairs >= 1, "min_pairs", "= " + std::to_string(min_pairs) + ": must be >= 1");
  require(std::isfinite(both_lost_dbm), "both_lost_dbm", "must be finite");
  require(!std::isnan(too_weak_below_dbm), "too_weak_below_dbm", "must not be NaN");
}

namespace {

bool Heard(const FingerprintDatabase& db, std::size_t location, std::size_t ap, Band band) {
  return db.provenance(location, ap, band) != Provenance::kLost && std::isfinite(db.rssi_dbm(location, ap, band));
}

using Samples = std::pair<std::vector<Point2d>, std::vector<double>>;

// The settings with the lowest cross-validation RMSE. The sets are cross-validated each on its own
// (folds within a set, a model per set: the per-region models the settings are for) and their
// squared errors pooled, on strided subsamples of at most max_cv_pairs pairs in all; a set too
// small for the folds is left out.
std::pair<SvrSettings, double> ChooseSettings(const std::vector<Samples>& sets, const LostRecoveryParams& params) {
  std::size_t total = 0;
  for (const Samples& set : sets) total += set.first.size();
  const auto cap = static_cast<std::size_t>(params.max_cv_pairs);
  const std::size_t stride = std::max<std::size_t>(1, (total + cap - 1) / cap);
  std::vector<Samples> subsets;
  for (const Samples& set : sets) {
    Samples sub;
    for (std::size_t i = 0; i < set.first.size(); i += stride) {
      sub.first.push_back(set.first[i]);
      sub.second.push_back(set.second[i]);
    }
    if (sub.first.size() >= static_cast<std::size_t>(params.folds) * 2) subsets.push_back(std::move(sub));
  }
  SvrSettings best = params.fixed;
  if (subsets.empty()) return {best, 0.0};
  auto cv_rmse = [&](const SvrSettings& s) {
    double squared = 0, count = 0;
    for (const Samples& sub : subsets) {
      const double rmse = CrossValidationRmse(sub.first, sub.second, s, params.folds, params.seed);
      squared += rmse * rmse * static_cast<double>(sub.first.size());
      count += static_cast<double>(sub.first.size());
    }
    return std::sqrt(squared / count);
  };
  // A coordinate search over the grid: gamma at the starting C, then C at the best gamma, then
  // epsilon (5 of the 9 default combinations; the error surface is smooth in each).
  double best_rmse = std::numeric_limits<double>::infinity();
  std::set<std::tuple<double, double, double>> tried;
  auto try_settings = [&](const SvrSettings& s) {
    if (!tried.insert({s.c, s.gamma_per_m2, s.epsilon_db}).second) return;
    const double rmse = cv_rmse(s);
    if (rmse < best_rmse - 1e-12) {
      best_rmse = rmse;
      best = s;
    }
  };
  if (std::find(params.c_grid.begin(), params.c_grid.end(), best.c) == params.c_grid.end()) {
    best.c = params.c_grid[params.c_grid.size() / 2];
  }
  best.epsilon_db = params.epsilon_grid_db.front();
  for (const double gamma : params.gamma_grid_per_m2) {
    SvrSettings s = best;
    s.gamma_per_m2 = gamma;
    try_settings(s);
  }
  const SvrSettings after_gamma = best;
  for (const double c : params.c_grid) {
    SvrSettings s = after_gamma;
    s.c = c;
    try_settings(s);
  }
  const SvrSettings after_c = best;
  for (const double epsilon : params.epsilon_grid_db) {
    SvrSettings s = after_c;
    s.epsilon_db = epsilon;
    try_settings(s);
  }
  return {best, best_rmse};
}

}  // namespace

LostRecoveryReport RecoverLostSignals(FingerprintDatabase& db, const std::vector<int>& region_of_location,
                                      const ApTable& aps, const LostRecoveryParams& params) {
  params.Validate();
  if (region_of_location.size() != db.location_count()) {
    throw InputError("<lost recovery>", 0, "regions",
                     "= " + std::to_string(region_of_location.size()) + " for " + std::to_string(db.location_count()) +
                         " locations: must be one per location");
  }
  if (aps.size() != db.ap_count()) {
    throw InputError("<lost recovery>", 0, "access points",
                     "= " + std::to_string(aps.size()) + " for a database of " + std::to_string(db.ap_count()));
  }
  const std::size_t n = db.location_count();
  LostRecoveryReport report;
  // The floor's median band difference, the fallback of APs with (almost) no pairs.
  std::vector<double> all_differences;
  for (std::size_t a = 0; a < aps.size(); ++a) {
    if (!aps[a].IsDualBand()) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (Heard(db, i, a, Band::k2G4) && Heard(db, i, a, Band::k5G)) {
        all_differences.push_back(db.rssi_dbm(i, a, Band::k2G4) - db.rssi_dbm(i, a, Band::k5G));
      }
    }
  }
  report.floor_median_difference_db = Median(all_differences);

  // Each AP reads and writes only its own cells: the APs run in parallel, into their own slots.
  report.aps.resize(aps.size());
  detail::ParallelFor(aps.size(), params.threads, [&](std::size_t a) {
    ApLostRecovery& ap = report.aps[a];
    ap.ap = static_cast<int>(a);
    ap.settings = params.fixed;
    auto fill_weak = [&](std::size_t i, Band band) {
      db.Set(i, a, band, params.both_lost_dbm, Provenance::kFilledWeak);
      ++ap.filled_weak;
    };
    if (!aps[a].IsDualBand()) {
      ap.model = DifferenceModel::kSingleBand;
      for (std::size_t i = 0; i < n; ++i) {
        for (const Band band : kBands) {
          if (aps[a].HasBand(band) && !Heard(db, i, a, band)) fill_weak(i, band);
        }
      }
      return;
    }
    // Pairs, overall and per region.
    std::vector<Point2d> x;
    std::vector<double> d;
    std::map<int, Samples> by_region;
    for (std::size_t i = 0; i < n; ++i) {
      if (!Heard(db, i, a, Band::k2G4) || !Heard(db, i, a, Band::k5G)) continue;
      const double diff = db.rssi_dbm(i, a, Band::k2G4) - db.rssi_dbm(i, a, Band::k5G);
      x.push_back(db.locations_m()[i]);
      d.push_back(diff);
      by_region[region_of_location[i]].first.push_back(db.locations_m()[i]);
      by_region[region_of_location[i]].second.push_back(diff);
    }
    ap.pairs = static_cast<int>(x.size());
    std::optional<SvrModel> floor_model;
    std::map<int, SvrModel> region_models;
    auto has_own_model = [&](const Samples& samples) {
      return samples.first.size() >= static_cast<std::size_t>(params.min_region_pairs);
    };
    if (ap.pairs < params.min_pairs) {
      ap.model = DifferenceModel::kFloorMedian;
    } else {
      if (params.cross_validate) {
        // The settings are chosen for the models they will be used in: the regions' own, or the
        // floor-wide one when no region has enough pairs for its own.
        std::vector<Samples> sets;
        if (params.cv_per_region) {
          for (const auto& [region, samples] : by_region) {
            if (has_own_model(samples)) sets.push_back(samples);
          }
        }
        if (sets.empty()) sets = {{x, d}};
        std::tie(ap.settings, ap.cv_rmse_db) = ChooseSettings(sets, params);
      }
      for (const auto& [region, samples] : by_region) {
        if (has_own_model(samples)) {
          region_models.emplace(region, SvrModel::Train(samples.first, samples.second, ap.settings));
        }
      }
    }
    std::map<int, bool> counted_floor_model;
    auto difference_at = [&](std::size_t i) {
      if (ap.model == DifferenceModel::kFloorMedian) return report.floor_median_difference_db;
      const auto it = region_models.find(region_of_location[i]);
      if (it != region_models.end()) return it->second.Predict(db.locations_m()[i]);
      if (!counted_floor_model[region_of_location[i]]) {
        counted_floor_model[region_of_location[i]] = true;
        ++ap.regions_on_floor_model;
      }
      if (!floor_model) floor_model = SvrModel::Train(x, d, ap.settings);  // only when a region needs it
      return floor_model->Predict(db.locations_m()[i]);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const bool has24 = Heard(db, i, a, Band::k2G4), has5 = Heard(db, i, a, Band::k5G);
      if (has24 && has5) continue;
      if (!has24 && !has5) {
        fill_weak(i, Band::k2G4);
        fill_weak(i, Band::k5G);
        continue;
      }
      const double diff = difference_at(i);
      const Band lost = has5 ? Band::k2G4 : Band::k5G;
      const double value = has5 ? db.rssi_dbm(i, a, Band::k5G) + diff : db.rssi_dbm(i, a, Band::k2G4) - diff;
      if (value < params.too_weak_below_dbm) {
        fill_weak(i, lost);
        ++ap.too_weak;
        continue;
      }
      db.Set(i, a, lost, std::max(params.both_lost_dbm, value), Provenance::kRecoveredDualBand);
      ++(has5 ? ap.recovered_2g4 : ap.recovered_5g);
    }
  });
  for (const ApLostRecovery& ap : report.aps) {
    report.recovered += ap.recovered_2g4 + ap.recovered_5g;
    report.filled_weak += ap.filled_weak;
    report.too_weak += ap.too_weak;
  }
  return report;
}

}  // namespace auf::recovery
