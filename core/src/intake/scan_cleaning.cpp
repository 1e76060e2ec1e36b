#include "auf/core/intake/scan_cleaning.hpp"

#include <map>
#include <set>
#include <tuple>

namespace auf {

namespace {

void Count(ImportDiagnostics* diagnostics, const char* reason, std::size_t count) {
  if (diagnostics && count > 0) diagnostics->Exclude(reason, count);
}

// Radios whose BSSID is locally administered and has no vendor family in the log.
std::vector<bool> LoneLocalRadios(const ApTable& aps) {
  std::map<std::uint32_t, std::vector<int>> by_middle;  // octets 2-5 -> last octets
  auto middle = [](const Bssid& b) {
    return (static_cast<std::uint32_t>(b.octet(1)) << 24) |
           (static_cast<std::uint32_t>(b.octet(2)) << 16) |
           (static_cast<std::uint32_t>(b.octet(3)) << 8) | b.octet(4);
  };
  for (const AccessPoint& ap : aps.aps()) {
    for (const auto& b : ap.bssid) {
      if (b) by_middle[middle(*b)].push_back(b->octet(5));
    }
  }
  std::vector<bool> lone(aps.size(), false);
  for (std::size_t a = 0; a < aps.size(); ++a) {
    bool local = false, family = false;
    for (const auto& b : aps[a].bssid) {
      if (!b || !(b->octet(0) & 0x02)) continue;
      local = true;
      int relatives = 0;
      for (const int last : by_middle[middle(*b)])
        relatives += std::abs(last - b->octet(5)) <= 16 ? 1 : 0;
      family = family || relatives > 1;  // itself and at least one other
    }
    lone[a] = local && !family;
  }
  return lone;
}

}  // namespace

void CleanScanLog(ScanLog* log, const CleaningParams& params, ImportDiagnostics* diagnostics) {
  const bool floors = !log->floor_of_scan.empty();
  if (params.drop_duplicate_timestamps) {
    std::set<std::tuple<double, double, double>> seen;
    std::vector<Scan> kept;
    std::vector<std::string> kept_floors;
    std::size_t dropped = 0;
    for (std::size_t i = 0; i < log->scans.size(); ++i) {
      const Scan& scan = log->scans[i];
      if (!seen.emplace(scan.t_s, scan.pose_in_map.position_m.x(), scan.pose_in_map.position_m.y()).second) {
        ++dropped;
        continue;
      }
      kept.push_back(std::move(log->scans[i]));
      if (floors) kept_floors.push_back(std::move(log->floor_of_scan[i]));
    }
    log->scans = std::move(kept);
    log->floor_of_scan = std::move(kept_floors);
    Count(diagnostics, "duplicate_timestamp.scans", dropped);
  }
  if (params.exclude_locally_administered && log->real_bssids) {
    const std::vector<bool> lone = LoneLocalRadios(log->aps);
    std::size_t radios = 0, readings = 0;
    for (const bool l : lone) radios += l ? 1 : 0;
    for (Scan& scan : log->scans) {
      readings += std::erase_if(
          scan.readings, [&](const Reading& r) { return lone[static_cast<std::size_t>(r.ap)]; });
    }
    Count(diagnostics, "locally_administered_bssid.radios", radios);
    Count(diagnostics, "locally_administered_bssid.readings", readings);
  }
  if (params.stale_repeat_scans >= 2) {
    // Runs of one radio's equal value over consecutive scans, as (scan, reading) lists.
    struct Open {
      std::size_t run = 0, last_scan = 0;
      double value = 0;
    };
    std::map<std::pair<int, int>, Open> open;
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> members;
    for (std::size_t s = 0; s < log->scans.size(); ++s) {
      for (std::size_t k = 0; k < log->scans[s].readings.size(); ++k) {
        const Reading& r = log->scans[s].readings[k];
        if (!r.rssi_dbm) continue;
        const std::pair<int, int> key{r.ap, BandIndex(r.band)};
        auto it = open.find(key);
        if (it == open.end() || it->second.value != *r.rssi_dbm || it->second.last_scan + 1 != s) {
          it = open.insert_or_assign(key, Open{members.size(), s, *r.rssi_dbm}).first;
          members.emplace_back();
        }
        it->second.last_scan = s;
        members[it->second.run].emplace_back(s, k);
      }
    }
    std::vector<std::vector<bool>> drop(log->scans.size());
    for (std::size_t s = 0; s < log->scans.size(); ++s)
      drop[s].assign(log->scans[s].readings.size(), false);
    std::size_t dropped = 0;
    for (const auto& run : members) {
      if (run.size() < params.stale_repeat_scans) continue;
      const double moved = DistanceM(log->scans[run.front().first].pose_in_map.position_m,
                                     log->scans[run.back().first].pose_in_map.position_m);
      if (moved < params.stale_min_move_m) continue;
      for (std::size_t m = 1; m < run.size(); ++m) {
        drop[run[m].first][run[m].second] = true;
        ++dropped;
      }
    }
    for (std::size_t s = 0; s < log->scans.size(); ++s) {
      std::vector<Reading> kept;
      for (std::size_t k = 0; k < log->scans[s].readings.size(); ++k) {
        if (!drop[s][k]) kept.push_back(log->scans[s].readings[k]);
      }
      log->scans[s].readings = std::move(kept);
    }
    Count(diagnostics, "stale_reading.readings", dropped);
  }
}

}  // namespace auf
