#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <regex>

#include "auf/core/error.hpp"
#include "auf/render/chart.hpp"
#include "auf/render/color.hpp"
#include "auf/render/ticks.hpp"

namespace auf::render {
namespace {

TEST(Ticks, NiceStepsCoverTheData) {
  const Ticks a = NiceTicks(0.0, 9.3, 5);
  EXPECT_DOUBLE_EQ(a.step, 2.0);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 10.0);
  EXPECT_EQ(a.values, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const Ticks rssi = NiceTicks(-97.0, -31.0, 5);
  EXPECT_DOUBLE_EQ(rssi.step, 20.0);
  EXPECT_DOUBLE_EQ(rssi.lo, -100.0);
  EXPECT_DOUBLE_EQ(rssi.hi, -20.0);
  const Ticks small = NiceTicks(0.001, 0.0093, 5);
  EXPECT_NEAR(small.step, 0.002, 1e-15);
  const Ticks one = NiceTicks(5.0, 5.0);
  EXPECT_LT(one.lo, 5.0);
  EXPECT_GT(one.hi, 5.0);
  const Ticks bad = NiceTicks(NAN, 3.0);
  EXPECT_DOUBLE_EQ(bad.lo, 0.0);
  EXPECT_DOUBLE_EQ(bad.hi, 1.0);
  for (double v : NiceTicks(-0.3, 0.3, 6).values) EXPECT_FALSE(std::signbit(v) && v == 0.0);
}

TEST(Ticks, FixedScaleKeepsItsEnds) {
  const Ticks t = FixedTicks(-100.0, -30.0, 5);
  EXPECT_DOUBLE_EQ(t.lo, -100.0);
  EXPECT_DOUBLE_EQ(t.hi, -30.0);
  EXPECT_EQ(t.values, (std::vector<double>{-100, -80, -60, -40}));
}

TEST(Ticks, LabelsUseTheStepsDecimalsAndATrueMinus) {
  EXPECT_EQ(FormatTick(20, 10), "20");
  EXPECT_EQ(FormatTick(-0.5, 0.1), "\u22120.5");
  EXPECT_EQ(FormatTick(-0.0001, 0.1), "0.0");
  EXPECT_EQ(FormatTick(0.25, 0.05), "0.25");
}

TEST(ColorMap, ViridisMatchesThePublishedMapWithinRounding) {
  const ColorMap viridis(ColorMapKind::kViridis);
  // Reference values of matplotlib's viridis at 0, 0.5 and 1.
  const struct {
    double t;
    int r, g, b;
  } reference[] = {{0.0, 68, 1, 84}, {0.5, 33, 145, 140}, {1.0, 253, 231, 37}};
  for (const auto& ref : reference) {
    const Rgba c = viridis.At(ref.t);
    EXPECT_NEAR(c.r, ref.r, 6) << ref.t;
    EXPECT_NEAR(c.g, ref.g, 6) << ref.t;
    EXPECT_NEAR(c.b, ref.b, 10) << ref.t;
  }
}

TEST(ColorMap, PinnedTableValues) {
  // Exact entries, so that any change to the maps is deliberate (and golden images follow).
  const ColorMap viridis(ColorMapKind::kViridis), diverging(ColorMapKind::kDiverging);
  EXPECT_EQ(viridis.At(0.0), (Rgba{71, 1, 85, 255}));
  EXPECT_EQ(viridis.At(0.25).Hex(), "#3d528c");  // published viridis: #3b528b
  EXPECT_EQ(viridis.At(0.75).Hex(), "#59c862");  // published viridis: #5ec962
  EXPECT_EQ(diverging.At(0.0).Hex(), "#005ebe");
  EXPECT_EQ(diverging.At(0.5).Hex(), "#f5f3f0");
  EXPECT_EQ(diverging.At(1.0).Hex(), "#b72020");
  EXPECT_EQ(viridis.At(NAN).a, 0);
  EXPECT_EQ(viridis.Map(-65.0, -100.0, -30.0), viridis.At(0.5));
}

TEST(ColorMap, ViridisLightnessRisesEvenlyAndDivergingIsSymmetric) {
  const ColorMap viridis(ColorMapKind::kViridis), diverging(ColorMapKind::kDiverging);
  double previous = -1;
  for (int i = 0; i <= 255; i += 5) {
    const double l = Lightness(viridis.At(i / 255.0));
    EXPECT_GT(l, previous) << i;
    // Close to a straight line from L* 16 to L* 90: perceptually uniform steps.
    EXPECT_NEAR(l, 16.0 + (90.0 - 16.0) * i / 255.0, 6.0) << i;
    previous = l;
  }
  for (int i = 0; i <= 127; i += 8) {
    EXPECT_NEAR(Lightness(diverging.At(i / 255.0)), Lightness(diverging.At(1.0 - i / 255.0)), 1.5) << i;
  }
  EXPECT_GT(Lightness(diverging.At(0.5)), 90.0);
}

TEST(ColorMap, CategoricalAndRegionColoursAreDistinct) {
  for (std::size_t i = 0; i < 8; ++i) {
    for (std::size_t j = i + 1; j < 8; ++j) EXPECT_FALSE(Categorical(i) == Categorical(j));
  }
  for (std::size_t i = 0; i < 40; ++i) {
    const Rgba a = RegionColor(i), b = RegionColor(i + 1);
    EXPECT_GT(std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b), 40) << i;
  }
  EXPECT_FALSE(ProvenanceColor(Provenance::kMeasured) == ProvenanceColor(Provenance::kAbnormal));
}

TEST(Cdf, StepsAndPercentiles) {
  const Series cdf = EmpiricalCdf({3, 1, 2, 2, NAN}, "x");
  EXPECT_EQ(cdf.x, (std::vector<double>{1, 1, 2, 3}));
  EXPECT_EQ(cdf.y, (std::vector<double>{0, 0.25, 0.75, 1.0}));
  EXPECT_EQ(cdf.kind, SeriesKind::kStep);
  EXPECT_TRUE(EmpiricalCdf({}, "empty").x.empty());
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4, 5}, 50), 3.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 80), 3.4);
  EXPECT_DOUBLE_EQ(Percentile({7}, 95), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 50)));
}

TEST(Histogram, DensityIntegratesToOneAndFitHasTheMoments) {
  std::vector<double> samples;
  for (int i = 0; i < 1000; ++i) samples.push_back(std::sin(i * 12.9898) * 4.0 + 7.0);
  double mean = 0, sd = 0;
  const auto [histogram, fit] = HistogramWithNormalFit(samples, 20, 2.0, 12.0, "d", &mean, &sd);
  double area = 0;
  for (std::size_t i = 0; i < histogram.y.size(); ++i) area += histogram.y[i] * (histogram.x[i + 1] - histogram.x[i]);
  EXPECT_NEAR(area, 1.0, 1e-9);
  const double expected_mean = std::accumulate(samples.begin(), samples.end(), 0.0) / samples.size();
  EXPECT_NEAR(mean, expected_mean, 1e-9);
  EXPECT_NEAR(sd, 4.0 / std::sqrt(2.0), 0.1);
  EXPECT_EQ(fit.x.size(), 201u);
  EXPECT_NE(fit.label.find("sd"), std::string::npos);
}

ChartSpec SmallChart() {
  ChartSpec spec;
  spec.title = "Error";
  spec.x.label = "Error [m]";
  spec.y.label = "CDF";
  spec.series = {EmpiricalCdf({0.5, 1.0, 1.5, 2.5, 4.0}, "raw")};
  spec.width_px = 400;
  spec.height_px = 300;
  return spec;
}

TEST(Chart, RendersDeterministicallyAtTheRequestedSize) {
  const Image a = RenderChart(SmallChart()), b = RenderChart(SmallChart());
  EXPECT_EQ(a.width_px, 400);
  EXPECT_EQ(a.height_px, 300);
  EXPECT_EQ(a, b);
  // The CDF line is drawn in the first categorical colour somewhere in the plot.
  std::size_t coloured = 0;
  const Rgba blue = Categorical(0);
  for (int y = 0; y < a.height_px; ++y) {
    for (int x = 0; x < a.width_px; ++x) {
      const std::uint8_t* p = a.Pixel(x, y);
      coloured += p[0] == blue.r && p[1] == blue.g && p[2] == blue.b ? 1 : 0;
    }
  }
  EXPECT_GT(coloured, 100u);
}

TEST(Chart, SvgIsStandaloneWithTextAsGlyphs) {
  const std::string svg = RenderChartSvg(SmallChart());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"400"), std::string::npos);
  EXPECT_EQ(svg.find("href=\"http"), std::string::npos);
  EXPECT_EQ(svg.find("@import"), std::string::npos);
  // cairo numbers its surfaces per process ("surfaceN"); everything else is identical.
  const std::regex surface_id("surface[0-9]+");
  EXPECT_EQ(std::regex_replace(svg, surface_id, "surface"),
            std::regex_replace(RenderChartSvg(SmallChart()), surface_id, "surface"));
}

TEST(Table, RendersRowsAndRejectsAnEmptyHeader) {
  TableSpec table;
  table.header = {"method", "time [min]"};
  table.rows = {{"AuF", "41.2"}, {"baseline", "118.3"}};
  const Image image = RenderTable(table);
  EXPECT_EQ(image.width_px, 800);
  EXPECT_GT(image.height_px, 60);
  EXPECT_THROW(RenderTable(TableSpec{}), InternalError);
}

}  // namespace
}  // namespace auf::render
