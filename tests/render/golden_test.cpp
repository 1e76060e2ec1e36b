// Golden images: a few figures per chart type rendered from fixed data and compared with
// tests/golden/*.png by the image-diff engine (threshold 0.1, anti-aliasing ignored, at most
// 0.2 % different pixels; the mean absolute difference is printed). On failure NAME.actual.png
// and NAME.diff.png are written to the build tree. Regenerate with AUF_UPDATE_GOLDEN=1 and look
// at every new PNG before committing it.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "auf/core/rng.hpp"
#include "auf/render/chart.hpp"
#include "auf/render/height_field.hpp"
#include "auf/render/image_diff.hpp"
#include "auf/render/map_view.hpp"

namespace auf::render {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxDifferentRatio = 0.002;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void WriteFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

void ExpectMatchesGolden(const std::string& name, const Image& actual) {
  const fs::path golden = fs::path(AUF_GOLDEN_DIR) / (name + ".png");
  if (std::getenv("AUF_UPDATE_GOLDEN")) {
    WriteFile(golden, EncodePng(actual));
    GTEST_SKIP() << "golden image regenerated: " << golden << " (look at it before committing)";
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with AUF_UPDATE_GOLDEN=1";
  const Image expected = DecodePng(ReadFile(golden), golden.string());
  ASSERT_EQ(expected.width_px, actual.width_px) << name;
  ASSERT_EQ(expected.height_px, actual.height_px) << name;
  const ImageDiffResult diff = DiffImages(expected, actual);
  std::cout << name << ": " << diff.different_pixels << " different, " << diff.anti_aliased_pixels
            << " anti-aliased, mean |diff| " << diff.mean_abs_difference << "\n";
  if (diff.different_ratio() > kMaxDifferentRatio) {
    const fs::path out = fs::path(AUF_GOLDEN_OUT_DIR);
    WriteFile(out / (name + ".actual.png"), EncodePng(actual));
    WriteFile(out / (name + ".diff.png"), EncodePng(diff.diff));
    ADD_FAILURE() << name << ": " << diff.different_pixels << " of " << diff.total_pixels
                  << " pixels differ; see " << (out / (name + ".actual.png")) << " and "
                  << (out / (name + ".diff.png"));
  }
}

std::vector<double> Errors(Rng& rng, double mean, double sd, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(std::abs(rng.Normal(mean, sd)));
  return v;
}

TEST(Golden, CdfChart) {
  Rng rng(7);
  ChartSpec spec;
  spec.title = "Localization error (KNN + PF)";
  spec.x.label = "Error [m]";
  spec.y.label = "CDF";
  spec.y.min = 0;
  spec.y.max = 1;
  spec.series = {EmpiricalCdf(Errors(rng, 3.5, 1.8, 200), "no sojourn"),
                 EmpiricalCdf(Errors(rng, 2.2, 1.1, 200), "AuF"),
                 EmpiricalCdf(Errors(rng, 1.9, 0.9, 200), "baseline")};
  spec.series[2].dashed = true;
  spec.width_px = 640;
  spec.height_px = 400;
  ExpectMatchesGolden("cdf_chart", RenderChart(spec));
}

TEST(Golden, HistogramWithFit) {
  Rng rng(8);
  std::vector<double> samples;
  for (int i = 0; i < 600; ++i) samples.push_back(rng.Normal(7.5, 3.5));
  auto [histogram, fit] = HistogramWithNormalFit(samples, 24, -6, 21, "RSSI(2.4) \u2212 RSSI(5)");
  ChartSpec spec;
  spec.title = "Band difference";
  spec.x.label = "Difference [dB]";
  spec.y.label = "Density [1/dB]";
  spec.x.min = -6;
  spec.x.max = 21;
  spec.series = {histogram, fit};
  spec.annotations = {{0.02, 0.96, "n = " + std::to_string(samples.size())}};
  spec.width_px = 640;
  spec.height_px = 400;
  ExpectMatchesGolden("histogram_fit", RenderChart(spec));
}

TEST(Golden, GroupedBarAndScatter) {
  ChartSpec bars;
  bars.title = "Energy";
  bars.x.categories = {"robot", "laser", "laptop"};
  bars.y.label = "Energy [Wh]";
  Series auf;
  auf.kind = SeriesKind::kBar;
  auf.label = "AuF";
  auf.x = {0, 1, 2};
  auf.y = {28.3, 6.1, 23.9};
  Series baseline = auf;
  baseline.label = "baseline";
  baseline.y = {64.0, 17.7, 70.1};
  bars.series = {auf, baseline};
  bars.width_px = 480;
  bars.height_px = 340;
  ExpectMatchesGolden("grouped_bar", RenderChart(bars));

  Rng rng(9);
  ChartSpec scatter;
  scatter.x.label = "RSSI with sojourn [dBm]";
  scatter.y.label = "RSSI moving [dBm]";
  Series points;
  points.kind = SeriesKind::kScatter;
  points.label = "readings";
  points.opacity = 0.7;
  for (int i = 0; i < 120; ++i) {
    const double x = rng.Uniform(-90, -35);
    points.x.push_back(x);
    points.y.push_back(x + rng.Normal(0, 3));
  }
  Series diagonal;
  diagonal.label = "y = x";
  diagonal.x = {-95, -30};
  diagonal.y = {-95, -30};
  diagonal.dashed = true;
  diagonal.line_width_px = 1.2;
  diagonal.color = Rgba{80, 80, 80, 255};
  scatter.series = {points, diagonal};
  scatter.width_px = 420;
  scatter.height_px = 400;
  ExpectMatchesGolden("scatter", RenderChart(scatter));
}

TEST(Golden, MapOverlay) {
  OccupancyGrid map(300, 200, 0.1, {}, OccupancyGrid::kFree);
  for (int c = 0; c < 300; ++c) {
    for (int r : {0, 1, 198, 199}) map.at({c, r}) = OccupancyGrid::kOccupied;
  }
  for (int r = 0; r < 200; ++r) {
    for (int c : {0, 1, 298, 299, 150, 151}) {
      if (c < 150 || r < 80 || r > 110) map.at({c, r}) = OccupancyGrid::kOccupied;
    }
  }
  ScalarField field;
  field.geometry = GridGeometry{30, 20, 1.0, Point2d(0, 0)};
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 30; ++c) {
      const double d = (field.geometry.CellCenter({c, r}) - Point2d(8, 10)).norm();
      field.values.push_back(-38.0 - 22.0 * std::log10(std::max(1.0, d)) - (c >= 15 ? 6.0 : 0.0));
    }
  }
  MapViewSpec spec;
  spec.title = "RSSI of AP 1";
  spec.map = &map;
  spec.width_px = 640;
  spec.field = MapField{&field};
  MapPath path;
  path.label = "robot path";
  path.color = Rgba{0, 0, 0, 255};
  path.points_m = {Point2d(2, 2), Point2d(13, 2), Point2d(13, 6), Point2d(2, 6), Point2d(2, 10),
                   Point2d(13, 10), Point2d(20, 9.5), Point2d(28, 9.5), Point2d(28, 18)};
  MapPoints ap;
  ap.label = "access point";
  ap.marker = Marker::kTriangle;
  ap.color = Rgba{213, 94, 0, 255};
  ap.size_px = 11;
  ap.points_m = {Point2d(8, 10)};
  ap.texts = {"1"};
  spec.paths = {path};
  spec.points = {ap};
  ExpectMatchesGolden("map_overlay", RenderMapView(spec));
}

TEST(Golden, HeightField3d) {
  OccupancyGrid map(240, 160, 0.1, {}, OccupancyGrid::kFree);
  for (int c = 0; c < 240; ++c) {
    for (int r : {0, 1, 158, 159, 80}) map.at({c, r}) = OccupancyGrid::kOccupied;
  }
  ScalarField field;
  field.geometry = GridGeometry{30, 20, 0.8, Point2d(0, 0)};
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 30; ++c) {
      const double d = (field.geometry.CellCenter({c, r}) - Point2d(8, 9)).norm();
      field.values.push_back(-35.0 - 24.0 * std::log10(std::max(1.0, d)));
    }
  }
  HeightFieldSpec spec;
  spec.title = "GP mean, AP 1";
  spec.height = &field;
  spec.floor_map = &map;
  spec.vertical_extent_m = 10.0;
  spec.width_px = 640;
  spec.height_px = 440;
  spec.markers = {{Point2d(8, 9), -35.0}, {Point2d(16, 4), -62.0}};
  ExpectMatchesGolden("height_field_3d", RenderHeightField(spec));
}

TEST(Golden, Table) {
  TableSpec table;
  table.title = "Time and energy";
  table.header = {"method", "time [min]", "total [Wh]"};
  table.rows = {{"AuF", "41.2", "58.3"}, {"baseline", "118.3", "151.8"}, {"reduction", "65 %", "62 %"}};
  table.width_px = 480;
  ExpectMatchesGolden("table", RenderTable(table));
}

}  // namespace
}  // namespace auf::render
