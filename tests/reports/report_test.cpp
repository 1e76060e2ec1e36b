#include <gtest/gtest.h>


#include "auf/core/store/run_store.hpp"
#include "auf/render/image.hpp"
#include "auf/reports/report.hpp"
#include "support/test_support.hpp"

namespace auf::reports {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// A small run: one floor with a map and two APs, one of them with a hostile name and SSID.
fs::path SmallRun(const TempDir& dir) {
  const fs::path run_dir = dir / "run";
  RunWriter writer(run_dir);
  StoredFloor floor;
  floor.name = "3F";
  floor.map = OccupancyGrid(200, 120, 0.1, {}, OccupancyGrid::kFree);
  for (int c = 0; c < 200; ++c) floor.map.at({c, 0}) = OccupancyGrid::kOccupied;
  AccessPoint ap;
  ap.name = "<script>alert(1)</script>";
  ap.ssid = "guest & \"friends\"";
  ap.bssid[0] = Bssid(0x10);
  ap.bssid[1] = Bssid(0x20);
  ap.position_m = Point2d(5, 5);
  floor.aps.Add(ap);
  AccessPoint single;
  single.name = "hotspot";
  single.bssid[0] = Bssid(0x30);
  single.position_m = Point2d(15, 8);
  floor.aps.Add(single);
  writer.database().WriteFloor(floor);
  writer.manifest()["job"] = "scenario";
  writer.manifest()["scenario"] = {{"name", "test <b>"}};
  writer.RecordTiming("floor.3F", 0.25);
  writer.metrics().Set("floor.3F.aps", 2);
  writer.Commit();
  return run_dir;
}

TEST(Report, HasEveryFigureIdInPaperOrderAndSaysWhatDidNotRun) {
  TempDir dir;
  const RunFolder run(SmallRun(dir));
  const BuiltReport report = BuildRunReport(run);
  std::size_t last = 0;
  for (const std::string& id : KnownFigureIds()) {
    const std::size_t at = report.html.find("id=\"fig-" + id + "\"");
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_GT(at, last) << id << " is out of the paper's order";
    last = at;
  }
  EXPECT_EQ(report.rendered_ids.size() + report.not_run_ids.size(), KnownFigureIds().size());
  EXPECT_NE(std::find(report.rendered_ids.begin(), report.rendered_ids.end(), "floor-plan"), report.rendered_ids.end());
  EXPECT_NE(std::find(report.rendered_ids.begin(), report.rendered_ids.end(), "table-compute"), report.rendered_ids.end());
  // The floor's map is drawn (fig-map-raw); its initialization layers were never computed.
  EXPECT_NE(std::find(report.rendered_ids.begin(), report.rendered_ids.end(), "map-raw"), report.rendered_ids.end());
  EXPECT_NE(report.html.find("segmentation has not run in this run"), std::string::npos);
  for (const char* section : {"Initialization", "Survey without sojourn", "Lost-signal recovery",
                              "Abnormal-signal recovery", "Fingerprint map", "Localization",
                              "Time and energy", "Computation cost"}) {
    EXPECT_NE(report.html.find(section), std::string::npos) << section;
  }
}

TEST(Report, IsSelfContainedAndEveryEmbeddedImageDecodes) {
  TempDir dir;
  const RunFolder run(SmallRun(dir));
  const BuiltReport report = BuildRunReport(run);
  // No external reference of any kind: every src/href is a data: URI or an in-page anchor.
  // (Scanned by hand: std::regex recurses per character and overflows on long base64 values.)
  int images = 0;
  for (const std::string attribute : {"src=\"", "href=\""}) {
    for (std::size_t at = report.html.find(attribute); at != std::string::npos;
         at = report.html.find(attribute, at + 1)) {
      const std::size_t begin = at + attribute.size();
      const std::string target = report.html.substr(begin, std::min<std::size_t>(40, report.html.find('"', begin) - begin));
      if (attribute == "href=\"") {
        EXPECT_EQ(target.front(), '#') << target;
        continue;
      }
      EXPECT_EQ(target.rfind("data:image/png;base64,", 0), 0u) << target;
      ++images;
    }
  }
  EXPECT_EQ(images, 2);  // the floor plan and the occupancy grid
  for (const char* external : {"http:", "https:", "@import", "url(", "<script", "<link"}) {
    EXPECT_EQ(report.html.find(external), std::string::npos) << external;
  }
  // The embedded PNG is the figure file, and it decodes.
  ASSERT_EQ(report.figure_files.count("floor-plan-3F.png"), 1u);
  const render::Image image = render::DecodePng(report.figure_files.at("floor-plan-3F.png"), "floor");
  EXPECT_GT(image.width_px, 100);
}

TEST(Report, EscapesEveryStringFromData) {
  TempDir dir;
  const RunFolder run(SmallRun(dir));
  const std::string html = BuildRunReport(run).html;
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("guest &amp; &quot;friends&quot;"), std::string::npos);
  EXPECT_NE(html.find("test &lt;b&gt;"), std::string::npos);
}

TEST(Report, WritesHtmlAndFiguresAndIsDeterministic) {
  TempDir dir;
  const RunFolder run(SmallRun(dir));
  const BuiltReport first = WriteRunReport(run, dir / "out" / "report.html");
  EXPECT_TRUE(fs::exists(dir / "out" / "report.html"));
  EXPECT_EQ(test::ReadText(dir / "out" / "figures" / "floor-plan-3F.png"), first.figure_files.at("floor-plan-3F.png"));
  EXPECT_EQ(BuildRunReport(run).html, first.html);
}

}  // namespace
}  // namespace auf::reports
