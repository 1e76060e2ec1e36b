#pragma once
/// \file
/// Lost-signal recovery (AuF §IV-C). A dual-band AP's two radios see the same shadowing, so the
/// difference RSSI_2.4 - RSSI_5 varies smoothly over the floor: an epsilon-SVR per physical AP
/// and region learns it from the scans where both bands were heard, and a reading lost on one
/// band is recovered from the other (lost 2.4 = RSSI_5 + f(x), lost 5 = RSSI_2.4 - f(x)). Lost on
/// both bands (or on a single-band AP) is filled with the named weak value, -100 dBm.
///
/// Model choice. C, gamma and epsilon are chosen per AP by k-fold cross-validation on a small
/// grid (a coordinate search: gamma, then C, then epsilon); each region's model is then trained
/// on its own pairs with those settings. The cross-validation mirrors those models: folds and
/// models within each region, the squared errors pooled over the regions, on a strided
/// subsample of the AP's pairs (cv_per_region; off, one floor-wide model is cross-validated, as
/// before). A floor-wide model has to follow the band difference across every region's walls,
/// which calls for a narrower kernel than a region's model needs, and it costs more: an SVR's
/// training grows faster than its pairs. Peer data, lost RMSE against the truth and the SVR
/// stage's time, floor-wide -> per region: 1000 scans 2.549 -> 2.518 dB, 0.13 -> 0.07 s;
/// 3000 scans 2.446 -> 2.417 dB, 0.35 -> 0.27 s; 300 scans (five seeds) 3.05 -> 3.07 dB,
/// 0.12 -> 0.05 s; map RMSE at 5 GHz 0.929 -> 0.910 and 0.727 -> 0.706 dB. A region with fewer than
/// min_region_pairs pairs uses the AP's floor-wide model; an AP with fewer than min_pairs pairs on
/// the whole floor uses the median difference of every AP's pairs (reported as kFloorMedian).

#include <cstdint>
#include <vector>

#include "auf/core/recovery/svr.hpp"
#include "auf/core/types/access_point.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "auf/core/types/scan.hpp"

namespace auf::recovery {

struct LostRecoveryParams {
  bool cross_validate = true;                         ///< False: `fixed` for every AP.
  std::vector<double> c_grid{1.0, 10.0, 100.0};
  std::vector<double> gamma_grid_per_m2{0.02, 0.05, 0.2};
  std::vector<double> epsilon_grid_db{0.5};
  int folds = 3;
  int max_cv_pairs = 240;                             ///< Cross-validation on at most this many pairs per AP.
  /// Cross-validate the per-region models the settings are for (see the file comment); false:
  /// one floor-wide model.
  bool cv_per_region = true;
  SvrSettings fixed;                                  ///< The peer's C = 10, gamma = 0.05, epsilon = 0.5.
  int min_region_pairs = 5;
  int min_pairs = 3;
  double both_lost_dbm = kLostSignalDbm;              ///< Also the floor of recovered values.
  /// A value recovered below this is filled weak instead (provenance filled-weak): the other band
  /// says the lost one was near the phone's sensitivity, so it was most likely lost for being too
  /// weak, not dropped, and a phone will not hear it there either. The SVR learns the band
  /// difference only where both bands were heard, so it is biased there: on the simulated floors
  /// half the recovered readings had been lost below sensitivity (-95 dBm), recovered at -90 dBm
  /// on average, 4-7 dB too strong. -infinity: recover every value (the peer's rule).
  double too_weak_below_dbm = -88.0;
  std::uint64_t seed = 1;                             ///< Fold assignment.
  int threads = 1;                                    ///< APs in parallel (the result does not depend on it).
  void Validate() const;                              ///< Throws ConfigError naming the field.
};

enum class DifferenceModel { kSvr, kFloorMedian, kSingleBand };

struct ApLostRecovery {
  int ap = 0;
  DifferenceModel model = DifferenceModel::kSvr;
  int pairs = 0;                 ///< Scans with both bands heard.
  SvrSettings settings;          ///< Chosen (or fixed) settings.
  double cv_rmse_db = 0;         ///< Of the chosen settings (0 when not cross-validated).
  int regions_on_floor_model = 0;
  int recovered_2g4 = 0, recovered_5g = 0, filled_weak = 0;
  int too_weak = 0;              ///< Of filled_weak: recovered below too_weak_below_dbm.
};

struct LostRecoveryReport {
  std::vector<ApLostRecovery> aps;
  double floor_median_difference_db = 0;
  int recovered = 0, filled_weak = 0;
  int too_weak = 0;              ///< Of filled_weak: recovered below too_weak_below_dbm.
};

/// Recovers the lost values of `db` in place (provenance kRecoveredDualBand or kFilledWeak).
/// `region_of_location` gives each location's region (any ints). \throws ConfigError for bad
/// params, InputError when the sizes disagree.
LostRecoveryReport RecoverLostSignals(FingerprintDatabase& db, const std::vector<int>& region_of_location,
                                      const ApTable& aps, const LostRecoveryParams& params);

}  // namespace auf::recovery
