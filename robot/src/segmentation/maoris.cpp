#include "auf/robot/segmentation/maoris.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "auf/core/error.hpp"
#include "segmentation/free_space_mask.hpp"

namespace auf::robot {

void SegmentationParams::Validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) {
      throw ConfigError(std::string("SegmentationParams.") + field + " = " + std::to_string(value) + ": " + rule);
    }
  };
  require(gap_close_radius_m >= 0 && gap_close_radius_m <= 1, "gap_close_radius_m", gap_close_radius_m, "must be in [0, 1]");
  require(ray_open_radius_m >= 0 && ray_open_radius_m <= 1, "ray_open_radius_m", ray_open_radius_m, "must be in [0, 1]");
  require(max_clutter_area_m2 >= 0, "max_clutter_area_m2", max_clutter_area_m2, "must be >= 0");
  require(min_free_area_m2 >= 0, "min_free_area_m2", min_free_area_m2, "must be >= 0");
  require(bridge_max_gap_m >= 0 && bridge_max_gap_m <= 5, "bridge_max_gap_m", bridge_max_gap_m, "must be in [0, 5]");
  require(bridge_min_support_m > 0 && bridge_min_support_m <= 10, "bridge_min_support_m", bridge_min_support_m,
          "must be in (0, 10]");
  require(bridge_support_fraction > 0 && bridge_support_fraction <= 1, "bridge_support_fraction", bridge_support_fraction,
          "must be in (0, 1]");
  require(alcove_max_width_m >= 0 && alcove_max_width_m <= 10, "alcove_max_width_m", alcove_max_width_m, "must be in [0, 10]");
  require(alcove_max_width_m == 0 || (alcove_min_width_m > 0 && alcove_min_width_m <= alcove_max_width_m),
          "alcove_min_width_m", alcove_min_width_m, "must be in (0, alcove_max_width_m]");
  require(alcove_min_depth_m > 0 && alcove_min_depth_m <= alcove_max_depth_m, "alcove_min_depth_m", alcove_min_depth_m,
          "must be in (0, alcove_max_depth_m]");
  require(alcove_max_depth_m > 0 && alcove_max_depth_m <= 10, "alcove_max_depth_m", alcove_max_depth_m, "must be in (0, 10]");
  require(alcove_min_wall_m > 0 && alcove_min_wall_m <= 10, "alcove_min_wall_m", alcove_min_wall_m, "must be in (0, 10]");
  require(level_step_m > 0 && level_step_m <= 1, "level_step_m", level_step_m, "must be in (0, 1]");
  require(ripple_contour_fraction > 0 && ripple_contour_fraction <= 1, "ripple_contour_fraction",
          ripple_contour_fraction, "must be in (0, 1]");
  require(merge_passage_ratio >= 0 && merge_passage_ratio <= 1, "merge_passage_ratio", merge_passage_ratio, "must be in [0, 1]");
  require(merge_value_ratio >= 0 && merge_value_ratio <= 1, "merge_value_ratio", merge_value_ratio, "must be in [0, 1]");
  require(min_region_area_m2 >= 0, "min_region_area_m2", min_region_area_m2, "must be >= 0");
  require(fragment_area_m2 >= 0, "fragment_area_m2", fragment_area_m2, "must be >= 0");
  require(fragment_contour_fraction > 0 && fragment_contour_fraction <= 1, "fragment_contour_fraction",
          fragment_contour_fraction, "must be in (0, 1]");
  require(fragment_value_ratio >= 0 && fragment_value_ratio <= 1, "fragment_value_ratio", fragment_value_ratio,
          "must be in [0, 1]");
}

int CountRegions(const RegionLabels& labels) {
  std::unordered_set<std::int32_t> ids;
  for (std::int32_t id : labels.labels) {
    if (id != 0) ids.insert(id);
  }
  return static_cast<int>(ids.size());
}

namespace {

cv::Mat Disc(int radius_cells) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius_cells + 1, 2 * radius_cells + 1));
}

int Cells(double metres, double resolution_m) { return static_cast<int>(std::lround(metres / resolution_m)); }

// Step 1: the free space worth segmenting (255) from a trinary map.
cv::Mat CleanFreeSpace(const OccupancyGrid& map, const SegmentationParams& params) {
  const int w = map.width_cells(), h = map.height_cells();
  const double res = map.resolution_m();
  cv::Mat free_mask(h, w, CV_8U), unknown(h, w, CV_8U);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::int8_t v = map.cells()[static_cast<std::size_t>(r) * w + c];
      free_mask.at<std::uint8_t>(r, c) = v == OccupancyGrid::kFree ? 255 : 0;
      unknown.at<std::uint8_t>(r, c) = v == OccupancyGrid::kUnknown ? 255 : 0;
    }
  }
  // Gaps of unknown between free cells (sparse laser rays, unknown speckle) close; walls never do.
  if (const int k = Cells(params.gap_close_radius_m, res); k > 0) {
    cv::Mat closed;
    cv::morphologyEx(free_mask, closed, cv::MORPH_CLOSE, Disc(k));
    free_mask |= closed & unknown;
  }
  // Small obstacle blobs away from the border (clutter, people, chair legs) do not make rooms.
  {
    cv::Mat blocked = free_mask == 0;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(blocked, labels, stats, centroids, 8, CV_32S);
    const double max_cells = params.max_clutter_area_m2 / (res * res);
    std::vector<std::uint8_t> clutter(static_cast<std::size_t>(n), 0);
    for (int label = 1; label < n; ++label) {
      const int x = stats.at<int>(label, cv::CC_STAT_LEFT), y = stats.at<int>(label, cv::CC_STAT_TOP);
      const bool touches_border = x == 0 || y == 0 || x + stats.at<int>(label, cv::CC_STAT_WIDTH) == w ||
                                  y + stats.at<int>(label, cv::CC_STAT_HEIGHT) == h;
      clutter[static_cast<std::size_t>(label)] = !touches_border && stats.at<int>(label, cv::CC_STAT_AREA) <= max_cells;
    }
    for (int r = 0; r < h; ++r) {
      const int* row = labels.ptr<int>(r);
      for (int c = 0; c < w; ++c) {
        if (clutter[static_cast<std::size_t>(row[c])]) free_mask.at<std::uint8_t>(r, c) = 255;
      }
    }
  }
  // Thin free strands reaching into unknown space are laser rays through glass and doorways:
  // open them away. Free space bounded by walls keeps its corners.
  if (const int k = Cells(params.ray_open_radius_m, res); k > 0) {
    cv::Mat opened, near_unknown;
    cv::morphologyEx(free_mask, opened, cv::MORPH_OPEN, Disc(k));
    cv::dilate(unknown & (free_mask == 0), near_unknown, Disc(2 * k + 1));
    free_mask = opened | (free_mask & ~near_unknown);
  }
  // Free islands too small to be a room.
  {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(free_mask, labels, stats, centroids, 4, CV_32S);
    const double min_cells = params.min_free_area_m2 / (res * res);
    for (int label = 1; label < n; ++label) {
      if (stats.at<int>(label, cv::CC_STAT_AREA) < min_cells) free_mask.setTo(0, labels == label);
    }
  }
  return free_mask;
}

// Step 1b: doorways and wall breaks closed along the walls they interrupt. Straight walls come
// from a probabilistic Hough transform over the wall cells; a gap of at most bridge_max_gap_m
// along one of them, with wall cells over at least bridge_min_support_m on both sides of it, is
// drawn shut where it crosses free space. Rooms then meet only where no wall lines up (open
// plans, corridor junctions), and the zones below no longer bulge through their doors.
// Returns the cells closed (255).
cv::Mat BridgeWallGaps(const cv::Mat& walls, cv::Mat& free_mask, const SegmentationParams& params, double res) {
  cv::Mat bridges = cv::Mat::zeros(free_mask.size(), CV_8U);
  const int max_gap = Cells(params.bridge_max_gap_m, res);
  const int support = std::max(2, Cells(params.bridge_min_support_m, res));
  if (max_gap < 1) return bridges;
  cv::Mat near_wall;
  cv::dilate(walls, near_wall, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  std::vector<cv::Vec4i> lines;
  cv::HoughLinesP(walls, lines, 1.0, CV_PI / 180.0, support, 2 * support, max_gap);
  const int need = static_cast<int>(std::ceil(params.bridge_support_fraction * support));
  std::vector<cv::Point> pixels;
  std::vector<std::uint8_t> on_wall;
  std::vector<int> prefix;  // wall pixels before each pixel, for the support on either side of a gap
  for (const cv::Vec4i& line : lines) {
    cv::LineIterator it(near_wall, cv::Point(line[0], line[1]), cv::Point(line[2], line[3]), 8);
    const int n = it.count;
    pixels.resize(static_cast<std::size_t>(n));
    on_wall.resize(pixels.size());
    prefix.assign(pixels.size() + 1, 0);
    for (int k = 0; k < n; ++k, ++it) {
      const auto at = static_cast<std::size_t>(k);
      pixels[at] = it.pos();
      on_wall[at] = near_wall.at<std::uint8_t>(it.pos()) != 0;
      prefix[at + 1] = prefix[at] + on_wall[at];
    }
    for (int k = 0; k < n;) {
      if (on_wall[static_cast<std::size_t>(k)]) {
        ++k;
        continue;
      }
      int end = k;
      while (end < n && !on_wall[static_cast<std::size_t>(end)]) ++end;
      const int gap = end - k;
      if (gap <= max_gap && k >= support && n - end >= support && prefix[k] - prefix[k - support] >= need &&
          prefix[end + support] - prefix[end] >= need) {
        for (int j = k; j < end; ++j) {
          const cv::Point& p = pixels[static_cast<std::size_t>(j)];
          if (free_mask.at<std::uint8_t>(p)) bridges.at<std::uint8_t>(p) = 255;
        }
      }
      k = end;
    }
  }
  free_mask.setTo(0, bridges);
  return bridges;
}

// Step 1c: alcoves (cubicles and bays open onto a corridor) closed across their mouths. A mouth
// joins the ends of two straight walls (probabilistic Hough transform over the wall cells, at
// least alcove_min_wall_m long) that run the same way from it (within 12 degrees), the mouth
// across them (within 15 degrees of square) and alcove_min_width_m to alcove_max_width_m wide,
// with a wall behind it, along the walls, alcove_min_depth_m to alcove_max_depth_m away, and at
// least 80 % of the mouth open. A wall's end is where open space follows the line four and five
// cells on (the transform also cuts long walls into pieces, and may stop a line a few cells short
// of a wall's end). Door jambs face each other and never pair; facing doors across a corridor pair
// but have no wall behind. Returns the cells closed (255).
cv::Mat CloseAlcoves(const cv::Mat& walls, cv::Mat& free_mask, const SegmentationParams& params, double res) {
  cv::Mat closed = cv::Mat::zeros(free_mask.size(), CV_8U);
  if (params.alcove_max_width_m <= 0) return closed;
  const double cos_parallel = std::cos(12.0 * CV_PI / 180.0), sin_square = std::sin(15.0 * CV_PI / 180.0);
  const int min_wall = std::max(2, Cells(params.alcove_min_wall_m, res));
  // The wall cells within 0.3 m of free space: solid blocks of wall or of outside (a binary map's
  // black) cost the transform time and give it lines in every direction.
  cv::Mat near_walls;
  cv::dilate(free_mask, near_walls, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * Cells(0.3, res) + 1, 2 * Cells(0.3, res) + 1)));
  near_walls &= walls;
  std::vector<cv::Vec4i> lines;
  cv::HoughLinesP(near_walls, lines, 1.0, CV_PI / 180.0, std::max(2, min_wall / 2), min_wall, 2);
  // Each line's two ends, with the direction the wall runs from there.
  struct End {
    cv::Point2d at, along;
    std::size_t line;
  };
  // A wall's end: where the line stops and open space follows it (the transform also breaks long
  // walls into pieces; those ends go on as wall).
  const int h = free_mask.rows, w = free_mask.cols;
  auto free_beyond = [&](const cv::Point2d& at, const cv::Point2d& along) {
    for (double t : {4.0, 5.0}) {
      const cv::Point q(static_cast<int>(std::lround(at.x - along.x * t)), static_cast<int>(std::lround(at.y - along.y * t)));
      if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h || !free_mask.at<std::uint8_t>(q)) return false;
    }
    return true;
  };
  std::vector<End> ends;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const cv::Point2d a(lines[i][0], lines[i][1]), b(lines[i][2], lines[i][3]);
    const cv::Point2d v = b - a;
    const double length = std::hypot(v.x, v.y);
    if (length < 1) continue;
    if (free_beyond(a, v / length)) ends.push_back({a, v / length, i});
    if (free_beyond(b, -v / length)) ends.push_back({b, -v / length, i});
  }
  // Ends sorted by x, so that each looks only at those within the widest mouth.
  std::sort(ends.begin(), ends.end(), [](const End& x, const End& y) {
    if (x.at.x != y.at.x) return x.at.x < y.at.x;
    if (x.at.y != y.at.y) return x.at.y < y.at.y;
    return x.line < y.line;
  });
  const double min_width = params.alcove_min_width_m / res, max_width = params.alcove_max_width_m / res;
  const double min_depth = params.alcove_min_depth_m / res, max_depth = params.alcove_max_depth_m / res;
  std::vector<cv::Point> mouth;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    const End& e = ends[i];
    for (std::size_t j = i + 1; j < ends.size() && ends[j].at.x - e.at.x <= max_width; ++j) {
      const End& f = ends[j];
      if (e.line == f.line || e.along.dot(f.along) < cos_parallel) continue;
      const cv::Point2d across = f.at - e.at;
      const double width = std::hypot(across.x, across.y);
      if (width < min_width || width > max_width) continue;
      const cv::Point2d unit = across / width;
      if (std::abs(unit.dot(e.along)) > sin_square || std::abs(unit.dot(f.along)) > sin_square) continue;
      // A wall behind the mouth.
      cv::Point2d inward = e.along + f.along;
      inward /= std::hypot(inward.x, inward.y);
      const cv::Point2d middle = (e.at + f.at) * 0.5;
      double depth = -1;
      for (double t = 1; t <= max_depth; t += 1) {
        const cv::Point q(static_cast<int>(std::lround(middle.x + inward.x * t)), static_cast<int>(std::lround(middle.y + inward.y * t)));
        if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h) break;
        if (!free_mask.at<std::uint8_t>(q)) {
          depth = t;
          break;
        }
      }
      if (depth < min_depth) continue;
      // The mouth crosses open space.
      cv::LineIterator it(free_mask, cv::Point(static_cast<int>(std::lround(e.at.x)), static_cast<int>(std::lround(e.at.y))),
                          cv::Point(static_cast<int>(std::lround(f.at.x)), static_cast<int>(std::lround(f.at.y))), 8);
      mouth.clear();
      for (int k = 0; k < it.count; ++k, ++it) {
        if (free_mask.at<std::uint8_t>(it.pos())) mouth.push_back(it.pos());
      }
      if (static_cast<double>(mouth.size()) < 0.8 * it.count) continue;
      for (const cv::Point& q : mouth) closed.at<std::uint8_t>(q) = 255;
    }
  }
  free_mask.setTo(0, closed);
  return closed;
}

// The zones of a segmentation and their adjacency, merged with a union-find. A zone's value is its
// mean free-space value (a maximum would let the wider disc of a corridor junction speak for the
// whole corridor); an edge's passage is the largest clearance on both sides of the shared
// boundary: half the width of the widest opening between the two zones. (Free-space values are no
// measure of openings: discs of a large room bulge through a door in a thin wall.)
class ZoneGraph {
 public:
  struct Edge {
    std::int64_t length = 0;  ///< Open boundary cells.
    float passage = 0;
    std::int64_t closed = 0;  ///< Boundary cells across a closed gap (door, alcove mouth): never an opening.
  };

  explicit ZoneGraph(int zones)
      : parent_(static_cast<std::size_t>(zones)), area_(parent_.size(), 0), contour_(parent_.size(), 0),
        value_sum_(parent_.size(), 0.0), observed_(parent_.size(), 0), adjacency_(parent_.size()) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  // Builds the graph from zone labels (-1 = not free), the free-space image as levels of `step`
  // metres (< 0: none, value 0), the clearance (metres), the map's own free cells
  // (`observed` != 0) and the cells closed across doors and alcove mouths (`closed`, may be empty).
  static ZoneGraph FromLabels(const cv::Mat& zone, const cv::Mat& levels, double step, const cv::Mat& clearance,
                              const cv::Mat& observed, const cv::Mat& closed, int zones) {
    ZoneGraph graph(zones);
    const int h = zone.rows, w = zone.cols;
    // Boundary cells of one pair of zones come in runs (along a row, the zones above and below a
    // level line): each run is added to the adjacency once.
    struct Run {
      int a = -1, b = -1;
      bool closed = false;
      std::int64_t length = 0;
      float passage = 0;
    };
    Run across, along;
    auto flush = [&graph](Run& run) {
      if (run.length > 0) graph.AddEdge(run.a, run.b, run.closed ? 0 : run.length, run.passage, run.closed ? run.length : 0);
      run.length = 0;
    };
    auto boundary = [&graph, &flush](Run& run, int a, float va, int b, float vb, bool is_closed) {
      if (a == b) return;
      if (a >= 0) graph.contour_[static_cast<std::size_t>(a)] += 1;
      if (b >= 0) graph.contour_[static_cast<std::size_t>(b)] += 1;
      if (a < 0 || b < 0) return;
      if (run.length == 0 || run.a != a || run.b != b || run.closed != is_closed) {
        flush(run);
        run.a = a;
        run.b = b;
        run.closed = is_closed;
        run.passage = std::min(va, vb);
      } else {
        run.passage = std::max(run.passage, std::min(va, vb));
      }
      run.length += 1;
    };
    for (int r = 0; r < h; ++r) {
      const int* row = zone.ptr<int>(r);
      const int* up = r + 1 < h ? zone.ptr<int>(r + 1) : nullptr;
      const int* level_row = levels.ptr<int>(r);
      const float* crow = clearance.ptr<float>(r);
      const float* cup = r + 1 < h ? clearance.ptr<float>(r + 1) : nullptr;
      const std::uint8_t* observed_row = observed.ptr<std::uint8_t>(r);
      const std::uint8_t* closed_row = closed.empty() ? nullptr : closed.ptr<std::uint8_t>(r);
      const std::uint8_t* closed_up = closed.empty() || r + 1 >= h ? nullptr : closed.ptr<std::uint8_t>(r + 1);
      for (int c = 0; c < w; ++c) {
        const int a = row[c];
        if (a >= 0) {
          graph.area_[static_cast<std::size_t>(a)] += 1;
          graph.value_sum_[static_cast<std::size_t>(a)] += static_cast<float>(std::max(level_row[c], 0) * step);
          graph.observed_[static_cast<std::size_t>(a)] += observed_row[c] != 0;
        }
        const bool here_closed = closed_row && closed_row[c];
        boundary(across, a, crow[c], c + 1 < w ? row[c + 1] : -1, c + 1 < w ? crow[c + 1] : 0.0f,
                 here_closed || (closed_row && c + 1 < w && closed_row[c + 1]));
        boundary(along, a, crow[c], up ? up[c] : -1, up ? cup[c] : 0.0f, here_closed || (closed_up && closed_up[c]));
        if (c == 0 && a >= 0) graph.contour_[static_cast<std::size_t>(a)] += 1;
        if (r == 0 && a >= 0) graph.contour_[static_cast<std::size_t>(a)] += 1;
      }
    }
    flush(across);
    flush(along);
    return graph;
  }

  int Find(int zone) {
    auto z = static_cast<std::size_t>(zone);
    while (parent_[z] != static_cast<int>(z)) {
      parent_[z] = parent_[static_cast<std::size_t>(parent_[z])];
      z = static_cast<std::size_t>(parent_[z]);
    }
    return static_cast<int>(z);
  }
  bool IsRoot(int zone) const { return parent_[static_cast<std::size_t>(zone)] == zone; }
  int size() const { return static_cast<int>(parent_.size()); }
  std::int64_t area(int root) const { return area_[static_cast<std::size_t>(root)]; }
  // Cells of the zone the map itself has free (not closed by cleaning): the size the small-zone
  // rules judge, since a fan of laser rays closed into a solid area is large but little seen.
  std::int64_t observed(int root) const { return observed_[static_cast<std::size_t>(root)]; }
  std::int64_t contour(int root) const { return contour_[static_cast<std::size_t>(root)]; }
  double value(int root) const {
    const auto z = static_cast<std::size_t>(root);
    return area_[z] > 0 ? value_sum_[z] / static_cast<double>(area_[z]) : 0.0;
  }
  using Adjacency = std::unordered_map<int, Edge>;
  const Adjacency& neighbours(int root) const { return adjacency_[static_cast<std::size_t>(root)]; }

  // Merges two roots; returns the new root.
  int Merge(int a, int b) {
    if (adjacency_[static_cast<std::size_t>(a)].size() < adjacency_[static_cast<std::size_t>(b)].size()) std::swap(a, b);
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    std::int64_t shared = 0;
    if (auto it = adjacency_[ia].find(b); it != adjacency_[ia].end()) shared = it->second.length + it->second.closed;
    adjacency_[ia].erase(b);
    for (const auto& [n, edge] : adjacency_[ib]) {
      if (n == a) continue;
      auto& back = adjacency_[static_cast<std::size_t>(n)];
      back.erase(b);
      Edge& forward = adjacency_[ia][n];
      forward.length += edge.length;
      forward.closed += edge.closed;
      forward.passage = std::max(forward.passage, edge.passage);
      back[a] = forward;
    }
    adjacency_[ib].clear();
    parent_[ib] = a;
    area_[ia] += area_[ib];
    contour_[ia] += contour_[ib] - 2 * shared;
    value_sum_[ia] += value_sum_[ib];
    observed_[ia] += observed_[ib];
    return a;
  }

  // Detaches a root from everything (a zone dropped from the segmentation).
  void Drop(int root) {
    for (const auto& [n, edge] : adjacency_[static_cast<std::size_t>(root)]) {
      adjacency_[static_cast<std::size_t>(n)].erase(root);
    }
    adjacency_[static_cast<std::size_t>(root)].clear();
    dropped_.insert(root);
  }
  bool IsDropped(int root) const { return dropped_.count(root) != 0; }

 private:
  void AddEdge(int a, int b, std::int64_t length, float passage, std::int64_t closed) {
    Edge& ab = adjacency_[static_cast<std::size_t>(a)][b];
    ab.length += length;
    ab.passage = std::max(ab.passage, passage);
    ab.closed += closed;
    adjacency_[static_cast<std::size_t>(b)][a] = ab;
  }

  std::vector<int> parent_;
  std::vector<std::int64_t> area_;
  std::vector<std::int64_t> contour_;
  std::vector<double> value_sum_;
  std::vector<std::int64_t> observed_;
  std::vector<Adjacency> adjacency_;
  std::unordered_set<int> dropped_;
};

// Step 4: ripples merge into a larger-valued neighbour they share enough contour with.
// Passes in zone order until one merges nothing. A zone's decision depends only on itself, its
// neighbours and their values, so a pass skips the zones no merge has touched since they were
// last looked at (the same merges as looking at every zone, in the same order).
void RemoveRipples(ZoneGraph& graph, double contour_fraction) {
  std::vector<std::uint8_t> touched(static_cast<std::size_t>(graph.size()), 1);
  for (bool changed = true; changed;) {
    changed = false;
    for (int z = 0; z < graph.size(); ++z) {
      if (!graph.IsRoot(z) || !touched[static_cast<std::size_t>(z)]) continue;
      touched[static_cast<std::size_t>(z)] = 0;
      int best = -1;
      std::int64_t best_length = 0;
      for (const auto& [n, edge] : graph.neighbours(z)) {
        if (graph.value(n) < graph.value(z)) continue;
        if (edge.length > best_length || (edge.length == best_length && n < best)) {
          best = n;
          best_length = edge.length;
        }
      }
      if (best >= 0 && static_cast<double>(best_length) >= contour_fraction * static_cast<double>(graph.contour(z))) {
        // The ripple's neighbours see a new zone in its place, of a value at least the ripple's;
        // `best`'s other neighbours see it only lose value, which cannot make them merge.
        for (const auto& [n, edge] : graph.neighbours(z)) touched[static_cast<std::size_t>(n)] = 1;
        touched[static_cast<std::size_t>(graph.Merge(z, best))] = 1;
        changed = true;
      }
    }
  }
}

// Step 5: neighbouring zones of similar value merge, widest passages first.
void MergeSimilar(ZoneGraph& graph, double passage_ratio, double value_ratio) {
  struct Candidate {
    float passage;
    int a, b;
  };
  std::vector<Candidate> candidates;
  for (int z = 0; z < graph.size(); ++z) {
    if (!graph.IsRoot(z)) continue;
    for (const auto& [n, edge] : graph.neighbours(z)) {
      if (z < n) candidates.push_back({edge.passage, z, n});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.passage != y.passage) return x.passage > y.passage;
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  for (const Candidate& candidate : candidates) {
    const int a = graph.Find(candidate.a), b = graph.Find(candidate.b);
    if (a == b) continue;
    const auto it = graph.neighbours(a).find(b);
    if (it == graph.neighbours(a).end()) continue;
    const double low = std::min(graph.value(a), graph.value(b)), high = std::max(graph.value(a), graph.value(b));
    if (it->second.passage >= passage_ratio * low - 1e-6 && low >= value_ratio * high - 1e-6) graph.Merge(a, b);
  }
}

// The roots under `max_cells` cells, smallest first.
std::vector<int> SmallZonesSmallestFirst(const ZoneGraph& graph, std::int64_t max_cells) {
  std::vector<int> order;
  for (int z = 0; z < graph.size(); ++z) {
    if (graph.IsRoot(z) && !graph.IsDropped(z) && graph.observed(z) < max_cells) order.push_back(z);
  }
  std::sort(order.begin(), order.end(), [&graph](int x, int y) {
    return graph.observed(x) != graph.observed(y) ? graph.observed(x) < graph.observed(y) : x < y;
  });
  return order;
}

// The neighbour a root shares the longest boundary with (lowest id on ties; -1 if none) and that
// length: the open boundary, or with `with_closed` all of it.
std::pair<int, std::int64_t> LongestBoundaryNeighbour(const ZoneGraph& graph, int root, bool with_closed) {
  int best = -1;
  std::int64_t best_length = 0;
  for (const auto& [n, edge] : graph.neighbours(root)) {
    const std::int64_t length = edge.length + (with_closed ? edge.closed : 0);
    if (length > best_length || (length == best_length && n < best)) {
      best = n;
      best_length = length;
    }
  }
  return {best, best_length};
}

// Step 6: tiny zones join the neighbour with the longest shared boundary; isolated ones go.
void RemoveTinyZones(ZoneGraph& graph, std::int64_t min_cells) {
  for (int z : SmallZonesSmallestFirst(graph, min_cells)) {
    const int root = graph.Find(z);
    if (graph.observed(root) >= min_cells || graph.IsDropped(root)) continue;
    const int best = LongestBoundaryNeighbour(graph, root, true).first;
    if (best < 0) {
      graph.Drop(root);
    } else {
      graph.Merge(root, best);
    }
  }
}

// Step 6b: small zones open wide onto a neighbour are fragments of it, not rooms (a room behind a
// door shares a door's width of its contour): they merge, smallest first.
void MergeFragments(ZoneGraph& graph, std::int64_t max_cells, double contour_fraction, double value_ratio) {
  for (int z : SmallZonesSmallestFirst(graph, max_cells)) {
    const int root = graph.Find(z);
    if (root != z || graph.observed(root) >= max_cells) continue;
    const auto [best, length] = LongestBoundaryNeighbour(graph, root, false);
    if (best < 0 || static_cast<double>(length) < contour_fraction * static_cast<double>(graph.contour(root))) continue;
    const double low = std::min(graph.value(root), graph.value(best)), high = std::max(graph.value(root), graph.value(best));
    if (low >= value_ratio * high - 1e-6) graph.Merge(root, best);
  }
}

// Labels per cell from the graph's roots, numbered 1..N by first cell; cells outside `keep` get 0.
RegionLabels Relabel(ZoneGraph& graph, const cv::Mat& zone, const cv::Mat& keep, const GridGeometry& geometry) {
  RegionLabels out;
  out.geometry = geometry;
  out.labels.assign(geometry.size(), 0);
  // Each zone's root once (-1: dropped), then the cells in row-major order.
  std::vector<int> root_of(static_cast<std::size_t>(graph.size()));
  for (int z = 0; z < graph.size(); ++z) {
    const int root = graph.Find(z);
    root_of[static_cast<std::size_t>(z)] = graph.IsDropped(root) ? -1 : root;
  }
  std::vector<std::int32_t> id_of_root(root_of.size(), 0);
  std::int32_t regions = 0;
  for (int r = 0; r < zone.rows; ++r) {
    const int* row = zone.ptr<int>(r);
    const std::uint8_t* keep_row = keep.ptr<std::uint8_t>(r);
    for (int c = 0; c < zone.cols; ++c) {
      if (row[c] < 0 || !keep_row[c]) continue;
      const int root = root_of[static_cast<std::size_t>(row[c])];
      if (root < 0) continue;
      std::int32_t& id = id_of_root[static_cast<std::size_t>(root)];
      if (id == 0) id = ++regions;
      out.labels[geometry.Offset({c, r})] = id;
    }
  }
  return out;
}

}  // namespace

SegmentationResult SegmentMap(const OccupancyGrid& map, const SegmentationParams& params, SegmentationLayers layers) {
  params.Validate();
  AUF_CHECK(!map.empty()) << "empty map";
  const int w = map.width_cells(), h = map.height_cells();
  const double res = map.resolution_m();
  const GridGeometry geometry{w, h, res, map.origin().position_m};
  const cv::Mat cleaned = CleanFreeSpace(map, params);
  if (cv::countNonZero(cleaned) == 0) {
    throw EmptyCoverage("segmentation: the map has no free area of at least " + std::to_string(params.min_free_area_m2) + " m2");
  }
  cv::Mat free_mask = cleaned.clone();
  cv::Mat bridges;  // empty unless doorways or alcoves are closed
  if (params.bridge_max_gap_m > 0 || params.alcove_max_width_m > 0) {
    // Wall cells: the map's occupied cells that cleaning left blocked (clutter is not a wall).
    cv::Mat walls(h, w, CV_8U);
    for (int r = 0; r < h; ++r) {
      const std::int8_t* cells = map.cells().data() + static_cast<std::size_t>(r) * w;
      const std::uint8_t* cleaned_row = cleaned.ptr<std::uint8_t>(r);
      std::uint8_t* wall_row = walls.ptr<std::uint8_t>(r);
      for (int c = 0; c < w; ++c) wall_row[c] = cells[c] == OccupancyGrid::kOccupied && !cleaned_row[c] ? 255 : 0;
    }
    bridges = BridgeWallGaps(walls, free_mask, params, res);
    bridges |= CloseAlcoves(walls, free_mask, params, res);
  }
  const bool all_layers = layers == SegmentationLayers::kAll;
  SegmentationResult result;
  cv::Mat distance;
  cv::distanceTransform(free_mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  if (all_layers) {
    result.cleaned.geometry = geometry;
    result.cleaned.labels.assign(geometry.size(), 0);
    result.distance_m.geometry = geometry;
    result.distance_m.values.assign(geometry.size(), 0.0);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const std::size_t at = geometry.Offset({c, r});
        result.cleaned.labels[at] = free_mask.at<std::uint8_t>(r, c) ? 1 : 0;
        result.distance_m.values[at] = distance.at<float>(r, c) * res;
      }
    }
  }
  // The free-space image as levels (multiples of level_step_m).
  const double step = params.level_step_m;
  cv::Mat level = detail::FreeSpaceLevels(free_mask, distance, step / res);
  if (all_layers) result.free_space_m = detail::FreeSpaceFromLevels(level, geometry, step);

  // Step 3: zones of equal value (4-connected). A door in a thin wall lets the discs of a room
  // bulge into the next one, so two rooms of equal value would touch through the doorway and form
  // one zone: a zone is therefore grown from its cores (cells whose clearance is at least
  // merge_passage_ratio of the zone's value) and split where cores only meet through necks.
  // `level` becomes -1 off the free space.
  cv::Mat strong(h, w, CV_8U);
  for (int r = 0; r < h; ++r) {
    int* level_row = level.ptr<int>(r);
    const std::uint8_t* free_row = free_mask.ptr<std::uint8_t>(r);
    const float* distance_row = distance.ptr<float>(r);
    std::uint8_t* strong_row = strong.ptr<std::uint8_t>(r);
    for (int c = 0; c < w; ++c) {
      const double v = level_row[c] * step;
      const bool is_free = free_row[c] != 0;
      level_row[c] = is_free ? static_cast<int>(std::lround(v / step)) : -1;
      strong_row[c] = is_free && distance_row[c] * res >= params.merge_passage_ratio * v - 1e-6 ? 1 : 0;
    }
  }
  cv::Mat zone(h, w, CV_32S, cv::Scalar(-1));
  int zones = 0;
  {
    auto neighbours = [w, h](const cv::Point& p, cv::Point* out) {
      int n = 0;
      if (p.x + 1 < w) out[n++] = {p.x + 1, p.y};
      if (p.x > 0) out[n++] = {p.x - 1, p.y};
      if (p.y + 1 < h) out[n++] = {p.x, p.y + 1};
      if (p.y > 0) out[n++] = {p.x, p.y - 1};
      return n;
    };
    // Flood fill of the equal-level cells reachable from `seed` (through strong cells only when
    // `strong_only`); returns the cells filled.
    std::vector<cv::Point> stack;
    auto fill = [&](const cv::Point& seed, bool strong_only, int id, std::vector<cv::Point>* filled) {
      const int lv = level.at<int>(seed);
      stack.assign(1, seed);
      zone.at<int>(seed) = id;
      if (filled) filled->push_back(seed);
      cv::Point next[4];
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        const int n = neighbours(p, next);
        for (int k = 0; k < n; ++k) {
          const cv::Point& q = next[k];
          if (level.at<int>(q) != lv || zone.at<int>(q) >= 0 || (strong_only && !strong.at<std::uint8_t>(q))) continue;
          zone.at<int>(q) = id;
          if (filled) filled->push_back(q);
          stack.push_back(q);
        }
      }
    };
    // Cores, then the rest of each level zone grown from them breadth-first.
    std::vector<cv::Point> frontier;
    frontier.reserve(static_cast<std::size_t>(cv::countNonZero(free_mask)));
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        if (level.at<int>(r, c) >= 0 && strong.at<std::uint8_t>(r, c) && zone.at<int>(r, c) < 0) {
          fill(cv::Point(c, r), true, zones++, &frontier);
        }
      }
    }
    for (std::size_t head = 0; head < frontier.size(); ++head) {
      const cv::Point p = frontier[head];
      cv::Point next[4];
      const int n = neighbours(p, next);
      for (int k = 0; k < n; ++k) {
        const cv::Point& q = next[k];
        if (level.at<int>(q) != level.at<int>(p) || zone.at<int>(q) >= 0) continue;
        zone.at<int>(q) = zone.at<int>(p);
        frontier.push_back(q);
      }
    }
    // Level zones without a core (ripples in corners) stay whole.
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        if (level.at<int>(r, c) >= 0 && zone.at<int>(r, c) < 0) fill(cv::Point(c, r), false, zones++, nullptr);
      }
    }
  }
  // The closed gaps belong to the zones beside them (nearest first), with no clearance: a bridged
  // door is a boundary and never a passage.
  if (!bridges.empty() && cv::countNonZero(bridges) > 0) {
    auto open_bridge = [&](const cv::Point& q) {
      return q.x >= 0 && q.y >= 0 && q.x < w && q.y < h && bridges.at<std::uint8_t>(q) && zone.at<int>(q) < 0;
    };
    auto next = [](const cv::Point& p) {
      return std::array<cv::Point, 4>{{{p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}}};
    };
    // Breadth-first from the zone cells beside a closed gap, in row-major order.
    std::vector<cv::Point> frontier;
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const cv::Point p(c, r);
        if (zone.at<int>(p) < 0) continue;
        const auto around = next(p);
        if (std::any_of(around.begin(), around.end(), open_bridge)) frontier.push_back(p);
      }
    }
    for (std::size_t head = 0; head < frontier.size(); ++head) {
      const cv::Point p = frontier[head];
      for (const cv::Point& q : next(p)) {
        if (!open_bridge(q)) continue;
        zone.at<int>(q) = zone.at<int>(p);
        frontier.push_back(q);
      }
    }
  }
  cv::Mat& clearance_m = distance;  // metres from here on
  clearance_m *= res;
  cv::Mat original_free(h, w, CV_8U);
  for (int r = 0; r < h; ++r) {
    const std::int8_t* cells = map.cells().data() + static_cast<std::size_t>(r) * w;
    std::uint8_t* out = original_free.ptr<std::uint8_t>(r);
    for (int c = 0; c < w; ++c) out[c] = cells[c] == OccupancyGrid::kFree ? 1 : 0;
  }
  ZoneGraph graph = ZoneGraph::FromLabels(zone, level, step, clearance_m, original_free, bridges, zones);
  if (all_layers) result.grouped = Relabel(graph, zone, cleaned, geometry);
  RemoveRipples(graph, params.ripple_contour_fraction);
  if (all_layers) result.ripples_removed = Relabel(graph, zone, cleaned, geometry);
  MergeSimilar(graph, params.merge_passage_ratio, params.merge_value_ratio);
  if (all_layers) result.merged = Relabel(graph, zone, cleaned, geometry);
  RemoveTinyZones(graph, static_cast<std::int64_t>(std::ceil(params.min_region_area_m2 / (res * res))));
  MergeFragments(graph, static_cast<std::int64_t>(std::ceil(params.fragment_area_m2 / (res * res))),
                 params.fragment_contour_fraction, params.fragment_value_ratio);
  result.regions = Relabel(graph, zone, original_free, geometry);
  result.region_count = CountRegions(result.regions);
  return result;
}

}  // namespace auf::robot
