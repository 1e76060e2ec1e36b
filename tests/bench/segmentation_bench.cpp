// Benchmarks of AuF's initialization: the free-space image and the whole segmentation on the real
// maps of ../shared/data/maps (ipa office_g is the 4.7 Mpx case the MAORIS reference could not
// finish), and map discovery on the default floors. Built with the tests, never run as a test:
// `build/tests/auf_bench_segmentation` (one thread: OpenCV's parallel loops are switched off;
// peak memory is printed as max_rss_mb). The segmentation benchmarks run every bare ipa map.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>

#include <filesystem>
#include <opencv2/core/utility.hpp>

#include "auf/core/io/map_io.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/core/process.hpp"
#include "auf/core/rng.hpp"
#include "auf/robot/map_discovery/discovery.hpp"
#include "auf/robot/segmentation/free_space.hpp"
#include "auf/robot/segmentation/maoris.hpp"
#include "auf/robot/world/ap_placement.hpp"

namespace {

namespace fs = std::filesystem;

// The speed targets are for one thread.
const bool kOneThread = [] {
  cv::setNumThreads(1);
  return true;
}();

const fs::path kMaps = fs::path(AUF_SHARED_DATA_DIR) / "maps" / "ipa";

auf::OccupancyGrid ReadIpaMap(const std::string& name) {
  auf::RosMapMetadata metadata;
  metadata.image = kMaps / (name + ".png");
  metadata.resolution_m = 0.05;
  metadata.free_thresh = 5.5 / 255.0;  // gray >= 250 free, as `auf segment`
  return auf::ReadMapImage(metadata);
}

void BM_Segmentation(benchmark::State& state, const std::string& name) {
  if (!fs::exists(kMaps / (name + ".png"))) {
    state.SkipWithError("../shared/data/maps is absent");
    return;
  }
  const auf::OccupancyGrid map = ReadIpaMap(name);
  // The first call in a process, as `auf segment` makes it (its buffers are fresh pages); the
  // iterations after it reuse the allocator's memory.
  // Regions only, as `auf segment`, `plan` and `segment-eval` ask (the pipeline also keeps the
  // stage layers for its figures: BM_SegmentationAllLayers).
  const auto layers = auf::robot::SegmentationLayers::kRegionsOnly;
  const auto start = std::chrono::steady_clock::now();
  int regions = auf::robot::SegmentMap(map, {}, layers).region_count;
  state.counters["first_call_ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (auto _ : state) regions = auf::robot::SegmentMap(map, {}, layers).region_count;
  state.counters["regions"] = regions;
  state.counters["megapixels"] = static_cast<double>(map.cells().size()) / 1e6;
  state.counters["max_rss_mb"] = auf::PeakResidentMegabytes();
}

void BM_SegmentationAllLayers(benchmark::State& state, const std::string& name) {
  if (!fs::exists(kMaps / (name + ".png"))) {
    state.SkipWithError("../shared/data/maps is absent");
    return;
  }
  const auf::OccupancyGrid map = ReadIpaMap(name);
  for (auto _ : state) benchmark::DoNotOptimize(auf::robot::SegmentMap(map).region_count);
  state.counters["max_rss_mb"] = auf::PeakResidentMegabytes();
}

void BM_FreeSpaceImage(benchmark::State& state, const std::string& name) {
  if (!fs::exists(kMaps / (name + ".png"))) {
    state.SkipWithError("../shared/data/maps is absent");
    return;
  }
  const auf::OccupancyGrid map = ReadIpaMap(name);
  for (auto _ : state) benchmark::DoNotOptimize(auf::robot::ComputeFreeSpaceImage(map));
  state.counters["max_rss_mb"] = auf::PeakResidentMegabytes();
}

// Discovery of a default floor: wall time of the simulation, and the quality figures the issue
// asks for (simulated exploration time, cell accuracies, pose error), per exploration seed. One
// run decides little: a single false match or drift sets a run's wall figure, so the defaults
// are judged on the seeds together (1-8; 7, 11 and 23 were those the earliest defaults were
// chosen on, and on them any change looked worse; 7-10 served once for a check of the version
// before the odometry calibration against this one; 7 and 8 were the runs that missed issue 5's
// target before the online edges were rematched, README).
void BM_DiscoverDefaultFloor(benchmark::State& state) {
  const auf::ScenarioParams scenario = auf::DefaultScenario();
  const int index = static_cast<int>(state.range(0));
  auf::Rng floor_rng(scenario.seed);
  const auf::Floor floor = auf::robot::GenerateFloor(scenario.floors[static_cast<std::size_t>(index)], index, floor_rng);
  const auf::Point2d start = auf::robot::ExplorationStart(floor.plan);
  auf::robot::DiscoveryResult result;
  for (auto _ : state) {
    auf::Rng rng(static_cast<std::uint64_t>(state.range(1)));
    result = auf::robot::DiscoverMap(floor.map, auf::Pose2d{start, 0.0}, auf::robot::DiscoveryParams{}, rng);
  }
  state.SetLabel(floor.plan.name);
  state.counters["sim_time_min"] = result.time_s / 60.0;
  state.counters["path_m"] = result.path_length_m;
  state.counters["free_cell_accuracy"] = result.agreement.free_cell_accuracy;
  state.counters["wall_cell_accuracy"] = result.agreement.wall_cell_accuracy;
  state.counters["pose_error_mean_m"] = result.pose_error_mean_m;
  state.counters["complete"] = result.complete ? 1 : 0;
  state.counters["odometry_scale"] = result.odometry_scale;
  state.counters["graph_odometry_scale"] = result.graph_odometry_scale;
  state.counters["calibration_stretches"] = result.calibration_stretches;
  // The pose graph against the map built online (before it).
  state.counters["online_wall_cell_accuracy"] = result.online_agreement.wall_cell_accuracy;
  state.counters["online_pose_error_mean_m"] = result.online_pose_error_mean_m;
  state.counters["aligned_wall_cell_accuracy"] = result.aligned_agreement.wall_cell_accuracy;
  state.counters["aligned_pose_error_mean_m"] = result.aligned_pose_error_mean_m;
  state.counters["alignment_rotation_deg"] = result.alignment.rotation_rad * 180.0 / M_PI;
  state.counters["heading_axis_share"] = result.heading_axis_share;
  state.counters["heading_measurements"] = result.heading_measurements;
  state.counters["loop_closures"] = result.loop_closures;
  state.counters["loop_closures_dropped"] = result.loop_closures_dropped;
}

BENCHMARK_CAPTURE(BM_FreeSpaceImage, office_g, std::string("office_g"))->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Segmentation, Freiburg101_scan, std::string("Freiburg101_scan"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, Freiburg52_scan, std::string("Freiburg52_scan"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, NLB, std::string("NLB"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, lab_a_scan, std::string("lab_a_scan"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, lab_c_scan, std::string("lab_c_scan"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, lab_f_scan, std::string("lab_f_scan"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, lab_intel, std::string("lab_intel"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, lab_ipa, std::string("lab_ipa"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, office_a, std::string("office_a"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, office_b, std::string("office_b"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, office_d, std::string("office_d"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, office_e, std::string("office_e"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, office_i, std::string("office_i"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Segmentation, office_g, std::string("office_g"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_SegmentationAllLayers, office_i, std::string("office_i"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SegmentationAllLayers, office_g, std::string("office_g"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_DiscoverDefaultFloor)
    ->ArgsProduct({{0, 1}, {1, 2, 3, 4, 5, 6, 7, 8}})
    ->ArgNames({"floor", "seed"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
