// Benchmarks of the foundation's I/O and world generation. Built with the tests, never run as
// a test: `build/tests/auf_bench_io`.

#include <benchmark/benchmark.h>

#include <sstream>

#include "auf/core/io/scan_logs.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/core/rng.hpp"
#include "auf/robot/world/ap_placement.hpp"

namespace {

std::string SyntheticScanLog(int scans, int aps) {
  std::ostringstream out;
  out << "t_s,x_m,y_m,bssid,band,rssi_dbm\n";
  auf::Rng rng(1);
  for (int s = 0; s < scans; ++s) {
    for (int a = 0; a < aps; ++a) {
      for (int band = 0; band < 2; ++band) {
        const auf::Bssid bssid(0xd494e8000000ull + static_cast<unsigned>(a) * 0x20 + band * 0x10);
        out << s * 3 << "," << 0.5 * s << ",1.5," << bssid.ToString() << "," << (band ? "5" : "2.4") << ",";
        if (!rng.Bernoulli(0.2)) out << -40 - rng.UniformInt(0, 50);
        out << "\n";
      }
    }
  }
  return out.str();
}

void BM_ParseScanLogCsv(benchmark::State& state) {
  const std::string text = SyntheticScanLog(static_cast<int>(state.range(0)), 20);
  for (auto _ : state) {
    benchmark::DoNotOptimize(auf::ParseScanLogCsv(text, "bench.csv"));
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
  state.counters["readings"] = static_cast<double>(state.range(0) * 40);
}
BENCHMARK(BM_ParseScanLogCsv)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_GenerateDefaultFloor(benchmark::State& state) {
  const auf::ScenarioParams scenario = auf::DefaultScenario();
  const auf::FloorSpec& spec = scenario.floors[static_cast<std::size_t>(state.range(0))];
  for (auto _ : state) {
    auf::Rng rng(1);
    benchmark::DoNotOptimize(auf::robot::GenerateFloor(spec, 0, rng));
  }
}
BENCHMARK(BM_GenerateDefaultFloor)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
