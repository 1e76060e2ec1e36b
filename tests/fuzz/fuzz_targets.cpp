// libFuzzer targets for every parser of user files. One source, one target
// per parser, chosen by AUF_FUZZ_TARGET at compile time. Each input runs strict and lenient: an
// auf::InputError or IoError is the expected answer to bad input; anything else (an
// InternalError from a broken invariant, another exception, a sanitizer report) is a finding.
//
// Built two ways (tests/CMakeLists.txt): with clang and -fsanitize=fuzzer for fuzzing
// (-DAUF_FUZZ=ON, see tests/fuzz/README.md), and as plain programs replaying the corpus under
// ctest, so CI checks the corpus on every build.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "auf/core/error.hpp"
#include "auf/core/intake/bssid_pairing.hpp"
#include "auf/core/intake/scan_cleaning.hpp"
#include "auf/core/io/dataset_formats.hpp"
#include "auf/core/io/fingerprint_export.hpp"
#include "auf/core/io/map_io.hpp"
#include "auf/core/io/peer_csv.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/core/io/scan_logs.hpp"

namespace {

using namespace auf;

// The parts of an input separated by "\n--\n" (multi-file formats).
[[maybe_unused]] std::vector<std::string> Parts(const std::string& text, std::size_t count) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (parts.size() + 1 < count) {
    const std::size_t end = text.find("\n--\n", begin);
    if (end == std::string::npos) break;
    parts.push_back(text.substr(begin, end - begin));
    begin = end + 4;
  }
  parts.push_back(text.substr(std::min(begin, text.size())));
  while (parts.size() < count) parts.emplace_back();
  return parts;
}

// A private folder for the file-based readers, removed afterwards.
struct [[maybe_unused]] Scratch {
  std::filesystem::path dir;
  Scratch() {
    dir = std::filesystem::temp_directory_path() / ("auf-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  void Write(const std::string& name, const std::string& text) const { std::ofstream(dir / name, std::ios::binary) << text; }
};

[[maybe_unused]] ApTable FuzzAps() {
  ApTable aps;
  AccessPoint a;
  a.name = "AP1";
  a.bssid = {Bssid(0xd494e8000010), Bssid(0xd494e8000020)};
  aps.Add(a);
  AccessPoint b;
  b.name = "solo";
  b.bssid[1] = Bssid(0xd494e8000030);
  aps.Add(b);
  return aps;
}

// What a log goes through after reading: cleaning and pairing must take any log a reader returns.
[[maybe_unused]] void Digest(ScanLog log) {
  ImportDiagnostics diagnostics;
  CleanScanLog(&log, {}, &diagnostics);
  const PairingResult pairs = FindBssidPairs(log);
  (void)ApplyBssidPairs(log, pairs);
  (void)FormatPairTable(log, pairs);
}

void RunOnce(const std::string& text, bool strict) {
  ImportDiagnostics diagnostics;
  [[maybe_unused]] const ImportPolicy policy{strict, &diagnostics};
#if AUF_FUZZ_TARGET == 1
  ScanLogReadOptions options;
  options.policy = policy;
  Digest(ParseScanLogCsv(text, "fuzz.csv", options));
#elif AUF_FUZZ_TARGET == 2
  std::vector<Bssid> bssids = {Bssid(0xd494e8000010), Bssid(0xd494e8000020), Bssid(0xd494e8000030), Bssid(0xd494e8000040)};
  Digest(ParseAufWideCsv(text, "fuzz.csv", bssids, policy));
#elif AUF_FUZZ_TARGET == 3
  std::optional<GeoOrigin> origin;
  Digest(ParseWigleCsv(text, "fuzz.csv", &origin, policy));
#elif AUF_FUZZ_TARGET == 4
  Digest(ParseWideRssiCsv(text, "fuzz.csv", policy));
#elif AUF_FUZZ_TARGET == 5
  Digest(ParseMsftPathFile(text, "fuzz.txt", {}, policy));
#elif AUF_FUZZ_TARGET == 6
  const auto parts = Parts(text, 2);
  const auto trajectory = ParseTrajectory(parts[0], "fuzz.txt", strict ? TrajectoryFormat::kTum : TrajectoryFormat::kCsv, policy);
  ScanLog log = ParseScanLogCsv(parts[1], "fuzz.csv", {{}, policy});
  JoinPoses(&log, trajectory, 0.5, policy);
  Digest(std::move(log));
#elif AUF_FUZZ_TARGET == 7
  const Scratch scratch;
  const auto parts = Parts(text, 4);
  scratch.Write("trn01rss.csv", parts[0]);
  scratch.Write("trn01crd.csv", parts[1]);
  scratch.Write("trn01tms.csv", parts[2]);
  scratch.Write("trn01ids.csv", parts[3]);
  Digest(ReadUjiLongTermSet(scratch.dir, "trn01", policy));
#elif AUF_FUZZ_TARGET == 8
  const Scratch scratch;
  const auto parts = Parts(text, 4);
  scratch.Write("timestamps.csv", parts[0]);
  scratch.Write("coordinates.csv", parts[1]);
  scratch.Write("rssis.csv", parts[2]);
  scratch.Write("channels.csv", parts[3]);
  Digest(ReadUmDsiCollection(scratch.dir, policy));
#elif AUF_FUZZ_TARGET == 9
  const ApTable aps = FuzzAps();
  const auto parts = Parts(text, 2);
  try {
    (void)ParseFingerprintCsv(parts[0], "fuzz.csv", aps);
  } catch (const InputError&) {
  }
  (void)ParseMapCsv(parts[1], "fuzz.csv", aps);
#elif AUF_FUZZ_TARGET == 10
  const auto parts = Parts(text, 2);
  try {
    (void)ParseApTableCsv(parts[0], "aps.csv");
  } catch (const InputError&) {
  } catch (const ConfigError&) {
  }
  (void)ParsePairTableCsv(parts[1], "pairs.csv");
#elif AUF_FUZZ_TARGET == 11
  const Scratch scratch;
  scratch.Write("AP.txt", text);
  (void)ReadAufApList(scratch.dir / "AP.txt");
#elif AUF_FUZZ_TARGET == 12
  const Scratch scratch;
  const auto parts = Parts(text, 2);
  scratch.Write("map.yaml", parts[0]);
  scratch.Write("map.pgm", parts[1]);
  (void)ReadRosMap(scratch.dir / "map.yaml");
#elif AUF_FUZZ_TARGET == 13
  (void)ParseScenarioYaml(text, "fuzz.yaml");
#elif AUF_FUZZ_TARGET == 14
  const Scratch scratch;
  const auto parts = Parts(text, 2);
  scratch.Write("scans.csv", parts[0]);
  scratch.Write("floor.json", parts[1]);
  try {
    (void)ReadPeerScans(scratch.dir / "scans.csv", strict);
  } catch (const InputError&) {
  }
  (void)ReadPeerFloor(scratch.dir / "floor.json");
#else
#error "AUF_FUZZ_TARGET must be 1..14"
#endif
  (void)diagnostics.Summary();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool strict : {true, false}) {
    try {
      RunOnce(text, strict);
    } catch (const auf::InternalError&) {
      throw;  // a broken invariant: a finding
    } catch (const auf::InputError&) {
    } catch (const auf::IoError&) {
    }
  }
  return 0;
}

#ifndef AUF_LIBFUZZER
// Corpus replay without libFuzzer: every file given (or every file of every folder given).
int main(int argc, char** argv) {
  std::size_t inputs = 0;
  for (int i = 1; i < argc; ++i) {
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(argv[i])) {
      for (const auto& entry : std::filesystem::directory_iterator(argv[i])) files.push_back(entry.path());
    } else {
      files.emplace_back(argv[i]);
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      std::ifstream in(file, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
      ++inputs;
    }
  }
  std::printf("replayed %zu inputs\n", inputs);
  return inputs > 0 ? 0 : 1;
}
#endif
