#pragma once
/// \file
/// Scores of a room segmentation against ground truth, as users compare segmenters
/// (definitions as in shared/data/maps/README.md):
///  - ipa recall / precision (Bormann et al. 2016, `computePrecisionRecall`): GT rooms are the
///    8-connected white (> 250) blobs of the GT image; rooms and segments of <= 100 px are dropped;
///    a room's recall is the share of it covered by its most-overlapping segment, a segment's
///    precision the share of it inside its most-overlapping room. Means of the per-region ratios,
///    and pixel-pooled ratios.
///  - MAORIS per-zone Matthews correlation (Mielle et al. 2018): GT rooms are the filled outer
///    contours of (GT > 250) after a 1-px erosion, dilated by 1 px; only cells labelled in both
///    count (so a GT room no segment reaches, such as a white speck outside the walls, is not
///    scored, as in the reference's compareImagesUnbiased); segments, by their largest overlap,
///    are matched greedily one-to-one to the free GT room they overlap most; each match scores
///    its MCC, each unmatched segment or GT room 0; the map's score is the mean.
/// Colour ground truth (ROSE2) has one room per colour of at least 200 px, black = no room.

#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/raster_image.hpp"

namespace auf::robot {

/// Ground-truth rooms in a map's grid: image row 0 is the grid's top row (as in map images); a
/// GT image of another size is aligned at the top-left corner and cropped (README: ROSE2 GTs can
/// be 1 px off).
struct GroundTruth {
  RegionLabels ipa_rooms;     ///< For recall / precision.
  RegionLabels mcc_rooms;     ///< For the MCC.
  int room_count = 0;         ///< Rooms in ipa_rooms.
};

/// ipa-style GT: a gray image, rooms white, closed off by black lines.
GroundTruth GroundTruthFromGrayImage(const RasterImage& image, const GridGeometry& geometry);
/// ROSE2-style GT: one flat colour per room (>= min_pixels), black = no room.
GroundTruth GroundTruthFromColourImage(const RasterImage& image, const GridGeometry& geometry, int min_pixels = 200);
/// Gray-valued images (every pixel R = G = B) are ipa style, others colour.
GroundTruth GroundTruthFromImage(const RasterImage& image, const GridGeometry& geometry);

struct SegmentationScores {
  double recall_mean = 0;       ///< ipa recall, mean of per-room ratios, [0, 1].
  double precision_mean = 0;    ///< ipa precision, mean of per-segment ratios.
  double recall_pooled = 0;     ///< Pixel-pooled recall.
  double precision_pooled = 0;  ///< Pixel-pooled precision.
  double mcc = 0;               ///< MAORIS mean per-zone MCC, [-1, 1].
  int segments = 0;             ///< Segments (> 100 px) scored by ipa.
  int gt_rooms = 0;             ///< GT rooms (> 100 px).
  int matched = 0;              ///< One-to-one matches in the MCC.
};

/// Scores `segments` (same geometry as the GT). \throws InputError if the geometries differ.
SegmentationScores EvaluateSegmentation(const RegionLabels& segments, const GroundTruth& truth);

}  // namespace auf::robot
