#include "auf/robot/segmentation/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "auf/core/error.hpp"

namespace auf::robot {
namespace {

// Image pixel (x, y) -> grid cell, top-left aligned; nullopt when outside the grid.
std::optional<CellIndex> ImageToCell(int x, int y, const GridGeometry& g) {
  const int row = g.height_cells - 1 - y;
  if (x >= g.width_cells || row < 0) return std::nullopt;
  return CellIndex{x, row};
}

RegionLabels FromMat(const cv::Mat& labels, const GridGeometry& g) {
  RegionLabels out;
  out.geometry = g;
  out.labels.assign(g.size(), 0);
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      if (const auto cell = ImageToCell(x, y, g)) out.labels[g.Offset(*cell)] = labels.at<int>(y, x);
    }
  }
  return out;
}

// Drops labels of <= min_pixels and renumbers the rest 1..N in order of first appearance.
int Compact(cv::Mat& labels, int min_pixels) {
  std::unordered_map<int, int> count;
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      if (const int id = labels.at<int>(y, x)) ++count[id];
    }
  }
  std::unordered_map<int, int> renumber;
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      int& id = labels.at<int>(y, x);
      if (id == 0) continue;
      if (count[id] <= min_pixels) {
        id = 0;
        continue;
      }
      id = renumber.emplace(id, static_cast<int>(renumber.size()) + 1).first->second;
    }
  }
  return static_cast<int>(renumber.size());
}

}  // namespace

GroundTruth GroundTruthFromGrayImage(const RasterImage& image, const GridGeometry& geometry) {
  cv::Mat white(image.height_px, image.width_px, CV_8U);
  for (int y = 0; y < image.height_px; ++y) {
    for (int x = 0; x < image.width_px; ++x) white.at<std::uint8_t>(y, x) = image.Gray(x, y) > 250 ? 255 : 0;
  }
  GroundTruth truth;
  // ipa: 8-connected white blobs of more than 100 px.
  cv::Mat ipa;
  cv::connectedComponents(white, ipa, 8, CV_32S);
  truth.room_count = Compact(ipa, 100);
  truth.ipa_rooms = FromMat(ipa, geometry);
  // MAORIS: 1-px erosion; each 8-connected component (its outer contour filled, its holes kept, as
  // drawContours with the hierarchy does) is a room; then a 1-px grey-level dilation.
  cv::Mat eroded;
  cv::erode(white, eroded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::Mat components;
  cv::connectedComponents(eroded, components, 8, CV_32S);
  cv::Mat as_float, dilated_float, dilated;
  components.convertTo(as_float, CV_32F);
  cv::dilate(as_float, dilated_float, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  dilated_float.convertTo(dilated, CV_32S);
  Compact(dilated, 0);
  truth.mcc_rooms = FromMat(dilated, geometry);
  return truth;
}

GroundTruth GroundTruthFromColourImage(const RasterImage& image, const GridGeometry& geometry, int min_pixels) {
  std::unordered_map<std::uint32_t, int> count;
  for (int y = 0; y < image.height_px; ++y) {
    for (int x = 0; x < image.width_px; ++x) ++count[image.Rgb(x, y)];
  }
  std::map<std::uint32_t, int> id_of;  // colour -> id, in colour order for determinism
  for (const auto& [colour, n] : count) {
    if (colour != 0 && n >= min_pixels) id_of.emplace(colour, 0);
  }
  int next = 0;
  for (auto& [colour, id] : id_of) id = ++next;
  cv::Mat labels = cv::Mat::zeros(image.height_px, image.width_px, CV_32S);
  for (int y = 0; y < image.height_px; ++y) {
    for (int x = 0; x < image.width_px; ++x) {
      if (const auto it = id_of.find(image.Rgb(x, y)); it != id_of.end()) labels.at<int>(y, x) = it->second;
    }
  }
  GroundTruth truth;
  truth.room_count = next;
  truth.ipa_rooms = FromMat(labels, geometry);
  truth.mcc_rooms = truth.ipa_rooms;
  return truth;
}

GroundTruth GroundTruthFromImage(const RasterImage& image, const GridGeometry& geometry) {
  bool gray = true;
  if (image.channels >= 3) {
    for (int y = 0; y < image.height_px && gray; ++y) {
      for (int x = 0; x < image.width_px; ++x) {
        if (image.at(x, y, 0) != image.at(x, y, 1) || image.at(x, y, 1) != image.at(x, y, 2)) {
          gray = false;
          break;
        }
      }
    }
  }
  return gray ? GroundTruthFromGrayImage(image, geometry) : GroundTruthFromColourImage(image, geometry);
}

namespace {

bool SameGrid(const GridGeometry& a, const GridGeometry& b) {
  return a.width_cells == b.width_cells && a.height_cells == b.height_cells;
}

double Mcc(double tp, double fp, double fn, double tn) {
  const double denominator = std::sqrt((tp + fp) * (tp + fn) * (tn + fp) * (tn + fn));
  return denominator > 0 ? (tp * tn - fp * fn) / denominator : 0.0;
}

}  // namespace

SegmentationScores EvaluateSegmentation(const RegionLabels& segments, const GroundTruth& truth) {
  if (!SameGrid(segments.geometry, truth.ipa_rooms.geometry) || !SameGrid(segments.geometry, truth.mcc_rooms.geometry)) {
    throw InputError("segmentation", 0, "size", "the segmentation and the ground truth differ in size");
  }
  SegmentationScores scores;
  const std::size_t n = segments.labels.size();
  // --- ipa recall / precision over all pixels of segments and rooms > 100 px ---
  {
    std::unordered_map<int, std::int64_t> segment_size;
    for (std::size_t i = 0; i < n; ++i) {
      if (segments.labels[i]) ++segment_size[segments.labels[i]];
    }
    std::unordered_map<int, std::int64_t> room_size;
    for (std::size_t i = 0; i < n; ++i) {
      if (truth.ipa_rooms.labels[i]) ++room_size[truth.ipa_rooms.labels[i]];
    }
    std::map<std::pair<int, int>, std::int64_t> overlap;
    for (std::size_t i = 0; i < n; ++i) {
      const int s = segments.labels[i], g = truth.ipa_rooms.labels[i];
      if (s && g && segment_size[s] > 100 && room_size[g] > 100) ++overlap[{s, g}];
    }
    std::unordered_map<int, std::int64_t> best_for_segment, best_for_room;
    for (const auto& [key, cells] : overlap) {
      best_for_segment[key.first] = std::max(best_for_segment[key.first], cells);
      best_for_room[key.second] = std::max(best_for_room[key.second], cells);
    }
    double precision_sum = 0, overlap_sum = 0, size_sum = 0;
    for (const auto& [s, size] : segment_size) {
      if (size <= 100) continue;
      ++scores.segments;
      precision_sum += static_cast<double>(best_for_segment[s]) / static_cast<double>(size);
      overlap_sum += static_cast<double>(best_for_segment[s]);
      size_sum += static_cast<double>(size);
    }
    scores.precision_mean = scores.segments ? precision_sum / scores.segments : 0.0;
    scores.precision_pooled = size_sum > 0 ? overlap_sum / size_sum : 0.0;
    double recall_sum = 0;
    overlap_sum = size_sum = 0;
    for (const auto& [g, size] : room_size) {
      if (size <= 100) continue;
      ++scores.gt_rooms;
      recall_sum += static_cast<double>(best_for_room[g]) / static_cast<double>(size);
      overlap_sum += static_cast<double>(best_for_room[g]);
      size_sum += static_cast<double>(size);
    }
    scores.recall_mean = scores.gt_rooms ? recall_sum / scores.gt_rooms : 0.0;
    scores.recall_pooled = size_sum > 0 ? overlap_sum / size_sum : 0.0;
  }
  // --- MAORIS MCC over the cells labelled in both ---
  {
    std::map<std::pair<int, int>, std::int64_t> overlap;
    std::map<int, std::int64_t> segment_size, room_size;
    std::int64_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // A GT room exists for the score only through its cells a segment also labels (the
      // reference's compareImagesUnbiased collects both sides from those cells alone): the
      // white specks a GT image has outside the walls, which no segment reaches, add nothing.
      const int s = segments.labels[i], g = truth.mcc_rooms.labels[i];
      if (!s || !g) continue;
      ++overlap[{s, g}];
      ++segment_size[s];
      ++room_size[g];
      ++total;
    }
    struct Pairing {
      std::int64_t cells;
      int segment, room;
    };
    std::vector<Pairing> pairs;
    for (const auto& [key, cells] : overlap) pairs.push_back({cells, key.first, key.second});
    // Segments in order of their largest overlap; each takes the free room it overlaps most.
    std::map<int, std::int64_t> largest;
    for (const Pairing& p : pairs) largest[p.segment] = std::max(largest[p.segment], p.cells);
    std::vector<int> order;
    for (const auto& [s, cells] : largest) order.push_back(s);
    std::stable_sort(order.begin(), order.end(), [&largest](int a, int b) { return largest[a] > largest[b]; });
    std::map<int, std::vector<Pairing>> by_segment;
    for (const Pairing& p : pairs) by_segment[p.segment].push_back(p);
    std::map<int, bool> room_taken;
    double sum = 0;
    for (int s : order) {
      const Pairing* best = nullptr;
      for (const Pairing& p : by_segment[s]) {
        if (room_taken[p.room]) continue;
        if (!best || p.cells > best->cells) best = &p;
      }
      if (!best) continue;
      room_taken[best->room] = true;
      ++scores.matched;
      const double tp = static_cast<double>(best->cells);
      const double fp = static_cast<double>(segment_size[s]) - tp;
      const double fn = static_cast<double>(room_size[best->room]) - tp;
      sum += Mcc(tp, fp, fn, static_cast<double>(total) - tp - fp - fn);
    }
    const std::size_t items = segment_size.size() + room_size.size() - static_cast<std::size_t>(scores.matched);
    scores.mcc = items ? sum / static_cast<double>(items) : 0.0;
  }
  return scores;
}

}  // namespace auf::robot
