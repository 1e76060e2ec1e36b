#pragma once
/// \file
/// Grouping 2.4 GHz and 5 GHz radios (BSSIDs) into physical dual-band APs, so that lost-signal
/// recovery (AuF §IV-C) can use one band for the other.
///
/// No universal rule exists: each vendor derives its radios' MACs differently. The order is
///  1. an explicit pair table, when the user has one (confidence 1);
///  2. vendor MAC rules between a 2.4 and a 5 GHz radio: octets 2-5 equal and the last one offset
///     by one of `last_octet_offsets` (+1, +4, +8, +0x10, -0x10); or a single flipped bit in octet 3
///     or 4 (1-based); either one also with a per-SSID first octet (both locally administered,
///     differing only there);
///  3. each candidate is weighed by evidence from the scans: co-visibility (share of the scans of
///     the rarer radio that hear both) and the spatial RSSI correlation over the co-heard scans,
///     by whether the SSIDs agree, and by how many of the same vendor's (OUI's) candidates follow
///     the same rule. A candidate contradicted by the scans (low correlation or co-visibility with
///     enough samples) is rejected.
/// Radios then pair one to one, best confidence first. A radio left unpaired stays a single-band
/// AP: lost-signal recovery does not apply to it.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "auf/core/io/import_diagnostics.hpp"
#include "auf/core/io/scan_logs.hpp"

namespace auf {

struct PairingParams {
  std::vector<int> last_octet_offsets = {1, 4, 8, 16, -16};  ///< 5 GHz last octet minus 2.4's.
  bool flipped_bit_rule = true;          ///< One bit differs, in octet 3 or 4 (1-based).
  bool local_admin_first_octet = true;   ///< Allow a differing, locally administered first octet.
  double rule_prior = 0.6;               ///< Confidence of a MAC rule without evidence.
  std::size_t min_co_heard_scans = 5;    ///< Fewer co-heard scans: the MAC rule stands alone.
  /// With enough co-heard scans, a correlation below this rejects. Only anti- or uncorrelated
  /// radios: where an AP is far or the space open, its bands vary little and correlate weakly
  /// although always heard together (AuF 3F_square: r = 0.15 over 86 scans, co-visibility 1).
  double min_correlation = 0.0;
  std::size_t min_scans_for_co_visibility = 20;  ///< Both radios heard this often ...
  double min_co_visibility = 0.2;        ///< ... yet co-heard less than this share: rejected.
  double min_confidence = 0.5;           ///< Pairs below are not made.
};

enum class PairSource : std::uint8_t { kTable = 0, kMacRule = 1 };

struct BssidPair {
  int ap_2g4 = -1, ap_5g = -1;  ///< Indices of the two single-band APs in the log.
  Bssid bssid_2g4, bssid_5g;
  PairSource source = PairSource::kMacRule;
  std::string rule;             ///< "table", "last octet +0x10", "bit 4 of octet 3", "+ first octet".
  std::size_t scans_2g4 = 0, scans_5g = 0, co_heard_scans = 0;
  double co_visibility = std::numeric_limits<double>::quiet_NaN();  ///< co-heard / scans of the rarer.
  double correlation = std::numeric_limits<double>::quiet_NaN();    ///< Pearson r over co-heard scans.
  double confidence = 0.0;      ///< [0, 1].
};

struct PairingResult {
  std::vector<BssidPair> pairs;
  std::size_t radios_2g4 = 0, radios_5g = 0;  ///< Single-band radios considered.
  std::size_t candidates = 0;                 ///< MAC-rule candidates before matching.
  std::size_t rejected_by_scans = 0;          ///< Candidates the scans contradicted.
  std::vector<std::string> table_entries_not_found;
};

/// One row of a pair table: the 2.4 GHz and the 5 GHz radio, each by BSSID or by radio name.
struct PairTableEntry {
  std::string radio_2g4, radio_5g;
};
/// Reads a pair table CSV with a header. Recognised columns (case-insensitive): `bssid_24` /
/// `bssid_2g4` / `Attribute_2.4` and `bssid_5` / `bssid_5g` / `Attribute_5`, so auf's AP tables,
/// the AuF pair file and SODIndoorLoc's AP list read as they are. \throws IoError, InputError.
std::vector<PairTableEntry> ReadPairTableCsv(const std::filesystem::path& path);
std::vector<PairTableEntry> ParsePairTableCsv(std::string text, const std::string& label);

/// Finds the pairs among the log's single-band radios (dual-band APs are kept as they are).
/// MAC rules apply only to real BSSIDs (`log.real_bssids`).
PairingResult FindBssidPairs(const ScanLog& log, const std::vector<PairTableEntry>& table = {},
                             const PairingParams& params = {});
/// The log with each pair merged into one dual-band AP (named after its 2.4 GHz radio), the
/// readings re-indexed and moved to the band the pair gives them. Unpaired radios stay.
ScanLog ApplyBssidPairs(const ScanLog& log, const PairingResult& pairing);
/// Every dual-band AP split into its two radios (named by BSSID), so that pairing starts from the
/// BSSIDs alone, whatever the format's own pairing was.
ScanLog SplitIntoRadios(const ScanLog& log);
/// The table `auf pairs` prints: one line per pair, then the counts.
std::string FormatPairTable(const ScanLog& log, const PairingResult& pairing);

}  // namespace auf
