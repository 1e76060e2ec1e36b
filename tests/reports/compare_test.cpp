#include <gtest/gtest.h>

#include "auf/core/error.hpp"
#include "auf/core/store/run_store.hpp"
#include "auf/reports/compare.hpp"
#include "support/test_support.hpp"

namespace auf::reports {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

fs::path MakeRun(const TempDir& dir, const std::string& name, double aps, double area, bool with_floor) {
  RunWriter writer(dir / name);
  if (with_floor) {
    StoredFloor floor;
    floor.name = "3F";
    floor.map = OccupancyGrid(120, 80, 0.1, {}, OccupancyGrid::kFree);
    AccessPoint ap;
    ap.name = "AP";
    ap.bssid[0] = Bssid(0x10);
    ap.position_m = Point2d(3, 3);
    floor.aps.Add(ap);
    writer.database().WriteFloor(floor);
  }
  writer.manifest()["job"] = "scenario";
  writer.metrics().Set("floor.3F.aps", aps);
  writer.metrics().Set("floor.3F.free_area_m2", area);
  writer.metrics().Set("only." + name, 1.0);
  writer.Commit();
  return dir / name;
}

TEST(Compare, DeltasChangedOnlyViewAndCsv) {
  TempDir dir;
  const RunFolder a(MakeRun(dir, "a", 16, 5000, true)), b(MakeRun(dir, "b", 14, 5000 * (1 + 1e-13), true));
  const Comparison c = CompareRuns({{"a", &a}, {"b", &b}});
  EXPECT_EQ(c.compared_metrics, 4u);
  EXPECT_EQ(c.changed_metrics, 3u);  // aps and the two run-only keys; the area differs by rounding only
  EXPECT_NE(c.html.find("<tr class=\"changed\"><td><code>floor.3F.aps</code></td><td class=\"num\">16</td><td class=\"num\">14</td><td class=\"num down\">-2</td><td class=\"num down\">-12.5</td>"),
            std::string::npos);
  EXPECT_NE(c.html.find("<tr class=\"same\"><td><code>floor.3F.free_area_m2</code>"), std::string::npos);
  EXPECT_NE(c.html.find("#changed-only:checked ~ table.metrics tr.same { display: none; }"), std::string::npos);
  EXPECT_NE(c.metrics_csv.find("floor.3F.aps,16,14,-2,-12.5\n"), std::string::npos) << c.metrics_csv;
  EXPECT_NE(c.metrics_csv.find("only.a,1,,,\n"), std::string::npos) << c.metrics_csv;
}

TEST(Compare, FiguresSideBySideAndMissingOnesSaySo) {
  TempDir dir;
  const RunFolder a(MakeRun(dir, "a", 1, 1, true)), b(MakeRun(dir, "b", 1, 1, false));
  const Comparison c = CompareRuns({{"a", &a}, {"b", &b}});
  EXPECT_NE(c.html.find("id=\"fig-floor-plan\""), std::string::npos);
  EXPECT_NE(c.html.find("grid-template-columns: repeat(2, minmax(0, 1fr))"), std::string::npos);
  EXPECT_NE(c.html.find("not in this run"), std::string::npos);
  EXPECT_NE(c.html.find("localization has not run"), std::string::npos);
  for (const char* external : {"http:", "https:", "<script", "<link", "url("}) {
    EXPECT_EQ(c.html.find(external), std::string::npos) << external;
  }
}

TEST(Compare, OverlaysTheLocalizationCdfsOfEveryRunWithTheirStatistics) {
  TempDir dir;
  for (const char* name : {"a", "b"}) {
    RunWriter writer(dir / name);
    writer.database().WriteErrorSamples({"3F", "auf", "knn_pf", name[0] == 'a' ? std::vector<double>{1, 2, 3, 4}
                                                                                 : std::vector<double>{2, 4, 6, 8, 10}});
    if (name[0] == 'b') writer.database().WriteErrorSamples({"3F", "baseline", "bayes", {1.0, 1.5}});
    writer.Commit();
  }
  const RunFolder a(dir / "a"), b(dir / "b");
  const Comparison c = CompareRuns({{"a", &a}, {"b", &b}});
  EXPECT_NE(c.html.find("id=\"cdf-3F-auf-knn_pf\""), std::string::npos);
  EXPECT_NE(c.html.find("id=\"cdf-3F-baseline-bayes\""), std::string::npos);
  EXPECT_EQ(c.html.find("localization has not run"), std::string::npos);
  // Statistics per run: a has mean 2.5, median 2.5, max 4; b has mean 6, median 6, max 10.
  EXPECT_NE(c.html.find("<td>a</td><td class=\"num\">4</td><td class=\"num\">2.50</td><td class=\"num\">2.50</td>"), std::string::npos);
  EXPECT_NE(c.html.find("<td>b</td><td class=\"num\">5</td><td class=\"num\">6.00</td><td class=\"num\">6.00</td>"), std::string::npos);
  EXPECT_NE(c.html.find("<td class=\"num\">10.00</td></tr>"), std::string::npos);
}

TEST(Compare, NeedsTwoRuns) {
  TempDir dir;
  const RunFolder a(MakeRun(dir, "a", 1, 1, false));
  EXPECT_THROW(CompareRuns({{"a", &a}}), ConfigError);
}

}  // namespace
}  // namespace auf::reports
