// Benchmark of signal recovery and the GP map (issue 7's scaling target): stages (a)-(d) on
// synthetic floors of 1, 2 and 4 tiles at a fixed scan density, where a tile is the peer
// generator's floor (40 x 19.2 m, four regions of 20 x 9.6 m, 1 000 scans on lanes 0.8 m apart,
// ten dual-band APs). A path-loss exponent of 4 (walls included) and the sensitivity make APs
// beyond about 30 m unheard, as in a real building, so once the floor is wider than that range a
// region fits a bounded number of APs and the work grows with the area. Prints time per stage,
// per tile and per fitted (region, AP, band) task, and the peak resident memory. Built with the tests, never run as a test:
// `build/tests/auf_bench_recovery` (one thread; `--benchmark_filter=/4` for the largest only).

#include <benchmark/benchmark.h>

#include <cmath>

#include "auf/core/process.hpp"
#include "auf/core/recovery/signal_recovery.hpp"
#include "auf/core/rng.hpp"

namespace {

using auf::Band;
using auf::Point2d;
namespace recovery = auf::recovery;

constexpr double kTileWidthM = 40.0, kTileHeightM = 19.2;

int RegionOf(const Point2d& p) {
  const int column = static_cast<int>(std::floor(p.x() / (kTileWidthM / 2)));
  return 2 * column + (p.y() < kTileHeightM / 2 ? 0 : 1);
}

// A floor of `tiles` tiles side by side: scans on lanes, APs spread over each tile, a smooth
// shadowing field per AP, 2 dB noise, random losses (20 % at 2.4 GHz, 6 % at 5 GHz), losses
// below sensitivity and 4 % outliers of 10-25 dB.
recovery::SignalRecoveryInput Floor(int tiles) {
  auf::Rng rng(7);
  recovery::SignalRecoveryInput input;
  std::vector<Point2d> scans;
  const double width = kTileWidthM * tiles;
  const int lanes = 24;
  const double step = width * lanes / (1000.0 * tiles);  // 1 000 scans per tile
  for (int lane = 0; lane < lanes; ++lane) {
    const double y = 0.4 + lane * 0.8;
    for (double s = 0.5 * step; s < width; s += step) scans.emplace_back(lane % 2 ? width - s : s, y);
  }
  const int ap_count = 10 * tiles;
  std::vector<Point2d> at;
  for (int a = 0; a < ap_count; ++a) {
    auf::AccessPoint ap;
    ap.name = "AP" + std::to_string(a);
    ap.bssid[0] = auf::Bssid(0x100 + 2 * static_cast<std::uint64_t>(a));
    ap.bssid[1] = auf::Bssid(0x101 + 2 * static_cast<std::uint64_t>(a));
    at.emplace_back(kTileWidthM * (a / 10) + rng.Uniform(2, kTileWidthM - 2), rng.Uniform(2, kTileHeightM - 2));
    ap.position_m = at.back();
    input.aps.Add(ap);
  }
  std::vector<std::array<double, 4>> phase(static_cast<std::size_t>(ap_count));
  for (auto& p : phase) {
    for (double& v : p) v = rng.Uniform(0, 6.28);
  }
  input.survey = auf::FingerprintDatabase(scans, static_cast<std::size_t>(ap_count));
  for (std::size_t i = 0; i < scans.size(); ++i) {
    input.region_of_location.push_back(RegionOf(scans[i]));
    for (int a = 0; a < ap_count; ++a) {
      const auto& ph = phase[static_cast<std::size_t>(a)];
      const Point2d& p = scans[i];
      const double d = std::max(1.0, std::hypot((p - at[static_cast<std::size_t>(a)]).norm(), 1.8));
      const double shadow = 3 * std::sin(p.x() / 2.7 + ph[0]) * std::cos(p.y() / 2.1 + ph[1]) +
                            2 * std::sin(p.x() / 5.3 + p.y() / 4.1 + ph[2]);
      for (const Band band : auf::kBands) {
        const bool g24 = band == Band::k2G4;
        const double clean = (g24 ? -35.0 : -42.0) - (g24 ? 40.0 : 43.0) * std::log10(d) + (g24 ? 1.0 : 0.8) * shadow;
        if (clean + rng.Normal(0, 2) < (g24 ? -95.0 : -92.0) || rng.Bernoulli(g24 ? 0.20 : 0.06)) continue;  // lost
        double v = std::round(clean + rng.Normal(0, 2));
        if (rng.Bernoulli(0.04)) v += (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(10, 25);
        input.survey.Set(i, static_cast<std::size_t>(a), band, v, auf::Provenance::kMeasured);
      }
    }
  }
  for (double x = 0.4; x < width; x += 0.8) {
    for (double y = 0.4; y < kTileHeightM; y += 0.8) {
      input.grid_m.emplace_back(x, y);
      input.region_of_grid.push_back(RegionOf(input.grid_m.back()));
    }
  }
  return input;
}

void BM_RecoverSignals(benchmark::State& state) {
  const int tiles = static_cast<int>(state.range(0));
  const recovery::SignalRecoveryInput input = Floor(tiles);
  recovery::SignalRecoveryParams params;
  params.threads = static_cast<int>(state.range(1));
  recovery::StageTimes times;
  double fitted = 0;
  for (auto _ : state) {
    const recovery::SignalRecoveryResult result = recovery::RecoverSignals(input, params);
    times = result.times;
    fitted = 0;
    for (const recovery::DetectionTask& task : result.detection) fitted += task.detection.tested ? 1 : 0;
    benchmark::DoNotOptimize(result.map.mean_dbm.data());
  }
  const double total = times.recovery_s() + times.map_s;
  state.counters["scans"] = static_cast<double>(input.survey.location_count());
  state.counters["a_svr_s"] = times.lost_s;
  state.counters["b_detect_s"] = times.detect_s;
  state.counters["d_map_s"] = times.map_s;
  state.counters["a_to_d_s"] = total;
  state.counters["s_per_tile"] = total / tiles;
  state.counters["fitted_tasks"] = fitted;
  state.counters["ms_per_fitted_task"] = fitted > 0 ? 1e3 * (times.detect_s + times.map_s) / fitted : 0.0;
  state.counters["peak_rss_mb"] = auf::PeakResidentMegabytes();
}
BENCHMARK(BM_RecoverSignals)
    ->ArgNames({"tiles", "threads"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({4, 1})
    ->Args({4, 2})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  auf::KeepLargeBuffersOnHeap();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
