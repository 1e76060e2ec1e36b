#pragma once
/// \file
/// Room segmentation of the robot's map (AuF initialization, paper Fig. 2 c-f), after MAORIS
/// (Mielle, Magnusson, Lilienthal 2018):
///   1. cleaning of raw SLAM maps: unknown speckle and gaps between laser rays are closed, thin
///      rays into unknown space opened away, small clutter ignored, small free islands dropped;
///      optionally (`bridge_max_gap_m` > 0; off by default) doorways closed: a gap of at most that
///      length in a straight wall (a probabilistic Hough transform over the occupied cells) is drawn
///      shut for the steps below, so rooms meet only where no wall lines up; its cells join the zone
///      beside them. It raises the furnished ipa maps' MCC by 0.01, but on the generated floors it
///      moves the door cells between the corridor and the rooms, and with them the survey grids
///      and path (4030 -> 3945 grid points on the pipeline test's floor A); signal recovery's
///      abnormal-flag precision there fell from 0.48 to 0.40 over three seeds, unexplained yet;
///      Alcoves are closed too (`alcove_max_width_m` > 0; on by default): cubicles and bays open
///      onto a corridor, a mouth 1.5-3.2 m wide between the free ends of two parallel walls of at
///      least 1.5 m that run the same way, with a wall 1-2.5 m behind it. The boundary across a
///      closed door or mouth is no opening for the ripple and fragment rules below (a closed
///      cubicle of 6 m2 shares a third of its contour with the corridor). On the shared maps it
///      splits lab_a_scan's cubicle rows (31 -> 40 segments for 46 rooms, MCC 0.49 -> 0.67; its
///      furnished map 0.49 -> 0.56); lab_f_scan and its furnished map lose 0.004, no other map
///      moves: ipa bare 0.860 -> 0.872, furnished 0.826 -> 0.831, ROSE2 unchanged (0.532); the
///      generated default floors are unchanged. The lines are found on the wall cells within
///      0.3 m of free space (0.5 m: ROSE2's freiburg_building52 0.81 -> 0.75). Chosen in a few
///      runs on those maps: widths up to 3.5-4 m or depths up to 3.5 m cut corridor ends and
///      office_e's bays (ipa 0.834 with 4 m and 3.5 m);
///   2. the free-space image (each cell = radius of the largest inscribed disc covering it);
///   3. grouping of connected cells of equal value into zones, grown from their cores (cells whose
///      clearance is at least merge_passage_ratio of the value), so that the discs of two rooms
///      bulging into each other through a door in a thin wall do not make them one zone;
///   4. ripple removal: a zone whose contour touches one larger-valued neighbour for at least
///      `ripple_contour_fraction` of its length merges into it;
///   5. merging of neighbouring zones of similar value, widest passages first: two zones merge when
///      the passage between them (the largest clearance on their shared boundary: half the
///      opening's width) is at least `merge_passage_ratio` of the smaller zone's value (its mean
///      free-space value) and the values are within `merge_value_ratio`; doors keep rooms apart;
///   6. removal of tiny zones into the neighbour they share most boundary with; then small zones
///      that open wide onto a neighbour of similar value (clutter cutting a room of a raw map into
///      pieces; a room behind a door shares only the door's width) merge into it. A zone's size
///      here counts only the map's own free cells, not those cleaning closed: a fan of laser rays
///      into a room closes into a large area of which the map saw little (on the ROSE2 maps this
///      took map_with_clutter from 25 to 14 segments for its 14 rooms).
/// Every length is in metres, so the same parameters hold at any map resolution. The defaults were
/// chosen once for all maps by a grid search on the development maps (shared/data/maps: ipa bare
/// and furnished, ROSE2), maximising the mean MCC over all three sets together.

#include <cstdint>
#include <vector>

#include "auf/core/types/grid_layers.hpp"
#include "auf/core/types/occupancy_grid.hpp"

namespace auf::robot {

struct SegmentationParams {
  // --- cleaning (raw SLAM maps; harmless on clean ones) ---
  double gap_close_radius_m = 0.10;      ///< Unknown gaps narrower than twice this between free cells close.
  double ray_open_radius_m = 0.15;       ///< Free strands narrower than twice this (laser rays) are removed.
  double max_clutter_area_m2 = 0.25;     ///< Obstacle blobs up to this area inside free space are ignored.
  double min_free_area_m2 = 2.0;         ///< Free components smaller than this are dropped.
  double bridge_max_gap_m = 0.0;         ///< Gaps up to this long in a straight wall (doors) close (0 = off).
  double bridge_min_support_m = 1.0;     ///< Straight wall needed on each side of such a gap.
  double bridge_support_fraction = 0.7;  ///< Share of that length that must be wall cells.
  /// Alcoves (cubicles, bays) closed across their mouths: the mouth between the ends of two
  /// parallel walls of at least alcove_min_wall_m that run the same way, this wide, with a wall
  /// behind within the depths below (0 = off).
  double alcove_max_width_m = 3.2;
  double alcove_min_width_m = 1.5;
  double alcove_min_depth_m = 1.0;
  double alcove_max_depth_m = 2.5;
  double alcove_min_wall_m = 1.5;
  // --- segmentation ---
  double level_step_m = 0.05;            ///< Free-space radius quantisation.
  double ripple_contour_fraction = 0.30; ///< Share of contour with one neighbour that makes a ripple.
  double merge_passage_ratio = 0.80;     ///< Passage half-width / smaller zone value needed to merge.
  double merge_value_ratio = 0.60;       ///< Smaller / larger zone value needed to merge.
  double min_region_area_m2 = 4.0;       ///< Zones smaller than this (a 2 x 2 m closet) join a neighbour.
  double fragment_area_m2 = 8.0;          ///< Zones smaller than this (0 = none) are fragments of a
  double fragment_contour_fraction = 0.2; ///< neighbour they share this share of contour with,
  double fragment_value_ratio = 0.75;     ///< if its value is within this ratio: they merge into it.
  void Validate() const;                 ///< Throws ConfigError naming the field.
};

/// Every stage of a segmentation, for the figures (paper Fig. 2 c-f) and for evaluation.
struct SegmentationResult {
  RegionLabels cleaned;        ///< 1 on the free space that was segmented, 0 elsewhere.
  ScalarField distance_m;      ///< Distance of each cleaned free cell to the nearest non-free cell.
  ScalarField free_space_m;    ///< Free-space image.
  RegionLabels grouped;        ///< Zones of equal free-space value.
  RegionLabels ripples_removed;
  RegionLabels merged;
  RegionLabels regions;        ///< Final regions 1..N on the map's own free cells; 0 elsewhere.
  int region_count = 0;
};

/// Which layers of SegmentationResult SegmentMap fills: all of them (for the figures), or only
/// `regions` and `region_count` (the others left empty: on a 3.4 Mpx map the stage layers are a
/// third of the memory the segmentation touches, and a fresh page costs time).
enum class SegmentationLayers { kAll, kRegionsOnly };

/// Segments a map. Free cells are the map's free cells (ROS convention). Region ids are ordered
/// by each region's first cell in row-major order, so equal inputs give equal labels.
/// \throws ConfigError on bad params; EmptyCoverage when the map has no usable free space.
SegmentationResult SegmentMap(const OccupancyGrid& map, const SegmentationParams& params = {},
                              SegmentationLayers layers = SegmentationLayers::kAll);

/// Number of distinct nonzero labels.
int CountRegions(const RegionLabels& labels);

}  // namespace auf::robot
