#include "auf/gui/recover_command.hpp"

#include <chrono>
#include <cmath>

#include "auf/core/error.hpp"
#include "auf/core/io/atomic_file.hpp"
#include "auf/core/io/peer_csv.hpp"
#include "auf/core/process.hpp"

namespace auf::gui {

namespace {

using Clock = std::chrono::steady_clock;

struct Rmse {
  double squared = 0;
  std::size_t count = 0;
  void Add(double error) {
    squared += error * error;
    ++count;
  }
  nlohmann::json Json() const {
    return {{"count", count}, {"rmse_vs_clean", count ? nlohmann::json(std::sqrt(squared / static_cast<double>(count)))
                                                      : nlohmann::json(nullptr)}};
  }
};

struct Confusion {
  std::size_t tp = 0, fp = 0, fn = 0;
  nlohmann::json Json() const {
    const double precision = tp + fp ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 1.0;
    const double recall = tp + fn ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 1.0;
    return {{"tp", tp}, {"fp", fp}, {"fn", fn}, {"precision", precision}, {"recall", recall}};
  }
};

nlohmann::json Quality(const PeerScans& scans, const recovery::SignalRecoveryResult& r, const PeerTruth& truth) {
  const FingerprintDatabase& survey = scans.database;
  Rmse lost_after_a, lost_final;
  Confusion measured;
  Rmse abnormal_recovered;
  for (std::size_t i = 0; i < survey.location_count(); ++i) {
    for (std::size_t a = 0; a < survey.ap_count(); ++a) {
      const auto it = truth.survey.find({scans.scan_ids[i], static_cast<int>(a)});
      if (it == truth.survey.end()) continue;
      for (const Band band : kBands) {
        const int b = BandIndex(band);
        const double clean = it->second.clean_dbm[b];
        if (r.after_lost.provenance(i, a, band) == Provenance::kRecoveredDualBand) {
          lost_after_a.Add(r.after_lost.rssi_dbm(i, a, band) - clean);
          lost_final.Add(r.recovered.rssi_dbm(i, a, band) - clean);
        }
        if (survey.provenance(i, a, band) == Provenance::kMeasured) {
          const bool flagged = FlaggedAbnormal(r.recovered.provenance(i, a, band));
          const bool outlier = it->second.outlier_db[b] != 0;
          measured.tp += flagged && outlier;
          measured.fp += flagged && !outlier;
          measured.fn += !flagged && outlier;
          if (flagged && outlier) abnormal_recovered.Add(r.recovered.rssi_dbm(i, a, band) - clean);
        }
      }
    }
  }
  // The map against the noise-free field at the same grid points.
  std::map<std::tuple<long, long, int>, const PeerGridTruth*> grid_truth;
  auto key = [](const Point2d& p, int ap) {
    return std::tuple<long, long, int>{std::lround(p.x() * 1000), std::lround(p.y() * 1000), ap};
  };
  for (const PeerGridTruth& g : truth.grid) grid_truth[key(g.point_m, g.ap)] = &g;
  nlohmann::json map;
  for (const Band band : kBands) {
    Rmse rmse;
    std::size_t within = 0;
    for (std::size_t g = 0; g < r.map.points_m.size(); ++g) {
      for (std::size_t a = 0; a < r.map.ap_count; ++a) {
        const auto it = grid_truth.find(key(r.map.points_m[g], static_cast<int>(a)));
        if (it == grid_truth.end()) continue;
        const double e = r.map.mean(g, a, band) - it->second->clean_dbm[BandIndex(band)];
        rmse.Add(e);
        within += std::abs(e) <= 1.96 * std::sqrt(r.map.variance(g, a, band));
      }
    }
    nlohmann::json j = rmse.Json();
    j["frac_within_1.96sd"] = rmse.count ? static_cast<double>(within) / static_cast<double>(rmse.count) : 0.0;
    map[band == Band::k2G4 ? "24" : "5"] = j;
  }
  return {{"a_lost_recovery", {{"all", lost_after_a.Json()}}},
          {"a_lost_recovery_final_db", {{"all", lost_final.Json()}}},
          {"b_detection_measured_cells", measured.Json()},
          {"c_abnormal_recovery", abnormal_recovered.Json()},
          {"d_map", map}};
}

}  // namespace

PeerRecoverResult RunPeerRecover(const PeerRecoverRequest& request) {
  const auto start = Clock::now();
  const std::filesystem::path& dir = request.data_dir;
  const PeerFloor floor = ReadPeerFloor(dir / "floor.json");
  const PeerScans scans = ReadPeerScans(dir / "scans.csv", false);
  recovery::SignalRecoveryInput input;
  input.survey = scans.database;
  for (const Point2d& p : scans.database.locations_m()) input.region_of_location.push_back(floor.RegionOf(p));
  input.aps = PeerApTable(floor, scans.database.ap_count());
  if (request.use_previous && std::filesystem::exists(dir / "prev_scans.csv")) {
    PeerScans previous = ReadPeerScans(dir / "prev_scans.csv", true);
    if (previous.database.ap_count() != scans.database.ap_count()) {
      throw InputError((dir / "prev_scans.csv").string(), 0, "ap_id",
                       "lists " + std::to_string(previous.database.ap_count()) + " APs, scans.csv " +
                           std::to_string(scans.database.ap_count()));
    }
    input.previous = std::move(previous.database);
  }
  input.grid_m = floor.GridPoints();
  for (const Point2d& p : input.grid_m) input.region_of_grid.push_back(floor.RegionOf(p));
  const double load_s = std::chrono::duration<double>(Clock::now() - start).count();

  PeerRecoverResult out;
  out.recovery = recovery::RecoverSignals(input, request.params);
  const recovery::StageTimes& t = out.recovery.times;
  out.timings = {{"timings_s",
                  {{"load", load_s},
                   {"a_svr", t.lost_s},
                   {"b_gp_detect", t.detect_s},
                   {"c_prev_recovery", t.abnormal_recovery_s},
                   {"signal_recovery_abc", t.recovery_s()},
                   {"d_gp_map", t.map_s},
                   {"a_to_d", t.recovery_s() + t.map_s}}},
                 {"threads", request.params.threads},
                 {"peak_rss_mb", PeakResidentMegabytes()},
                 {"counts",
                  {{"scans", scans.database.location_count()},
                   {"aps", scans.database.ap_count()},
                   {"detect_tasks", out.recovery.detection.size()},
                   {"recovered_svr", out.recovery.lost.recovered},
                   {"filled_weak", out.recovery.lost.filled_weak},
                   {"abnormal_prev", out.recovery.recovered.Count(Provenance::kRecoveredFromPrevious)},
                   {"abnormal_gp_fallback", out.recovery.recovered.Count(Provenance::kPredictedByGp)}}}};
  if (std::filesystem::exists(dir / "truth.csv") && std::filesystem::exists(dir / "truth_grid.csv")) {
    out.quality = Quality(scans, out.recovery, ReadPeerTruth(dir / "truth.csv", dir / "truth_grid.csv"));
  }
  if (request.out_dir) {
    std::filesystem::create_directories(*request.out_dir);
    WritePeerScans(*request.out_dir / "stage_a_db.csv", scans, out.recovery.after_lost);
    WritePeerScans(*request.out_dir / "recovered_db.csv", scans, out.recovery.recovered);
    WritePeerGpMap(*request.out_dir / "gp_map.csv", out.recovery.map);
    WriteFileAtomically(*request.out_dir / "timings.json", out.timings.dump(1) + "\n");
    if (out.quality) WriteFileAtomically(*request.out_dir / "quality.json", out.quality->dump(1) + "\n");
  }
  return out;
}

}  // namespace auf::gui
