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

}  // namespace auf
