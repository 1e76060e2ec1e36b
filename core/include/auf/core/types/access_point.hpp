#pragma once
/// \file
/// Physical WiFi access points. One physical AP carries one radio (one BSSID) per band; a
/// single-band AP has only one of them. Scans refer to APs by index into an ApTable.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf {

/// WiFi band. Only 2.4 and 5 GHz are modelled (the AuF paper's dual-band APs).
enum class Band : std::uint8_t { k2G4 = 0, k5G = 1 };
inline constexpr std::array<Band, 2> kBands = {Band::k2G4, Band::k5G};
inline constexpr int kBandCount = 2;
inline constexpr int BandIndex(Band band) { return static_cast<int>(band); }
/// "2.4" or "5".
std::string_view BandName(Band band);
/// Parses "2.4", "2.4GHz", "2g4", "2" / "5", "5GHz", "5g" (case-insensitive); nullopt otherwise.
std::optional<Band> ParseBand(std::string_view text);
/// Band of a channel centre frequency: 2400-2500 MHz -> 2.4, 4900-5900 MHz -> 5, else nullopt.
std::optional<Band> BandFromFrequencyMhz(double freq_mhz);

/// A 48-bit MAC address used as BSSID.
class Bssid {
 public:
  constexpr Bssid() = default;
  constexpr explicit Bssid(std::uint64_t value) : value_(value & 0xffffffffffffull) {}
  /// Parses "aa:bb:cc:dd:ee:ff" or "aa-bb-cc-dd-ee-ff" (either case); nullopt if malformed.
  static std::optional<Bssid> Parse(std::string_view text);
  /// Lower-case colon form "aa:bb:cc:dd:ee:ff".
  std::string ToString() const;
  constexpr std::uint64_t value() const { return value_; }
  /// Octet i (0 = first printed).
  constexpr std::uint8_t octet(int i) const {
    return static_cast<std::uint8_t>(value_ >> (8 * (5 - i)));
  }
  constexpr auto operator<=>(const Bssid&) const = default;

 private:
  std::uint64_t value_ = 0;
};

/// One physical access point.
struct AccessPoint {
  std::string name;                                  ///< Unique within its table, e.g. "3F-AP07".
  std::string ssid;                                  ///< Network name; may be empty.
  std::array<std::optional<Bssid>, kBandCount> bssid;  ///< Per band; nullopt = no radio.
  std::optional<Point2d> position_m;                 ///< Map-frame position if known.
  std::optional<double> height_m;                    ///< Mounting height above floor if known.

  bool HasBand(Band band) const { return bssid[BandIndex(band)].has_value(); }
  bool IsDualBand() const { return HasBand(Band::k2G4) && HasBand(Band::k5G); }
  bool operator==(const AccessPoint&) const = default;
};

/// The APs of one site, addressed by index. BSSIDs are unique across the table.
class ApTable {
 public:
  /// Appends an AP. \throws ConfigError if the name or one of its BSSIDs is already present,
  /// or if it has no BSSID at all.
  int Add(AccessPoint ap);
  std::size_t size() const { return aps_.size(); }
  bool empty() const { return aps_.empty(); }
  const AccessPoint& operator[](std::size_t i) const { return aps_[i]; }
  const std::vector<AccessPoint>& aps() const { return aps_; }
  /// Index and band of the radio with this BSSID, or nullopt.
  std::optional<std::pair<int, Band>> Find(const Bssid& bssid) const;
  bool operator==(const ApTable&) const = default;

 private:
  std::vector<AccessPoint> aps_;
};

}  // namespace auf
