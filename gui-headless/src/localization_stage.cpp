#include "localization_stage.hpp"

#include <cmath>

#include "auf/core/statistics.hpp"

namespace auf::gui {

std::vector<Localized> LocalizeWalks(const OccupancyGrid* walls, const std::vector<robot::TestWalk>& walks,
                                     const std::vector<std::pair<std::string, const FingerprintMap*>>& maps,
                                     std::size_t ap_count, const localization::LocalizerParams& localizer_params,
                                     const localization::ParticleFilterParams& particle_filter, Rng rng,
                                     bool filter, bool odometry) {
  std::vector<std::vector<localization::Observation>> observations(walks.size());
  std::vector<std::vector<double>> times(walks.size());
  std::vector<std::vector<Point2d>> displacements(walks.size());
  std::vector<Point2d> truth;
  for (std::size_t w = 0; w < walks.size(); ++w) {
    for (const Scan& scan : walks[w].scans) {
      observations[w].push_back(localization::ObservationOf(scan, ap_count));
      times[w].push_back(scan.t_s);
      // The move since the walk's previous scan (truth.back() is that scan's pose).
      displacements[w].push_back(displacements[w].empty() ? Point2d(Point2d::Zero())
                                                          : Point2d(scan.pose_in_map.position_m - truth.back()));
      truth.push_back(scan.pose_in_map.position_m);
    }
  }
  std::vector<Localized> out;
  if (truth.empty()) return out;
  for (const auto& [database, map] : maps) {
    const localization::FingerprintLocalizer localizer(*map, localizer_params);
    const localization::ParticleFilter particles(localizer, walls, particle_filter);
    const std::size_t first = out.size();
    for (const char* algorithm : {"knn", "bayes", "knn_pf", "bayes_pf"}) {
      if (filter || std::string_view(algorithm).find("_pf") == std::string_view::npos) {
        out.push_back({database, algorithm, {}, truth, {}, {}});
      }
    }
    for (std::size_t w = 0; w < walks.size(); ++w) {
      auto append = [&](std::size_t k, const std::vector<Point2d>& points) {
        out[first + k].estimate_m.insert(out[first + k].estimate_m.end(), points.begin(), points.end());
      };
      const std::string walk = "/walk" + std::to_string(w);
      std::vector<localization::Observation> scans = observations[w];
      if (localizer_params.calibrate_walk_offset) {
        const double offset_db = localizer.DeviceOffsetDb(scans);
        scans = localization::WithoutOffset(std::move(scans), offset_db);
        for (std::size_t k = first; k < out.size(); ++k) out[k].device_offset_db.push_back(offset_db);
      }
      append(0, localizer.Knn(scans));
      append(1, localizer.Bayes(scans));
      if (!filter) continue;
      const std::vector<Point2d>* moves = odometry ? &displacements[w] : nullptr;
      append(2, particles.Track(scans, times[w], localization::PfLikelihood::kKnn, rng.Fork(database + walk + "/knn"), moves));
      append(3, particles.Track(scans, times[w], localization::PfLikelihood::kBayes, rng.Fork(database + walk + "/bayes"), moves));
    }
    for (std::size_t k = first; k < out.size(); ++k) {
      for (std::size_t i = 0; i < truth.size(); ++i) out[k].errors_m.push_back((out[k].estimate_m[i] - truth[i]).norm());
    }
  }
  return out;
}

void RecordLocalization(RunWriter& writer, const std::string& floor, const Localized& l) {
  const ErrorSummary s = SummarizeErrors(l.errors_m);
  const std::string prefix = "localization." + floor + "." + l.database + "." + l.algorithm;
  Metrics& metrics = writer.metrics();
  metrics.Set(prefix + ".mean_m", s.mean_m);
  metrics.Set(prefix + ".median_m", s.median_m);
  metrics.Set(prefix + ".p75_m", s.p75_m);  // the IPIN convention, for public benchmarks
  metrics.Set(prefix + ".p80_m", s.p80_m);
  metrics.Set(prefix + ".p95_m", s.p95_m);
  metrics.Set(prefix + ".max_m", s.max_m);
  writer.database().WriteErrorSamples({floor, l.database, l.algorithm, l.errors_m});
  if (!l.device_offset_db.empty()) {
    double sum = 0;
    for (const double d : l.device_offset_db) sum += d;
    metrics.Set("localization." + floor + "." + l.database + ".device_offset_db", sum / static_cast<double>(l.device_offset_db.size()));
  }
}

nlohmann::json ErrorMapJson(const Localized& l) {
  nlohmann::json t = nlohmann::json::array(), e = nlohmann::json::array();
  auto round = [](double v) { return std::round(v * 100) / 100; };
  for (std::size_t i = 0; i < l.truth_m.size() && i < l.estimate_m.size(); ++i) {
    t.push_back({round(l.truth_m[i].x()), round(l.truth_m[i].y())});
    e.push_back({round(l.estimate_m[i].x()), round(l.estimate_m[i].y())});
  }
  return {{"database", l.database}, {"algorithm", l.algorithm}, {"truth_m", t}, {"estimate_m", e}};
}

}  // namespace auf::gui
