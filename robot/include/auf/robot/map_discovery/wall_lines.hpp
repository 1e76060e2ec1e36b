#pragma once
/// \file
/// Straight walls in one laser scan, and the absolute heading they give in a building whose walls
/// run along two perpendicular axes (the "Manhattan world" of Coughlan and Yuille, 1999, used as a
/// heading reference in indoor SLAM since). Scan matching only ever corrects a pose against walls
/// that earlier, already drifted poses drew, so a heading error, once in the map, stays: on the 3F
/// floor the final maps were turned by 0.1-0.2 degrees and single scans were off by up to 0.5
/// degrees, which at 10 m puts a wall two 5 cm cells away. A wall seen along one of the building's
/// axes measures the scan's heading directly, to a few hundredths of a degree.
///
/// The axes are taken from the start scan (the start pose defines the map frame, so its heading
/// is exact); walls more than axis_window_rad off an axis (a diagonal wing, furniture)
/// measure nothing. A floor whose walls are mostly off its axes (min_axis_share) gets no heading
/// reference at all.

#include <vector>

#include "auf/core/types/geometry.hpp"

namespace auf::robot {

struct WallLineParams {
  double max_gap_m = 0.1;          ///< Consecutive returns farther apart (plus the beam spacing) lie on two surfaces.
  /// A run of returns splits where one lies farther than this from its chord, and neighbouring
  /// pieces merge again while all their returns lie within this of their joint line.
  double max_deviation_m = 0.04;
  double min_length_m = 1.0;       ///< Shorter lines are not used.
  int min_points = 15;             ///< Nor lines of fewer returns.
  double max_range_m = 12.0;       ///< Returns beyond end a run (far walls: 3 cm noise past 10 m, grazing views).
  double range_sigma_m = 0.01;     ///< Floor of a line's scatter (the laser's range noise up to 10 m).
  void Validate() const;           ///< Throws ConfigError naming the field.
};

/// A straight run of returns, in the laser's frame.
struct WallLine {
  double direction_rad = 0;        ///< Of the line, in (-pi/2, pi/2] (a line has no sense).
  double variance_rad2 = 0;        ///< Of that direction, from the total least squares fit.
  double length_m = 0;
  int points = 0;
};

/// What a sweep shows of its surroundings' walls.
struct ScanWalls {
  std::vector<WallLine> lines;     ///< The straight runs, fitted.
  /// Every surface seen, straight or not (the chords of the pieces the runs split into): the
  /// length the axis share is taken of.
  double surface_length_m = 0;
};

/// The straight runs of returns in a sweep (beam k at first_angle_rad + k * angle_step_rad, range
/// 0 = no return, which does not end a run): runs on one surface split and merged (iterative
/// end-point fit, then neighbours joined while one line holds them), each fitted by total least
/// squares.
ScanWalls ExtractWallLines(const std::vector<float>& ranges_m, double first_angle_rad, double angle_step_rad,
                           const WallLineParams& params);

struct HeadingReferenceParams {
  bool enabled = true;
  WallLineParams lines;
  /// The axes come from the walls of the first scans, as many as give this much wall: the start
  /// scan alone, as a rule. Its heading defines the map frame and is exact; the next ones carry
  /// their matches' heading error (3F seed 1: the first 10 scans put the axes 0.032 degrees off,
  /// while the start scan alone scatters by 0.01 degrees over 20 simulated sweeps).
  double axis_min_length_m = 5.0;
  double axis_window_rad = 0.05;   ///< A wall this close to an axis (by the scan's estimate) measures its heading.
  /// Walls are neither perfectly straight nor perfectly parallel in a real building: each line's
  /// direction variance gets this much more (0.1 degrees).
  double wall_sigma_rad = 0.00175;
  /// A scan's heading measurement is never taken as more precise than this (its lines' errors
  /// are not independent: one laser, one calibration).
  double min_sigma_rad = 0.0005;
  /// Off unless at least this share of the surfaces seen (over every scan) are straight walls
  /// near the axes. The default floors: 0.87-0.89; a hexagonal hall (walls at 90 and +-30
  /// degrees): 0.
  double min_axis_share = 0.5;
  double huber = 3.0;              ///< Robust kernel of the heading measurements (Mahalanobis distance).
  void Validate() const;           ///< Throws ConfigError naming the field.
};

/// An angle folded onto (-pi/4, pi/4]: how far a direction lies from the nearest of two
/// perpendicular axes at 0 and pi/2.
double FoldToAxes(double angle_rad);

/// The axes' direction in the map frame, in (-pi/4, pi/4], from lines seen at known headings:
/// the length-weighted mean of the folded directions on the circle of four times the angle, then
/// the precision-weighted mean of the lines within axis_window_rad of it. `yaw_rad[i]` is the
/// heading of the scan that saw `walls[i]`. False when there are no lines.
bool EstimateAxes(const std::vector<ScanWalls>& walls, const std::vector<double>& yaw_rad,
                  const HeadingReferenceParams& params, double& axes_rad);

/// What one scan's walls say about its heading.
struct HeadingMeasurement {
  bool valid = false;
  double yaw_rad = 0;              ///< The heading that puts its axis-near walls onto the axes.
  double variance_rad2 = 0;
  double axis_length_m = 0;        ///< Length of the walls it used...
  double total_length_m = 0;       ///< ...of every surface it saw (ScanWalls::surface_length_m).
};
/// From the scan's walls at its estimated heading `yaw_rad`, against axes at `axes_rad`.
HeadingMeasurement MeasureHeading(const ScanWalls& walls, double yaw_rad, double axes_rad,
                                  const HeadingReferenceParams& params);

}  // namespace auf::robot
