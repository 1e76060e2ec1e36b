#pragma once
/// \file
/// Fingerprint database: locations x APs x bands, each value with its provenance.
/// Dense storage: a value with no data is NaN (as grid_map layers do), and its provenance says why.

#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/geometry.hpp"
#include "auf/core/types/scan.hpp"

namespace auf {

/// Where a database value came from (AuF §IV-V).
enum class Provenance : std::uint8_t {
  kMeasured = 0,               ///< Heard in the survey and kept.
  kLost = 1,                   ///< Not heard; no value (NaN) until a recovery step fills it.
  kRecoveredDualBand = 2,      ///< Lost on one band, recovered from the other band by SVR.
  kAbnormal = 3,               ///< Flagged abnormal by the LNR test; value kept but not trusted.
  kRecoveredFromPrevious = 4,  ///< Abnormal, replaced by the previous database plus day shift.
  kResurveyed = 5,             ///< Abnormal, replaced by a re-survey with sojourn.
  kFilledWeak = 6,             ///< Lost on both bands, filled with kLostSignalDbm.
  kPredictedByGp = 7,          ///< Abnormal with no previous value to take: the GP's prediction.
};
inline constexpr int kProvenanceCount = 8;
std::string_view ProvenanceName(Provenance provenance);
/// Whether a value was flagged abnormal, whatever then replaced it.
inline bool FlaggedAbnormal(Provenance p) {
  return p == Provenance::kAbnormal || p == Provenance::kRecoveredFromPrevious || p == Provenance::kResurveyed ||
         p == Provenance::kPredictedByGp;
}
std::optional<Provenance> ParseProvenance(std::string_view name);

class FingerprintDatabase {
 public:
  FingerprintDatabase() = default;
  /// All values start as NaN with provenance kLost.
  FingerprintDatabase(std::vector<Point2d> locations_m, std::size_t ap_count);

  std::size_t location_count() const { return locations_m_.size(); }
  std::size_t ap_count() const { return ap_count_; }
  const std::vector<Point2d>& locations_m() const { return locations_m_; }

  /// RSSI in dBm or NaN. \pre location < location_count(), ap < ap_count().
  double rssi_dbm(std::size_t location, std::size_t ap, Band band) const {
    return rssi_dbm_[Offset(location, ap, band)];
  }
  Provenance provenance(std::size_t location, std::size_t ap, Band band) const {
    return provenance_[Offset(location, ap, band)];
  }
  /// Sets a value and its provenance. \pre indices in range; rssi finite unless kLost.
  void Set(std::size_t location, std::size_t ap, Band band, double rssi_dbm,
           Provenance provenance);
  /// Number of values with the given provenance.
  std::size_t Count(Provenance provenance) const;

  bool operator==(const FingerprintDatabase& other) const;

 private:
  std::size_t Offset(std::size_t location, std::size_t ap, Band band) const {
    return (location * ap_count_ + ap) * kBandCount + static_cast<std::size_t>(BandIndex(band));
  }

  std::vector<Point2d> locations_m_;
  std::size_t ap_count_ = 0;
  std::vector<double> rssi_dbm_;
  std::vector<Provenance> provenance_;
};

/// One location per scan, at the scan's logged position: the readings heard are measured, the
/// rest lost (the survey's raw database). \pre every reading's ap < ap_count.
FingerprintDatabase DatabaseFromScans(const std::vector<Scan>& scans, std::size_t ap_count);

/// One location per stop of a survey with sojourn (the baseline, a resurvey): each (AP, band)
/// takes the mean in dBm of the readings heard in the stop's scans, lost if none was heard.
/// \pre stops_m.size() == scans_of_stop.size(), every reading's ap < ap_count.
FingerprintDatabase DatabaseFromStops(const std::vector<Point2d>& stops_m,
                                      const std::vector<std::vector<const Scan*>>& scans_of_stop, std::size_t ap_count);

/// The database as a fingerprint holds it without recovery: every radio of `aps` not heard
/// (provenance lost) takes `weak_dbm` with provenance filled-weak, as the raw no-sojourn database
/// and a baseline stop's fingerprint have it. \pre db.ap_count() == aps.size().
FingerprintDatabase WithNotHeardAsWeak(FingerprintDatabase db, const ApTable& aps, double weak_dbm);

}  // namespace auf
