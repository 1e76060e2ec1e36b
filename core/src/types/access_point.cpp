#include "auf/core/types/access_point.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>

#include "auf/core/error.hpp"

namespace auf {

std::string_view BandName(Band band) { return band == Band::k2G4 ? "2.4" : "5"; }

std::optional<Band> ParseBand(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "2.4" || lower == "2.4ghz" || lower == "2g4" || lower == "2" || lower == "2g")
    return Band::k2G4;
  if (lower == "5" || lower == "5ghz" || lower == "5g" || lower == "5.0") return Band::k5G;
  return std::nullopt;
}

std::optional<Band> BandFromFrequencyMhz(double freq_mhz) {
  if (freq_mhz >= 2400.0 && freq_mhz <= 2500.0) return Band::k2G4;
  if (freq_mhz >= 4900.0 && freq_mhz <= 5900.0) return Band::k5G;
  return std::nullopt;
}

std::optional<Bssid> Bssid::Parse(std::string_view text) {
  if (text.size() != 17) return std::nullopt;
  const char separator = text[2];
  if (separator != ':' && separator != '-') return std::nullopt;
  std::uint64_t value = 0;
  for (int octet = 0; octet < 6; ++octet) {
    const std::size_t at = static_cast<std::size_t>(octet) * 3;
    if (octet < 5 && text[at + 2] != separator) return std::nullopt;
    for (int k = 0; k < 2; ++k) {
      const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[at + k])));
      int nibble = 0;
      if (c >= '0' && c <= '9') {
        nibble = c - '0';
      } else if (c >= 'a' && c <= 'f') {
        nibble = c - 'a' + 10;
      } else {
        return std::nullopt;
      }
      value = (value << 4) | static_cast<std::uint64_t>(nibble);
    }
  }
  return Bssid(value);
}

std::string Bssid::ToString() const {
  char text[18];
  std::snprintf(text, sizeof(text), "%02x:%02x:%02x:%02x:%02x:%02x", octet(0), octet(1), octet(2),
                octet(3), octet(4), octet(5));
  return text;
}

int ApTable::Add(AccessPoint ap) {
  if (!ap.HasBand(Band::k2G4) && !ap.HasBand(Band::k5G)) {
    throw ConfigError("access point '" + ap.name + "': has no BSSID on either band");
  }
  for (const AccessPoint& existing : aps_) {
    if (!ap.name.empty() && existing.name == ap.name) {
      throw ConfigError("access point name '" + ap.name + "' is used twice");
    }
  }
  for (Band band : kBands) {
    const auto& bssid = ap.bssid[BandIndex(band)];
    if (bssid && Find(*bssid)) {
      throw ConfigError("BSSID " + bssid->ToString() + " of access point '" + ap.name +
                        "' belongs to another access point already");
    }
  }
  if (ap.bssid[0] && ap.bssid[1] && *ap.bssid[0] == *ap.bssid[1]) {
    throw ConfigError("access point '" + ap.name + "': both bands have BSSID " +
                      ap.bssid[0]->ToString());
  }
  aps_.push_back(std::move(ap));
  return static_cast<int>(aps_.size()) - 1;
}

std::optional<std::pair<int, Band>> ApTable::Find(const Bssid& bssid) const {
  for (std::size_t i = 0; i < aps_.size(); ++i) {
    for (Band band : kBands) {
      const auto& own = aps_[i].bssid[BandIndex(band)];
      if (own && *own == bssid) return std::make_pair(static_cast<int>(i), band);
    }
  }
  return std::nullopt;
}

}  // namespace auf
