#include "auf/core/io/fingerprint_export.hpp"

#include <cmath>
#include <map>
#include <ostream>

#include "auf/core/error.hpp"
#include "io/text_table.hpp"

namespace auf {

using io_detail::CsvField;
using io_detail::FieldContext;
using io_detail::FormatDouble;

namespace {

std::string BssidText(const AccessPoint& ap, Band band) {
  return ap.bssid[BandIndex(band)] ? ap.bssid[BandIndex(band)]->ToString() : std::string();
}

// Header check and the rows of a CSV, each split.
struct CsvRows {
  std::vector<std::pair<std::size_t, std::vector<std::string>>> rows;
};
CsvRows ReadRows(std::string text, const std::string& label,
                 const std::vector<std::string>& header) {
  io_detail::LineCursor cursor(std::move(text), label);
  std::string_view line;
  if (!cursor.NextContent(&line))
    throw InputError(label, 0, "", "file is empty: expected a header");
  std::string expected;
  for (const std::string& h : header) expected += (expected.empty() ? "" : ",") + h;
  if (io_detail::SplitCsvLine(line, label, cursor.line_number()) != header) {
    throw InputError(label, cursor.line_number(), "", "header must be exactly: " + expected);
  }
  CsvRows out;
  while (cursor.NextContent(&line)) {
    auto fields = io_detail::SplitCsvRow(line, {label, cursor.line_number()}, header.size(), "expected");
    out.rows.emplace_back(cursor.line_number(), std::move(fields));
  }
  return out;
}

// The AP index of a row: by name, and the BSSID must be that AP's radio on the band.
std::size_t ApOf(const FieldContext& at, const std::map<std::string, std::size_t>& by_name,
                 const ApTable& aps, const std::string& name, const std::string& bssid, Band band) {
  const auto it = by_name.find(name);
  if (it == by_name.end())
    throw InputError(at.file, at.line, "ap", "= '" + name + "': not in the AP table");
  const AccessPoint& ap = aps[it->second];
  if (!ap.HasBand(band))
    throw InputError(at.file, at.line, "band",
                     "AP '" + name + "' has no " + std::string(BandName(band)) + " GHz radio");
  if (BssidText(ap, band) != bssid) {
    throw InputError(at.file, at.line, "bssid",
                     "= '" + bssid + "': AP '" + name + "' has " + BssidText(ap, band));
  }
  return it->second;
}

std::map<std::string, std::size_t> ApsByName(const ApTable& aps) {
  std::map<std::string, std::size_t> by_name;
  for (std::size_t a = 0; a < aps.size(); ++a) by_name[aps[a].name] = a;
  return by_name;
}

Band BandField(const FieldContext& at, const std::string& text) {
  const auto band = ParseBand(text);
  if (!band) throw InputError(at.file, at.line, "band", "= '" + text + "': must be 2.4 or 5");
  return *band;
}

// Index of a row's location/point: the rows come in order, a new index is the next one.
std::size_t Index(const FieldContext& at, const char* field, const std::string& text,
                  std::vector<Point2d>* points, const Point2d& xy) {
  const long long value = io_detail::ParseInteger(at, field, text);
  if (value < 0) throw InputError(at.file, at.line, field, "= '" + text + "': must be >= 0");
  const auto index = static_cast<std::size_t>(value);
  if (index == points->size()) {
    points->push_back(xy);
  } else if (index + 1 != points->size()) {
    throw InputError(at.file, at.line, field,
                     "= '" + text + "': rows must come in order (next is " +
                         std::to_string(points->size()) + ")");
  } else if ((*points)[index] != xy) {
    throw InputError(at.file, at.line, "x_m",
                     "differs from the earlier rows of " + std::string(field) + " " + text);
  }
  return index;
}

}  // namespace

void WriteFingerprintCsv(std::ostream& out, const FingerprintDatabase& db, const ApTable& aps) {
  AUF_CHECK(db.ap_count() == aps.size())
      << db.ap_count() << " APs in the database, " << aps.size() << " in the table";
  out << "location,x_m,y_m,ap,bssid,band,rssi_dbm,provenance\n";
  for (std::size_t l = 0; l < db.location_count(); ++l) {
    const std::string where = std::to_string(l) + ',' + FormatDouble(db.locations_m()[l].x()) +
                              ',' + FormatDouble(db.locations_m()[l].y()) + ',';
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (!aps[a].HasBand(band)) continue;
        const double v = db.rssi_dbm(l, a, band);
        out << where << CsvField(aps[a].name) << ',' << BssidText(aps[a], band) << ','
            << BandName(band) << ',' << (std::isnan(v) ? std::string() : FormatDouble(v)) << ','
            << ProvenanceName(db.provenance(l, a, band)) << '\n';
      }
    }
  }
}

FingerprintDatabase ParseFingerprintCsv(std::string text, const std::string& label,
                                        const ApTable& aps) {
  const CsvRows csv =
      ReadRows(std::move(text), label,
               {"location", "x_m", "y_m", "ap", "bssid", "band", "rssi_dbm", "provenance"});
  const auto by_name = ApsByName(aps);
  std::vector<Point2d> locations;
  struct Value {
    std::size_t location, ap;
    Band band;
    double rssi;
    Provenance provenance;
  };
  std::vector<Value> values;
  for (const auto& [line, f] : csv.rows) {
    const FieldContext at{label, line};
    const Point2d xy(io_detail::ParseFiniteDouble(at, "x_m", f[1]),
                     io_detail::ParseFiniteDouble(at, "y_m", f[2]));
    const std::size_t l = Index(at, "location", f[0], &locations, xy);
    const Band band = BandField(at, f[5]);
    const std::size_t a = ApOf(at, by_name, aps, f[3], f[4], band);
    const auto provenance = ParseProvenance(f[7]);
    if (!provenance) throw InputError(label, line, "provenance", "= '" + f[7] + "': unknown");
    const double rssi = f[6].empty() ? std::nan("") : io_detail::ParseRssiDbm(at, "rssi_dbm", f[6]);
    if (std::isnan(rssi) != (*provenance == Provenance::kLost)) {
      throw InputError(label, line, "rssi_dbm",
                       "= '" + f[6] + "': empty exactly when the provenance is lost");
    }
    values.push_back({l, a, band, rssi, *provenance});
  }
  if (locations.empty()) throw InputError(label, 0, "", "no rows");
  FingerprintDatabase db(std::move(locations), aps.size());
  for (const Value& v : values) db.Set(v.location, v.ap, v.band, v.rssi, v.provenance);
  return db;
}

void WriteMapCsv(std::ostream& out, const FingerprintMap& map, const ApTable& aps) {
  AUF_CHECK(map.ap_count == aps.size())
      << map.ap_count << " APs in the map, " << aps.size() << " in the table";
  out << "point,x_m,y_m,region,ap,bssid,band,mean_dbm,variance_db2\n";
  for (std::size_t p = 0; p < map.points_m.size(); ++p) {
    const std::string where = std::to_string(p) + ',' + FormatDouble(map.points_m[p].x()) + ',' +
                              FormatDouble(map.points_m[p].y()) + ',' +
                              std::to_string(map.region[p]) + ',';
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (!aps[a].HasBand(band) || std::isnan(map.mean(p, a, band))) continue;
        out << where << CsvField(aps[a].name) << ',' << BssidText(aps[a], band) << ','
            << BandName(band) << ',' << FormatDouble(map.mean(p, a, band)) << ','
            << FormatDouble(map.variance(p, a, band)) << '\n';
      }
    }
  }
}

FingerprintMap ParseMapCsv(std::string text, const std::string& label, const ApTable& aps) {
  const CsvRows csv = ReadRows(
      std::move(text), label,
      {"point", "x_m", "y_m", "region", "ap", "bssid", "band", "mean_dbm", "variance_db2"});
  const auto by_name = ApsByName(aps);
  std::vector<Point2d> points;
  std::vector<int> regions;
  struct Value {
    std::size_t point, ap;
    Band band;
    double mean, variance;
  };
  std::vector<Value> values;
  for (const auto& [line, f] : csv.rows) {
    const FieldContext at{label, line};
    const Point2d xy(io_detail::ParseFiniteDouble(at, "x_m", f[1]),
                     io_detail::ParseFiniteDouble(at, "y_m", f[2]));
    const std::size_t before = points.size();
    const std::size_t p = Index(at, "point", f[0], &points, xy);
    const long long region = io_detail::ParseInteger(at, "region", f[3]);
    if (region < 0 || region > 1'000'000'000)
      throw InputError(label, line, "region", "= '" + f[3] + "': out of range");
    if (points.size() > before) {
      regions.push_back(static_cast<int>(region));
    } else if (regions[p] != region) {
      throw InputError(label, line, "region",
                       "= '" + f[3] + "': differs from the earlier rows of point " + f[0]);
    }
    const Band band = BandField(at, f[6]);
    const std::size_t a = ApOf(at, by_name, aps, f[4], f[5], band);
    const double variance = io_detail::ParseFiniteDouble(at, "variance_db2", f[8]);
    if (variance < 0)
      throw InputError(label, line, "variance_db2", "= '" + f[8] + "': must be >= 0");
    values.push_back({p, a, band, io_detail::ParseFiniteDouble(at, "mean_dbm", f[7]), variance});
  }
  if (points.empty()) throw InputError(label, 0, "", "no rows");
  FingerprintMap map(std::move(points), std::move(regions), aps.size());
  for (const Value& v : values) {
    map.mean_dbm[map.Offset(v.point, v.ap, v.band)] = v.mean;
    map.variance_db2[map.Offset(v.point, v.ap, v.band)] = v.variance;
  }
  return map;
}

nlohmann::json FingerprintDatabaseJson(const FingerprintDatabase& db, const ApTable& aps) {
  nlohmann::json locations = nlohmann::json::array(), values = nlohmann::json::array();
  for (std::size_t l = 0; l < db.location_count(); ++l) {
    locations.push_back({db.locations_m()[l].x(), db.locations_m()[l].y()});
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (!aps[a].HasBand(band)) continue;
        const double v = db.rssi_dbm(l, a, band);
        values.push_back({l, a, std::string(BandName(band)),
                          std::isnan(v) ? nlohmann::json() : nlohmann::json(v),
                          std::string(ProvenanceName(db.provenance(l, a, band)))});
      }
    }
  }
  return {{"locations", locations}, {"values", values}};
}

nlohmann::json FingerprintMapJson(const FingerprintMap& map, const ApTable& aps) {
  nlohmann::json points = nlohmann::json::array(), values = nlohmann::json::array();
  for (std::size_t p = 0; p < map.points_m.size(); ++p) {
    points.push_back({map.points_m[p].x(), map.points_m[p].y(), map.region[p]});
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (!aps[a].HasBand(band) || std::isnan(map.mean(p, a, band))) continue;
        values.push_back(
            {p, a, std::string(BandName(band)), map.mean(p, a, band), map.variance(p, a, band)});
      }
    }
  }
  return {{"points", points}, {"values", values}};
}

namespace {
nlohmann::json PointFeature(const Point2d& xy, nlohmann::json properties) {
  return {{"type", "Feature"},
          {"geometry", {{"type", "Point"}, {"coordinates", {xy.x(), xy.y()}}}},
          {"properties", std::move(properties)}};
}
nlohmann::json Collection(const std::string& name, nlohmann::json features) {
  return {{"type", "FeatureCollection"},
          {"name", name},
          {"auf_frame", "map frame, metres (x east, y north)"},
          {"features", std::move(features)}};
}
}  // namespace

nlohmann::json FingerprintMapGeoJson(const FingerprintMap& map, const ApTable& aps,
                                     const std::string& name) {
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t p = 0; p < map.points_m.size(); ++p) {
    nlohmann::json properties = {{"point", p}, {"region", map.region[p]}};
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (!aps[a].HasBand(band) || std::isnan(map.mean(p, a, band))) continue;
        const std::string key = aps[a].name + "@" + std::string(BandName(band));
        properties[key] = map.mean(p, a, band);
        properties[key + " var"] = map.variance(p, a, band);
      }
    }
    features.push_back(PointFeature(map.points_m[p], std::move(properties)));
  }
  return Collection(name, std::move(features));
}

nlohmann::json FingerprintDatabaseGeoJson(const FingerprintDatabase& db, const ApTable& aps,
                                          const std::string& name) {
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t l = 0; l < db.location_count(); ++l) {
    nlohmann::json properties = {{"location", l}};
    for (std::size_t a = 0; a < aps.size(); ++a) {
      for (const Band band : kBands) {
        if (!aps[a].HasBand(band)) continue;
        const std::string key = aps[a].name + "@" + std::string(BandName(band));
        const double v = db.rssi_dbm(l, a, band);
        properties[key] = std::isnan(v) ? nlohmann::json() : nlohmann::json(v);
        properties[key + " provenance"] = std::string(ProvenanceName(db.provenance(l, a, band)));
      }
    }
    features.push_back(PointFeature(db.locations_m()[l], std::move(properties)));
  }
  return Collection(name, std::move(features));
}

}  // namespace auf
