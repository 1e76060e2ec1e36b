#pragma once
/// \file
/// 2-D charts drawn with cairo: line, scatter, step (CDF), bar / grouped bar and histogram
/// series on one pair of axes with nice ticks, units in the axis labels, a legend, a title and
/// text annotations; also tables. Each renders to an Image (PNG) or to SVG from the same code.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "auf/render/color.hpp"
#include "auf/render/image.hpp"
#include "auf/render/marker.hpp"

namespace auf::render {

enum class SeriesKind {
  kLine,       ///< Polyline through (x, y).
  kScatter,    ///< Markers at (x, y).
  kStep,       ///< Post-step line (empirical CDFs).
  kBar,        ///< Bars at category x = 0, 1, ...; several bar series are grouped side by side.
  kHistogram,  ///< Bins: x holds n + 1 edges, y the n heights.
};

struct Series {
  SeriesKind kind = SeriesKind::kLine;
  std::string label;                ///< Legend text; empty = not in the legend.
  std::vector<double> x, y;         ///< Data; NaN points are skipped (lines break there).
  std::optional<Rgba> color;        ///< Default: Categorical(series index).
  double line_width_px = 2.0;
  bool dashed = false;
  Marker marker = Marker::kNone;    ///< Scatter default: circle.
  double marker_size_px = 6.0;
  double opacity = 1.0;             ///< Fill/line opacity (scatter clouds, histogram bars).
  std::vector<Rgba> point_colors;   ///< Optional per-point colours for scatter.
};

struct AxisSpec {
  std::string label;                    ///< With its unit, e.g. "Error [m]".
  std::optional<double> min, max;       ///< Fixed range; otherwise nice ticks around the data.
  std::vector<std::string> categories;  ///< Category names for bar charts (x axis).
  int target_ticks = 6;
};

/// Text placed at a fraction of the plot area (0,0 = bottom-left; 1,1 = top-right).
struct Annotation {
  double x_fraction = 0.02;
  double y_fraction = 0.95;
  std::string text;
};

/// kBest picks the corner whose legend box covers the fewest data points, bars and annotations;
/// kBelow puts the legend in a row under the plot, for charts that fill every corner.
enum class LegendPosition { kBest, kTopRight, kTopLeft, kBottomRight, kBottomLeft, kBelow, kNone };

struct ChartSpec {
  std::string title;
  AxisSpec x, y;
  std::vector<Series> series;
  std::vector<Annotation> annotations;
  LegendPosition legend = LegendPosition::kBest;
  int width_px = 800;
  int height_px = 480;
  bool grid = true;
};

/// Renders a chart as an image. \pre width_px, height_px >= 100.
Image RenderChart(const ChartSpec& spec);
/// Renders the same chart as a standalone SVG document (glyphs as paths, no external refs).
std::string RenderChartSvg(const ChartSpec& spec);

/// Empirical CDF of samples (NaN dropped) as a step series from (min, 0) to (max, 1).
Series EmpiricalCdf(const std::vector<double>& samples, const std::string& label);
/// The p-th percentile (0..100) of samples, linear interpolation between order statistics.
double Percentile(std::vector<double> samples, double p);

/// Histogram of samples in `bins` equal bins over [lo, hi], heights as probability density,
/// plus the fitted normal density (mean and standard deviation of the samples) as a line.
/// Returns {histogram series, fit series}; `fit_mean` / `fit_sd` receive the fit if not null.
std::pair<Series, Series> HistogramWithNormalFit(const std::vector<double>& samples, int bins,
                                                 double lo, double hi, const std::string& label,
                                                 double* fit_mean = nullptr, double* fit_sd = nullptr);

/// A table rendered as an image: header row bold, numbers right-aligned.
struct TableSpec {
  std::string title;
  std::vector<std::string> header;             ///< Column titles with units.
  std::vector<std::vector<std::string>> rows;  ///< Cells, already formatted.
  int width_px = 800;
};
Image RenderTable(const TableSpec& spec);

}  // namespace auf::render
