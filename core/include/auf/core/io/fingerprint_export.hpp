#pragma once
/// \file
/// Open formats for a run's results (`auf export`), and their readers (`auf import auf-export`).
///
/// **Fingerprint CSV**: header `location,x_m,y_m,ap,bssid,band,rssi_dbm,provenance`; one row per
/// location and radio of the AP table (in location, AP, band order); `rssi_dbm` empty when the
/// value is lost; `provenance` as ProvenanceName (measured, lost, recovered-dual-band, ...).
/// **GP map CSV**: header `point,x_m,y_m,region,ap,bssid,band,mean_dbm,variance_db2`; one row per
/// grid point and radio. Values are written in the shortest form that reads back to the same
/// double, so an export read back and exported again is byte-identical.
/// **GeoJSON**: a FeatureCollection of Point features in the map frame (metres, x east, y north;
/// no geographic CRS: a run's map frame is local), each with its properties.

#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "auf/core/types/access_point.hpp"
#include "auf/core/types/fingerprint_database.hpp"
#include "auf/core/types/fingerprint_map.hpp"

namespace auf {

void WriteFingerprintCsv(std::ostream& out, const FingerprintDatabase& db, const ApTable& aps);
/// \throws InputError (file:line: field) on a malformed row, an AP name or BSSID not in `aps`, a
/// location out of order or a position differing between rows of one location.
FingerprintDatabase ParseFingerprintCsv(std::string text, const std::string& label, const ApTable& aps);

void WriteMapCsv(std::ostream& out, const FingerprintMap& map, const ApTable& aps);
FingerprintMap ParseMapCsv(std::string text, const std::string& label, const ApTable& aps);

/// JSON forms: {"locations": [[x, y], ...], "aps": [...], "values": [[location, ap, band, rssi|null,
/// provenance], ...]} and {"points": [[x, y, region], ...], "values": [[point, ap, band, mean,
/// variance], ...]}.
nlohmann::json FingerprintDatabaseJson(const FingerprintDatabase& db, const ApTable& aps);
nlohmann::json FingerprintMapJson(const FingerprintMap& map, const ApTable& aps);
/// Grid points with each radio's mean and variance as properties "NAME@BAND" / "NAME@BAND var".
nlohmann::json FingerprintMapGeoJson(const FingerprintMap& map, const ApTable& aps, const std::string& name);
/// Locations with each radio's value ("NAME@BAND", null if lost) and provenance.
nlohmann::json FingerprintDatabaseGeoJson(const FingerprintDatabase& db, const ApTable& aps, const std::string& name);

}  // namespace auf
