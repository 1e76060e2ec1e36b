#include "auf/gui/recover_command.hpp"
#include "auf/gui/authors_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "auf/core/error.hpp"
#include "auf/core/io/peer_csv.hpp"
#include "auf/core/rng.hpp"
#include "auf/core/store/run_store.hpp"
#include "cli_runner.hpp"
#include "support/test_support.hpp"

namespace auf::gui {
namespace {

double Clean(double x, double y, int ap, int band) {
  const double d = std::max(1.0, std::hypot(x - (ap == 0 ? 3.0 : 13.0), y - 3.0, 2.0));
  return (band == 0 ? -38 - 22 * std::log10(d) : -44 - 29 * std::log10(d)) + 2 * std::sin(x / 2 + ap);
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  return buffer;
}

// A 16 x 6 m floor in two regions with two dual-band APs, in the peer's file formats, with its
// truth files: 4 % outliers, random losses, and a previous day 2 dB weaker.
void WritePeerData(const std::filesystem::path& dir) {
  Rng rng(5);
  std::string scans = "scan_id,t,x,y,ap_id,rssi24,rssi5\n", previous = scans;
  std::string truth = "set,scan_id,ap_id,x,y,clean24,clean5,meas24,meas5,lost24,lost5,outlier24,outlier5\n";
  int id = 0;
  for (int lane = 0; lane < 4; ++lane) {
    for (int k = 0; k < 32; ++k, ++id) {
      const double x = 0.25 + 0.5 * k, y = 0.75 + 1.5 * lane;
      for (int ap = 0; ap < 2; ++ap) {
        std::string value[2], outlier[2], lost[2];
        for (int band = 0; band < 2; ++band) {
          double v = std::round(Clean(x, y, ap, band) + rng.Normal(0, 2));
          const bool is_lost = rng.Bernoulli(0.12);
          const bool is_outlier = !is_lost && rng.Bernoulli(0.04);
          const double offset = is_outlier ? (rng.Bernoulli(0.5) ? 15.0 : -15.0) : 0.0;
          value[band] = is_lost ? "" : std::to_string(static_cast<int>(v + offset));
          outlier[band] = Number(offset);
          lost[band] = is_lost ? "1" : "0";
        }
        const std::string row = std::to_string(id) + "," + Number(id * 1.5) + "," + Number(x) + "," + Number(y) + "," +
                                std::to_string(ap) + ",";
        scans += row + value[0] + "," + value[1] + "\n";
        previous += row + std::to_string(static_cast<int>(std::round(Clean(x, y, ap, 0) - 2))) + "," +
                    std::to_string(static_cast<int>(std::round(Clean(x, y, ap, 1) - 2))) + "\n";
        truth += "survey," + std::to_string(id) + "," + std::to_string(ap) + "," + Number(x) + "," + Number(y) + "," +
                 Number(Clean(x, y, ap, 0)) + "," + Number(Clean(x, y, ap, 1)) + ",0,0," + lost[0] + "," + lost[1] + "," +
                 outlier[0] + "," + outlier[1] + "\n";
      }
    }
  }
  std::string grid = "x,y,region,ap_id,clean24,clean5\n";
  for (int j = 0; j < 7; ++j) {
    for (int i = 0; i < 20; ++i) {
      const double x = 0.4 + 0.8 * i, y = 0.4 + 0.8 * j;
      for (int ap = 0; ap < 2; ++ap) {
        grid += Number(x) + "," + Number(y) + "," + (x < 8 ? "0" : "1") + "," + std::to_string(ap) + "," +
                Number(Clean(x, y, ap, 0)) + "," + Number(Clean(x, y, ap, 1)) + "\n";
      }
    }
  }
  test::WriteText(dir / "scans.csv", scans);
  test::WriteText(dir / "prev_scans.csv", previous);
  test::WriteText(dir / "truth.csv", truth);
  test::WriteText(dir / "truth_grid.csv", grid);
  test::WriteText(dir / "floor.json", R"({"width": 16.0, "height": 5.6, "obstacles": [], "regions": [2, 1], "grid_step": 0.8})");
}

TEST(RecoverPeer, RunsStagesAToDOnThePeersFilesAndScoresThem) {
  test::TempDir data, out;
  WritePeerData(data.path());
  PeerRecoverRequest request;
  request.data_dir = data.path();
  request.out_dir = out.path() / "auf";
  const PeerRecoverResult result = RunPeerRecover(request);
  for (const char* file : {"stage_a_db.csv", "recovered_db.csv", "gp_map.csv", "timings.json", "quality.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out.path() / "auf" / file)) << file;
  }
  ASSERT_TRUE(result.quality);
  const nlohmann::json& q = *result.quality;
  EXPECT_LT(q["a_lost_recovery_final_db"]["all"]["rmse_vs_clean"].get<double>(), 3.5);
  EXPECT_GT(q["b_detection_measured_cells"]["precision"].get<double>(), 0.8);
  EXPECT_GT(q["b_detection_measured_cells"]["recall"].get<double>(), 0.8);
  EXPECT_LT(q["d_map"]["24"]["rmse_vs_clean"].get<double>(), 2.0);
  EXPECT_EQ(q["d_map"]["24"]["count"].get<int>(), 280);  // 140 grid points x 2 APs
  EXPECT_EQ(result.timings["counts"]["scans"].get<int>(), 128);
  EXPECT_GT(result.timings["counts"]["abnormal_prev"].get<int>(), 0);
  // The recovered database reads back in the scans schema.
  const PeerScans recovered = ReadPeerScans(out.path() / "auf" / "recovered_db.csv", true);
  EXPECT_EQ(recovered.database.Count(Provenance::kLost), 0u);
}

// The command line's options reach the recovery: each --refit rule, --no-prev, --fixed-svr and
// --refine-lost through the real binary, read back from the files it writes.
TEST(RecoverPeer, CommandLineOptionsReachTheRecovery) {
  test::TempDir data, work;
  WritePeerData(data.path());
  auto run = [&](const std::string& name, const std::string& options) {
    const std::filesystem::path out = work.path() / name;
    const test::CommandResult r =
        test::RunAuf("-q recover-peer " + data.path().string() + " --out " + out.string() + " " + options, work.path());
    EXPECT_EQ(r.exit_code, 0) << options << ": " << r.err;
    return std::pair{nlohmann::json::parse(test::ReadText(out / "quality.json")),
                     nlohmann::json::parse(test::ReadText(out / "timings.json"))};
  };
  auto flagged = [](const nlohmann::json& quality) {
    const nlohmann::json& b = quality["b_detection_measured_cells"];
    return b["tp"].get<int>() + b["fp"].get<int>();
  };
  const auto [fixed, fixed_timings] = run("fixed", "");
  const auto [fixed_again, unused] = run("fixed_again", "--refit fixed");
  EXPECT_EQ(fixed, fixed_again);  // the default rule is `fixed`
  // The relative rule removes what the fixed one does and then more (its residuals grow as the
  // kept readings' spread shrinks); re-optimising after every removal peels more still.
  const auto [relative, relative_timings] = run("relative", "--refit relative");
  const auto [reoptimise, reoptimise_timings] = run("reoptimise", "--refit reoptimise");
  const auto [once, once_timings] = run("once", "--refit once");
  EXPECT_GT(flagged(relative), flagged(fixed));
  EXPECT_GT(flagged(reoptimise), flagged(fixed));
  EXPECT_NE(once, fixed);
  // Without the previous day, abnormal cells take the GP prediction instead.
  EXPECT_GT(fixed_timings["counts"]["abnormal_prev"].get<int>(), 0);
  const auto [no_prev, no_prev_timings] = run("no_prev", "--no-prev");
  EXPECT_EQ(no_prev_timings["counts"]["abnormal_prev"].get<int>(), 0);
  // The peer's fixed SVR settings instead of cross-validated ones change stage (a) alone.
  const auto [fixed_svr, fixed_svr_timings] = run("fixed_svr", "--fixed-svr");
  EXPECT_NE(fixed_svr["a_lost_recovery"], fixed["a_lost_recovery"]);
  EXPECT_EQ(fixed_svr["a_lost_recovery"]["all"]["count"], fixed["a_lost_recovery"]["all"]["count"]);
  // --refine-lost moves the recovered lost readings nearer the clean signal and flags the same.
  const auto [refined, refined_timings] = run("refine", "--refine-lost");
  EXPECT_EQ(refined["b_detection_measured_cells"], fixed["b_detection_measured_cells"]);
  EXPECT_LT(refined["a_lost_recovery_final_db"]["all"]["rmse_vs_clean"].get<double>(),
            fixed["a_lost_recovery_final_db"]["all"]["rmse_vs_clean"].get<double>());
  // An unknown rule is a usage error that names the option, and writes nothing.
  const test::CommandResult bad = test::RunAuf(
      "-q recover-peer " + data.path().string() + " --out " + (work.path() / "bad").string() + " --refit sometimes",
      work.path());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--refit"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(work.path() / "bad"));
}

TEST(RecoverPeer, MissingFloorIsAnIoError) {
  test::TempDir data;
  test::WriteText(data / "scans.csv", "scan_id,t,x,y,ap_id,rssi24,rssi5\n");
  PeerRecoverRequest request;
  request.data_dir = data.path();
  EXPECT_THROW(RunPeerRecover(request), IoError);
}

}  // namespace
}  // namespace auf::gui

namespace auf::gui {
namespace {

TEST(RecoverAuthors, RunsOnTheAuthorsSurveysAndComparesWithTheirOutputs) {
  const auto shared = test::SharedDataDir();
  if (!shared) GTEST_SKIP() << "../shared/data is absent";
  const std::filesystem::path root = *shared / "wifi" / "auf_sldai_robot";
  if (!std::filesystem::exists(root / "AP.txt")) GTEST_SKIP() << root << " is absent";
  for (const char* site : {"3F_square", "3F_corridor"}) {
    AuthorsComparisonRequest request;
    request.site_dir = root / site;
    request.ap_list = root / "AP.txt";
    const nlohmann::json j = CompareWithAuthors(request);
    SCOPED_TRACE(site);
    EXPECT_GT(j["scans"].get<int>(), 80);
    // Every reading the authors recovered from the other band, auf recovered too, within a few dB
    // of their value (their SVR settings are not published).
    const auto& lost = j["lost_recovery"];
    EXPECT_EQ(lost["compared"].get<int>(), lost["authors"].get<int>());
    EXPECT_LT(lost["rmse_vs_authors_db"].get<double>(), 5.0);
    EXPECT_GT(j["abnormal"]["both"].get<int>(), 0);
    EXPECT_EQ(j["map"]["per_ap"].size(), 38u);
    EXPECT_LT(j["map"]["rmse_vs_authors_db"].get<double>(), 10.0);
    EXPECT_EQ(j["map_values"]["auf"].size(), j["map_values"]["authors"].size());
    EXPECT_GT(j["map_values"]["auf"].size(), 1000u);
    // The test walk localized on every database, beside the authors' own results where they have
    // the database: auf's WiFi-only Bayes is within reach of their WiFi-only Bayes.
    for (const char* database : {"raw", "lost_recovered", "abnormal_recovered", "baseline"}) {
      for (const char* algorithm : {"knn", "bayes", "knn_pf", "bayes_pf"}) {
        const auto& entry = j["localization"][database][algorithm];
        EXPECT_GT(entry["auf"]["scans"].get<int>(), 80) << database << " " << algorithm;
        EXPECT_TRUE(entry.contains("authors")) << database << " " << algorithm;
      }
    }
    const auto& bayes = j["localization"]["lost_recovered"]["bayes"];
    EXPECT_LT(bayes["auf"]["mean_m"].get<double>(), 1.2 * bayes["authors"]["mean_m"].get<double>());
  }
  // As a run folder: the metrics and the report's section on the authors' surveys.
  test::TempDir dir;
  std::vector<AuthorsComparisonRequest> sites;
  for (const char* site : {"3F_square", "3F_corridor"}) {
    AuthorsComparisonRequest request;
    request.site_dir = root / site;
    request.ap_list = root / "AP.txt";
    sites.push_back(request);
  }
  WriteAuthorsRun(sites, dir / "authors");
  const RunFolder run(dir / "authors");
  EXPECT_GT(run.metrics.Get("authors.3F_square.lost_recovered_authors").value_or(0), 100);
  EXPECT_LT(run.metrics.Get("authors.3F_corridor.map_rmse_vs_authors_db").value_or(99), 10.0);
  const std::string html = test::ReadText(dir / "authors" / "report.html");
  EXPECT_NE(html.find("id=\"fig-table-authors\""), std::string::npos);
  EXPECT_NE(html.find("<figure id=\"fig-authors-map\""), std::string::npos);
  EXPECT_NE(html.find("id=\"fig-table-authors-localization\""), std::string::npos);
  EXPECT_NE(html.find("<figure id=\"fig-cdf-vs-baseline\""), std::string::npos);
  EXPECT_GT(run.metrics.Get("localization.3F_square.baseline.bayes.mean_m").value_or(0), 0.0);
  EXPECT_EQ(run.database->ReadErrorSamples().size(), 2u * 4u * 4u);
  EXPECT_TRUE(std::filesystem::exists(dir / "authors" / "figures" / "authors-map-3F_corridor.png"));
}

}  // namespace
}  // namespace auf::gui
