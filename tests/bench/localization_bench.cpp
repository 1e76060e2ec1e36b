// Benchmarks of localization (issue 8's speed targets): 10 000 scans against a 3 000-point map
// with 40 AP-bands by Bayes and by KNN (target: <= 1 s each), and the particle filter with 2 000
// particles (target: >= 500 scans/s); and a 200-scan walk's phone offset. Built with the tests,
// never run as a test: `build/tests/auf_bench_localization` (one thread: OPENBLAS_NUM_THREADS=1).

#include <benchmark/benchmark.h>

#include <cmath>

#include "auf/core/localization/fingerprint_localizer.hpp"
#include "auf/core/localization/particle_filter.hpp"
#include "auf/core/rng.hpp"

namespace {

using auf::Band;
using auf::Point2d;
namespace loc = auf::localization;

// 20 dual-band APs over a 60 x 40 m floor with 3 000 grid points at 0.8 m.
const auf::FingerprintMap& Map() {
  static const auf::FingerprintMap map = [] {
    std::vector<Point2d> points;
    for (int x = 0; x < 75 && points.size() < 3000; ++x) {
      for (int y = 0; y < 40 && points.size() < 3000; ++y) points.emplace_back(0.8 * x, 0.8 * y);
    }
    auf::FingerprintMap m(points, std::vector<int>(points.size(), 1), 20);
    auf::Rng rng(1);
    std::vector<Point2d> aps;
    for (int a = 0; a < 20; ++a) aps.emplace_back(rng.Uniform(0, 60), rng.Uniform(0, 32));
    for (std::size_t g = 0; g < points.size(); ++g) {
      for (std::size_t a = 0; a < 20; ++a) {
        for (const Band band : auf::kBands) {
          const double d = std::max(1.0, (points[g] - aps[a]).norm());
          m.mean_dbm[m.Offset(g, a, band)] = std::max(-100.0, (band == Band::k2G4 ? -35.0 : -42.0) - 30.0 * std::log10(d));
          m.variance_db2[m.Offset(g, a, band)] = 12.0;
        }
      }
    }
    return m;
  }();
  return map;
}

std::vector<loc::Observation> Scans(int count) {
  const auf::FingerprintMap& map = Map();
  auf::Rng rng(2);
  std::vector<loc::Observation> out;
  for (int i = 0; i < count; ++i) {
    const auto g = static_cast<std::size_t>(rng.Uniform(0, 2999.99));
    loc::Observation o(40);
    for (Eigen::Index s = 0; s < 40; ++s) {
      const double mu = map.mean_dbm[g * 40 + static_cast<std::size_t>(s)] + rng.Normal(0, 3);
      o(s) = mu < -92 ? std::numeric_limits<double>::quiet_NaN() : mu;
    }
    out.push_back(o);
  }
  return out;
}

void BM_Bayes10000(benchmark::State& state) {
  const loc::FingerprintLocalizer localizer(Map(), loc::LocalizerParams{});
  const std::vector<loc::Observation> scans = Scans(10000);
  for (auto _ : state) benchmark::DoNotOptimize(localizer.Bayes(scans));
  state.counters["scans_per_s"] = benchmark::Counter(10000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Bayes10000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Knn10000(benchmark::State& state) {
  const loc::FingerprintLocalizer localizer(Map(), loc::LocalizerParams{});
  const std::vector<loc::Observation> scans = Scans(10000);
  for (auto _ : state) benchmark::DoNotOptimize(localizer.Knn(scans));
  state.counters["scans_per_s"] = benchmark::Counter(10000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Knn10000)->Unit(benchmark::kMillisecond)->UseRealTime();

// A walk's phone offset (LocalizerParams::calibrate_walk_offset), 200 scans against the map.
void BM_DeviceOffset200(benchmark::State& state) {
  const loc::FingerprintLocalizer localizer(Map(), loc::LocalizerParams{});
  std::vector<loc::Observation> walk = Scans(200);
  for (loc::Observation& o : walk) o.array() -= 3.0;
  double found = 0;
  for (auto _ : state) benchmark::DoNotOptimize(found = localizer.DeviceOffsetDb(walk));
  state.counters["offset_db"] = found;
}
BENCHMARK(BM_DeviceOffset200)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ParticleFilter2000(benchmark::State& state) {
  const loc::FingerprintLocalizer localizer(Map(), loc::LocalizerParams{});
  const std::vector<loc::Observation> walk = Scans(200);
  std::vector<double> t;
  for (int k = 0; k < 200; ++k) t.push_back(2.5 * k);
  loc::ParticleFilterParams params;
  params.particles = 2000;
  const loc::ParticleFilter filter(localizer, nullptr, params);
  for (auto _ : state) benchmark::DoNotOptimize(filter.Track(walk, t, loc::PfLikelihood::kBayes, auf::Rng(3)));
  state.counters["scans_per_s"] = benchmark::Counter(200.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParticleFilter2000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
