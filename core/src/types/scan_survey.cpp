#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "auf/core/error.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "auf/core/types/floor_plan.hpp"
#include "auf/core/types/scan.hpp"
#include "auf/core/types/survey.hpp"

namespace auf {

const Reading* Scan::Find(int ap, Band band) const {
  for (const Reading& reading : readings) {
    if (reading.ap == ap && reading.band == band) return &reading;
  }
  return nullptr;
}

namespace {
constexpr std::array<std::string_view, 4> kMethodNames = {"without-sojourn", "with-sojourn",
                                                          "resurvey", "unspecified"};
constexpr std::array<std::string_view, kProvenanceCount> kProvenanceNames = {
    "measured",  "lost",         "recovered-dual-band", "abnormal", "recovered-from-previous",
    "resurveyed", "filled-weak",  "predicted-by-gp"};
}  // namespace

std::string_view SurveyMethodName(SurveyMethod method) {
  return kMethodNames[static_cast<std::size_t>(method)];
}

std::optional<SurveyMethod> ParseSurveyMethod(std::string_view name) {
  for (std::size_t i = 0; i < kMethodNames.size(); ++i) {
    if (kMethodNames[i] == name) return static_cast<SurveyMethod>(i);
  }
  return std::nullopt;
}

std::string_view ProvenanceName(Provenance provenance) {
  return kProvenanceNames[static_cast<std::size_t>(provenance)];
}

std::optional<Provenance> ParseProvenance(std::string_view name) {
  for (std::size_t i = 0; i < kProvenanceNames.size(); ++i) {
    if (kProvenanceNames[i] == name) return static_cast<Provenance>(i);
  }
  return std::nullopt;
}

std::string_view WallMaterialName(WallMaterial material) {
  switch (material) {
    case WallMaterial::kConcrete:
      return "concrete";
    case WallMaterial::kDrywall:
      return "drywall";
    case WallMaterial::kGlass:
      return "glass";
  }
  return "unknown";
}

FingerprintDatabase::FingerprintDatabase(std::vector<Point2d> locations_m, std::size_t ap_count)
    : locations_m_(std::move(locations_m)),
      ap_count_(ap_count),
      rssi_dbm_(locations_m_.size() * ap_count * kBandCount,
                std::numeric_limits<double>::quiet_NaN()),
      provenance_(rssi_dbm_.size(), Provenance::kLost) {}

void FingerprintDatabase::Set(std::size_t location, std::size_t ap, Band band, double rssi_dbm,
                              Provenance provenance) {
  AUF_CHECK(location < location_count() && ap < ap_count_)
      << "location " << location << " of " << location_count() << ", ap " << ap << " of "
      << ap_count_;
  AUF_CHECK(provenance == Provenance::kLost || std::isfinite(rssi_dbm))
      << "value " << rssi_dbm << " with provenance " << ProvenanceName(provenance);
  const std::size_t at = Offset(location, ap, band);
  rssi_dbm_[at] = provenance == Provenance::kLost ? std::numeric_limits<double>::quiet_NaN()
                                                  : rssi_dbm;
  provenance_[at] = provenance;
}

std::size_t FingerprintDatabase::Count(Provenance provenance) const {
  std::size_t count = 0;
  for (Provenance p : provenance_) count += p == provenance ? 1 : 0;
  return count;
}

bool FingerprintDatabase::operator==(const FingerprintDatabase& other) const {
  if (locations_m_ != other.locations_m_ || ap_count_ != other.ap_count_ ||
      provenance_ != other.provenance_) {
    return false;
  }
  for (std::size_t i = 0; i < rssi_dbm_.size(); ++i) {
    const double a = rssi_dbm_[i], b = other.rssi_dbm_[i];
    if (!(a == b || (std::isnan(a) && std::isnan(b)))) return false;
  }
  return true;
}

FingerprintDatabase DatabaseFromScans(const std::vector<Scan>& scans, std::size_t ap_count) {
  std::vector<Point2d> locations;
  locations.reserve(scans.size());
  for (const Scan& scan : scans) locations.push_back(scan.pose_in_map.position_m);
  FingerprintDatabase db(std::move(locations), ap_count);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    for (const Reading& r : scans[i].readings) {
      if (r.rssi_dbm) db.Set(i, static_cast<std::size_t>(r.ap), r.band, *r.rssi_dbm, Provenance::kMeasured);
    }
  }
  return db;
}

FingerprintDatabase DatabaseFromStops(const std::vector<Point2d>& stops_m,
                                      const std::vector<std::vector<const Scan*>>& scans_of_stop, std::size_t ap_count) {
  AUF_CHECK(stops_m.size() == scans_of_stop.size()) << stops_m.size() << " stops, " << scans_of_stop.size() << " scan lists";
  FingerprintDatabase db(stops_m, ap_count);
  std::vector<double> sum(ap_count * kBandCount);
  std::vector<int> heard(ap_count * kBandCount);
  for (std::size_t k = 0; k < stops_m.size(); ++k) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(heard.begin(), heard.end(), 0);
    for (const Scan* scan : scans_of_stop[k]) {
      for (const Reading& r : scan->readings) {
        if (!r.rssi_dbm) continue;
        const std::size_t at = static_cast<std::size_t>(r.ap) * kBandCount + static_cast<std::size_t>(BandIndex(r.band));
        sum[at] += *r.rssi_dbm;
        ++heard[at];
      }
    }
    for (std::size_t a = 0; a < ap_count; ++a) {
      for (const Band band : kBands) {
        const std::size_t at = a * kBandCount + static_cast<std::size_t>(BandIndex(band));
        if (heard[at] > 0) db.Set(k, a, band, sum[at] / heard[at], Provenance::kMeasured);
      }
    }
  }
  return db;
}

FingerprintDatabase WithNotHeardAsWeak(FingerprintDatabase db, const ApTable& aps, double weak_dbm) {
  AUF_CHECK(db.ap_count() == aps.size()) << db.ap_count() << " APs in the database, " << aps.size() << " in the table";
  for (std::size_t i = 0; i < db.location_count(); ++i) {
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (aps[a].HasBand(band) && db.provenance(i, a, band) == Provenance::kLost) db.Set(i, a, band, weak_dbm, Provenance::kFilledWeak);
      }
    }
  }
  return db;
}

}  // namespace auf
