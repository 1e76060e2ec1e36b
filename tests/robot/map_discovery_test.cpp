#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <vector>

#include "auf/core/error.hpp"
#include "auf/core/io/scenario_yaml.hpp"
#include "auf/robot/map_discovery/discovery.hpp"
#include "auf/robot/map_discovery/laser.hpp"
#include "auf/robot/map_discovery/scan_matcher.hpp"
#include "auf/robot/map_discovery/wall_lines.hpp"
#include "auf/robot/world/ap_placement.hpp"

namespace auf::robot {
namespace {

// A 10 x 6 m hall with a 0.1 m wall at x = 6 m, a 1 m door in it, and a 1 m unknown margin.
OccupancyGrid Hall() {
  const double res = 0.05;
  OccupancyGrid map(240, 160, res, Pose2d{Point2d(-1, -1), 0}, OccupancyGrid::kUnknown);
  for (int r = 0; r < 160; ++r) {
    for (int c = 0; c < 240; ++c) {
      const Point2d p = map.CellCenter({c, r});
      const bool inside = p.x() > 0 && p.x() < 10 && p.y() > 0 && p.y() < 6;
      const bool outer_wall = !inside && p.x() > -0.1 && p.x() < 10.1 && p.y() > -0.1 && p.y() < 6.1;
      const bool inner_wall = inside && p.x() > 6 && p.x() < 6.1 && !(p.y() > 2.5 && p.y() < 3.5);
      if (outer_wall || inner_wall) map.at({c, r}) = OccupancyGrid::kOccupied;
      else if (inside) map.at({c, r}) = OccupancyGrid::kFree;
    }
  }
  return map;
}

// A w x h cell map at 5 cm from (-1, -1) m: free where `inside`, 0.1 m walls around it, unknown
// elsewhere.
template <typename Inside>
OccupancyGrid Walled(int w, int h, Inside inside) {
  OccupancyGrid map(w, h, 0.05, Pose2d{Point2d(-1, -1), 0}, OccupancyGrid::kUnknown);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const Point2d p = map.CellCenter({c, r});
      bool wall = false;
      for (const Point2d& d : {Point2d(0.1, 0), Point2d(-0.1, 0), Point2d(0, 0.1), Point2d(0, -0.1)}) wall = wall || inside(p + d);
      if (inside(p)) map.at({c, r}) = OccupancyGrid::kFree;
      else if (wall) map.at({c, r}) = OccupancyGrid::kOccupied;
    }
  }
  return map;
}

// Two 4 x 8 m rooms joined by a bare 16 m corridor 2 m wide, a 1 m unknown margin: along the
// corridor only its ends pin the position.
OccupancyGrid Dumbbell() {
  return Walled(520, 200, [](const Point2d& p) {
    const bool room = (p.x() > 0 && p.x() < 4) || (p.x() > 20 && p.x() < 24);
    return p.x() > 0 && p.x() < 24 && ((room && p.y() > 0 && p.y() < 8) || (p.y() > 3 && p.y() < 5));
  });
}

// A 2 m corridor along x with four 1.5 m side corridors, 9 m long, off it: each side corridor
// is new space the laser saw only at a grazing angle from the main one.
OccupancyGrid Comb() {
  return Walled(480, 240, [](const Point2d& p) {
    bool tooth = false;
    for (double x0 : {2.0, 7.0, 12.0, 17.0}) tooth = tooth || (p.x() > x0 && p.x() < x0 + 1.5 && p.y() > 0 && p.y() < 9);
    return tooth || (p.x() > 0 && p.x() < 21 && p.y() > 0 && p.y() < 2);
  });
}

// A ring corridor 2 m wide around a 12 x 8 m block (outer 16 x 12 m), a 1 m unknown margin.
OccupancyGrid Ring() {
  return Walled(360, 280, [](const Point2d& p) {
    const bool outer = p.x() > 0 && p.x() < 16 && p.y() > 0 && p.y() < 12;
    const bool block = p.x() > 2 && p.x() < 14 && p.y() > 2 && p.y() < 10;
    return outer && !block;
  });
}

TEST(Laser, RangesMatchTheGeometryWithinTheNoise) {
  const OccupancyGrid map = Hall();
  LaserParams params;
  params.dropout_probability = 0;
  Rng rng(3);
  const LaserScan scan = SimulateLaserScan(map, Pose2d{Point2d(2.0, 3.0), 0.0}, params, rng);
  ASSERT_EQ(scan.ranges_m.size(), 1081u);
  // Beam 540 looks along the heading (+x) towards the inner wall at x = 6 m... through the door
  // (y = 3 is in the door), so it ends on the far wall at x = 10 m.
  EXPECT_NEAR(scan.ranges_m[540], 8.0, 0.08);
  // 90 degrees left (beam 900): the wall at y = 6 m.
  EXPECT_NEAR(scan.ranges_m[900], 3.0, 0.08);
  // 90 degrees right (beam 180): the wall at y = 0.
  EXPECT_NEAR(scan.ranges_m[180], 3.0, 0.08);
  // Same seed, same bytes.
  Rng again(3);
  EXPECT_EQ(SimulateLaserScan(map, Pose2d{Point2d(2.0, 3.0), 0.0}, params, again).ranges_m, scan.ranges_m);
}

TEST(Laser, DropsAboutTheConfiguredShareOfBeams) {
  const OccupancyGrid map = Hall();
  const LaserParams params;  // 1.5 % dropouts
  Rng rng(4);
  int dropped = 0, beams = 0;
  for (int k = 0; k < 40; ++k) {
    const LaserScan scan = SimulateLaserScan(map, Pose2d{Point2d(3.0, 3.0), 0.1 * k}, params, rng);
    for (float r : scan.ranges_m) {
      ++beams;
      dropped += r == 0.0f ? 1 : 0;
    }
  }
  EXPECT_NEAR(static_cast<double>(dropped) / beams, 0.015, 0.005);
}

TEST(Odometry, IsExactWithoutNoiseAndDriftsWithIt) {
  OdometryParams exact;
  exact.rotation_from_rotation = exact.rotation_from_translation = 0;
  exact.translation_from_translation = exact.translation_from_rotation = 0;
  exact.translation_scale_error = exact.rotation_scale_error = 0;
  Rng rng(5);
  const Pose2d a{Point2d(1, 1), 0.3}, b{Point2d(1.4, 1.2), 0.5};
  const Pose2d read = SampleOdometry(a, b, a, exact, rng);
  EXPECT_NEAR(read.position_m.x(), b.position_m.x(), 1e-12);
  EXPECT_NEAR(read.position_m.y(), b.position_m.y(), 1e-12);
  EXPECT_NEAR(read.yaw_rad, b.yaw_rad, 1e-12);
  // With the default noise, 20 m straight in 5 cm steps ends some centimetres off, not metres.
  Pose2d truth{Point2d(0, 0), 0}, odometry = truth;
  for (int k = 0; k < 400; ++k) {
    const Pose2d next{truth.position_m + Point2d(0.05, 0), 0};
    odometry = SampleOdometry(truth, next, odometry, OdometryParams{}, rng);
    truth = next;
  }
  const double error = (odometry.position_m - truth.position_m).norm();
  EXPECT_GT(error, 0.05);
  EXPECT_LT(error, 3.0);
}

TEST(Odometry, ReversingIsAsPreciseAsDrivingForward) {
  // 5 m backwards in 5 cm steps: the noise of a short drive, not of two half turns per step
  // (which would scatter the heading by 0.3 rad a step).
  Rng rng(6);
  for (const double step_m : {0.05, -0.05}) {
    Pose2d truth{Point2d(10, 0), 0.2}, odometry = truth;
    for (int k = 0; k < 100; ++k) {
      const Pose2d next{truth.position_m + step_m * Point2d(std::cos(0.2), std::sin(0.2)), 0.2};
      odometry = SampleOdometry(truth, next, odometry, OdometryParams{}, rng);
      truth = next;
    }
    EXPECT_NEAR(truth.position_m.x(), 10 + 100 * step_m * std::cos(0.2), 1e-9);
    EXPECT_LT((odometry.position_m - truth.position_m).norm(), 0.3) << step_m;
    EXPECT_LT(std::abs(WrapAngle(odometry.yaw_rad - truth.yaw_rad)), 0.1) << step_m;
  }
}

// End points of a scan in the robot frame, every third beam.
std::vector<Point2d> EndPoints(const LaserScan& scan, const LaserParams& laser) {
  std::vector<Point2d> points;
  for (std::size_t k = 0; k < scan.ranges_m.size(); k += 3) {
    if (scan.ranges_m[k] <= 0) continue;
    const double angle = -laser.fov_rad / 2 + static_cast<double>(k) * laser.AngleStepRad();
    points.emplace_back(scan.ranges_m[k] * std::cos(angle), scan.ranges_m[k] * std::sin(angle));
  }
  return points;
}

WallMap MapFromScans(const OccupancyGrid& truth, const std::vector<Pose2d>& poses, const LaserParams& laser, Rng& rng) {
  WallMap walls(truth.origin().position_m, truth.resolution_m() * Point2d(truth.width_cells(), truth.height_cells()));
  for (const Pose2d& pose : poses) {
    AddScanToWallMap(walls, SimulateLaserScan(truth, pose, laser, rng).ranges_m, pose, -laser.fov_rad / 2,
                     laser.AngleStepRad(), 2);
  }
  return walls;
}

TEST(ScanMatcher, RecoversAnOdometryErrorAgainstAMapOfEarlierScans) {
  const OccupancyGrid truth = Hall();
  const LaserParams laser;
  Rng rng(5);
  const WallMap walls = MapFromScans(truth, {Pose2d{Point2d(2.0, 3.0), 0.0}, Pose2d{Point2d(2.5, 2.0), 1.0}}, laser, rng);
  ASSERT_GT(walls.segment_count(), 500u);
  const Pose2d at{Point2d(3.0, 2.5), 0.4};
  const std::vector<Point2d> points = EndPoints(SimulateLaserScan(truth, at, laser, rng), laser);
  const ScanMatch match = MatchScan(walls, points, Pose2d{at.position_m + Point2d(0.06, -0.04), at.yaw_rad + 0.02},
                                    ScanMatchParams{});
  ASSERT_TRUE(match.accepted);
  EXPECT_LT((match.pose.position_m - at.position_m).norm(), 0.01);
  EXPECT_LT(std::abs(WrapAngle(match.pose.yaw_rad - at.yaw_rad)), 0.002);
  EXPECT_GT(match.inlier_fraction, 0.8);
  EXPECT_LT(match.rms_m, 0.02);
}

TEST(ScanMatcher, MatchesAThinWallOnTheFaceItSees) {
  // The inner wall (x = 6 to 6.1 m) is mapped from the back room only, so only its right face
  // is in the map; the hall's other walls are mapped looking away from it. A scan from the hall
  // sees the left face 0.1 m from the mapped right face: matched to it, those points would pull
  // the scan by the wall's thickness. They must find no wall instead.
  const OccupancyGrid truth = Hall();
  LaserParams laser;
  laser.noise_near_m = laser.noise_far_m = 0;
  laser.dropout_probability = 0;
  Rng rng(6);
  const WallMap walls = MapFromScans(truth, {Pose2d{Point2d(8.0, 1.5), M_PI}, Pose2d{Point2d(2.0, 3.0), M_PI}}, laser, rng);
  const Pose2d at{Point2d(3.0, 2.5), 0.0};
  const WallMap::Residual left_face = walls.ResidualAt(Point2d(6.0, 1.0), at.position_m);
  EXPECT_FALSE(left_face.valid && left_face.distance_m < 0.3) << "the right face was offered to a point seen from the left";
  const ScanMatch match = MatchScan(walls, EndPoints(SimulateLaserScan(truth, at, laser, rng), laser), at, ScanMatchParams{});
  ASSERT_TRUE(match.accepted);
  EXPECT_LT((match.pose.position_m - at.position_m).norm(), 0.005);
}

TEST(ScanMatcher, FindsAHeadingErrorBeyondGaussNewtonsBasin) {
  // After a turn in place the odometry's heading can be off by 0.065 rad: the far end points then
  // miss their walls by more than outlier_m and Gauss-Newton alone is lost.
  const OccupancyGrid truth = Hall();
  const LaserParams laser;
  Rng rng(9);
  const WallMap walls = MapFromScans(truth, {Pose2d{Point2d(2.0, 3.0), 0.0}, Pose2d{Point2d(2.5, 2.0), 1.0}}, laser, rng);
  const Pose2d at{Point2d(3.0, 2.5), 0.4};
  const std::vector<Point2d> points = EndPoints(SimulateLaserScan(truth, at, laser, rng), laser);
  // In this small hall Gauss-Newton's basin is wider than on a floor (the walls are near), so
  // the error and the search are scaled up together.
  const Pose2d guess{at.position_m + Point2d(0.01, -0.01), at.yaw_rad + 0.22};
  ScanMatchParams wide;
  wide.max_correction_rad = 0.3;
  wide.search_yaw_rad = 0.25;
  const ScanMatch searched = MatchScan(walls, points, guess, wide);
  ASSERT_TRUE(searched.accepted);
  EXPECT_LT((searched.pose.position_m - at.position_m).norm(), 0.01);
  EXPECT_LT(std::abs(WrapAngle(searched.pose.yaw_rad - at.yaw_rad)), 0.002);
  ScanMatchParams no_search = wide;
  no_search.search_yaw_rad = 0;
  const ScanMatch plain = MatchScan(walls, points, guess, no_search);
  EXPECT_TRUE(!plain.accepted || std::abs(WrapAngle(plain.pose.yaw_rad - at.yaw_rad)) > 0.01)
      << "Gauss-Newton alone found the heading: the test no longer shows what the search is for";
}

TEST(ScanMatcher, TakesLargeCorrectionsOnlyFromClearMatches) {
  const OccupancyGrid truth = Hall();
  const LaserParams laser;
  Rng rng(7);
  const WallMap walls = MapFromScans(truth, {Pose2d{Point2d(2.0, 3.0), 0.0}}, laser, rng);
  const Pose2d at{Point2d(2.2, 3.1), 0.1};
  const Pose2d guess{at.position_m + Point2d(0.08, 0.0), at.yaw_rad};
  const std::vector<Point2d> points = EndPoints(SimulateLaserScan(truth, at, laser, rng), laser);
  ScanMatchParams tight;
  tight.max_correction_m = 0.02;
  // A clear match (a return to mapped space after drift) may correct beyond the small gate...
  const ScanMatch clear = MatchScan(walls, points, guess, tight);
  ASSERT_TRUE(clear.accepted);
  EXPECT_LT((clear.pose.position_m - at.position_m).norm(), 0.01);
  // ...a less than clear one may not, and neither may any beyond relocalize_max_m.
  ScanMatchParams strict = tight;
  strict.relocalize_rms_m = clear.rms_m / 2;
  const ScanMatch unclear = MatchScan(walls, points, guess, strict);
  EXPECT_FALSE(unclear.accepted);
  EXPECT_EQ(unclear.pose.position_m, guess.position_m);
  ScanMatchParams short_reach = tight;
  short_reach.relocalize_max_m = 0.05;
  EXPECT_FALSE(MatchScan(walls, points, guess, short_reach).accepted);
  // No map, no match.
  const WallMap empty(Point2d(0, 0), Point2d(1, 1));
  EXPECT_FALSE(MatchScan(empty, {Point2d(1, 0)}, guess, ScanMatchParams{}).accepted);
  ScanMatchParams bad;
  bad.huber_m = 0;
  EXPECT_THROW(bad.Validate(), ConfigError);
  bad = ScanMatchParams{};
  bad.relocalize_inlier_fraction = 1.5;
  EXPECT_THROW(bad.Validate(), ConfigError);
}

// An 80 x 2 m corridor (its ends beyond the laser's 30 m from the middle) with one door recess,
// 1 m wide and 0.3 m deep, at x = 42.5-43.5 m: only its edges pin the position along it.
OccupancyGrid Corridor() {
  const double res = 0.05;
  OccupancyGrid map(1640, 60, res, Pose2d{Point2d(-1, -0.5), 0}, OccupancyGrid::kUnknown);
  for (int r = 0; r < map.height_cells(); ++r) {
    for (int c = 0; c < map.width_cells(); ++c) {
      const Point2d p = map.CellCenter({c, r});
      const bool recess = p.y() < 0 && p.y() > -0.3 && p.x() > 42.5 && p.x() < 43.5;
      const bool inside = p.x() > 0 && p.x() < 80 && ((p.y() > 0 && p.y() < 2) || recess);
      const bool wall = !inside && p.x() > -0.1 && p.x() < 80.1 && p.y() > -0.45 && p.y() < 2.1;
      if (wall) map.at({c, r}) = OccupancyGrid::kOccupied;
      else if (inside) map.at({c, r}) = OccupancyGrid::kFree;
    }
  }
  return map;
}

TEST(ScanMatcher, TakesALargeCorrectionOnlyWhereTheWallsPinItsDirection) {
  // Along a bare corridor only a recess's edges pin the position: a clear-looking match there
  // may not move the estimate beyond the small gate (on 3F three such matches slid it 0.5 m):
  // the relocalisation check rejects it. With degenerate_min_points the degenerate direction is
  // dropped instead, the odometry kept along the corridor.
  const OccupancyGrid truth = Corridor();
  LaserParams laser;  // noise-free: range noise tilts the near walls' segments, which pins every direction a little
  laser.noise_near_m = laser.noise_far_m = 0;
  laser.dropout_probability = 0;
  Rng rng(11);
  const WallMap walls = MapFromScans(truth, {Pose2d{Point2d(38.0, 1.0), 0.0}, Pose2d{Point2d(42.0, 1.0), M_PI}}, laser, rng);
  const Pose2d at{Point2d(40.3, 1.0), 0.0};
  const std::vector<Point2d> points = EndPoints(SimulateLaserScan(truth, at, laser, rng), laser);
  const Pose2d guess{at.position_m + Point2d(0.12, 0.0), at.yaw_rad};
  const ScanMatchParams defaults;
  ScanMatchParams remap;
  remap.degenerate_min_points = 15;
  // Off along and across: the across part is taken, the along part dropped.
  const Pose2d skewed{guess.position_m + Point2d(0.0, 0.04), guess.yaw_rad};
  const ScanMatch along = MatchScan(walls, points, skewed, remap);
  EXPECT_LT(along.points_weakest, remap.degenerate_min_points);
  ASSERT_TRUE(along.accepted);
  EXPECT_NEAR(along.pose.position_m.x(), skewed.position_m.x(), 1e-3);
  EXPECT_NEAR(along.pose.position_m.y(), at.position_m.y(), 0.01);
  const ScanMatchParams no_remap = defaults;
  const ScanMatch checked = MatchScan(walls, points, guess, no_remap);
  EXPECT_LT(checked.points_along_correction, defaults.relocalize_min_points_along);
  EXPECT_FALSE(checked.accepted);
  EXPECT_EQ(checked.pose.position_m, guess.position_m);
  ScanMatchParams unchecked = no_remap;
  unchecked.relocalize_min_points_along = 0;
  const ScanMatch slid = MatchScan(walls, points, guess, unchecked);
  ASSERT_TRUE(slid.accepted) << "without the check the match is clear: the test shows nothing";
  EXPECT_GT((slid.pose.position_m - guess.position_m).norm(), defaults.max_correction_m);
  // In the hall every direction is pinned, and the same correction is taken.
  const OccupancyGrid hall = Hall();
  const WallMap hall_walls = MapFromScans(hall, {Pose2d{Point2d(2.0, 3.0), 0.0}}, laser, rng);
  const Pose2d in_hall{Point2d(2.2, 3.1), 0.1};
  const ScanMatch pinned = MatchScan(hall_walls, EndPoints(SimulateLaserScan(hall, in_hall, laser, rng), laser),
                                     Pose2d{in_hall.position_m + Point2d(0.12, 0.0), in_hall.yaw_rad}, defaults);
  ASSERT_TRUE(pinned.accepted);
  EXPECT_GT(pinned.points_along_correction, defaults.relocalize_min_points_along);
  EXPECT_LT((pinned.pose.position_m - in_hall.position_m).norm(), 0.01);
  unchecked.relocalize_min_points_along = -1;
  EXPECT_THROW(unchecked.Validate(), ConfigError);
  remap.degenerate_min_points = -1;
  EXPECT_THROW(remap.Validate(), ConfigError);
}

// A sweep of the default laser from `pose` inside the closed polygon `corners`, ray-cast
// exactly, with 1 cm range noise.
std::vector<float> PolygonSweep(const std::vector<Point2d>& corners, const Pose2d& pose, Rng& rng) {
  const LaserParams laser;
  std::vector<float> ranges(static_cast<std::size_t>(laser.beams), 0.0f);
  for (int k = 0; k < laser.beams; ++k) {
    const double angle = pose.yaw_rad - laser.fov_rad / 2 + k * laser.AngleStepRad();
    const Point2d d(std::cos(angle), std::sin(angle));
    double nearest = 1e9;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Point2d a = corners[i], b = corners[(i + 1) % corners.size()];
      const Point2d e = b - a, w = a - pose.position_m;
      const double det = d.x() * -e.y() + e.x() * d.y();  // [d, -e] (t, u) = w
      if (std::abs(det) < 1e-12) continue;
      const double t = (w.x() * -e.y() + e.x() * w.y()) / det, u = (d.x() * w.y() - d.y() * w.x()) / det;
      if (t > 0 && u >= 0 && u <= 1) nearest = std::min(nearest, t);
    }
    if (nearest < laser.max_range_m) ranges[static_cast<std::size_t>(k)] = static_cast<float>(nearest + rng.Normal(0, 0.01));
  }
  return ranges;
}

// An 8 x 5 m room turned by `turn_rad` about the origin.
std::vector<Point2d> TurnedRoom(double turn_rad) {
  const Eigen::Rotation2Dd r(turn_rad);
  return {r * Point2d(-4, -2.5), r * Point2d(4, -2.5), r * Point2d(4, 2.5), r * Point2d(-4, 2.5)};
}

TEST(WallLines, FindsARoomsWallsAndTheirDirections) {
  // From inside a room turned by 10 degrees, heading 0.3 rad: its four walls, each along the
  // room's axes (in the laser's frame, less the heading) to a few hundredths of a degree.
  const double turn = 10 * M_PI / 180, yaw = 0.3;
  Rng rng(4);
  const std::vector<float> ranges = PolygonSweep(TurnedRoom(turn), Pose2d{Point2d(0.5, -0.4), yaw}, rng);
  const LaserParams laser;
  const ScanWalls walls = ExtractWallLines(ranges, -laser.fov_rad / 2, laser.AngleStepRad(), WallLineParams{});
  const std::vector<WallLine>& lines = walls.lines;
  ASSERT_GE(lines.size(), 3u);  // the wall behind the laser may lie in its 90-degree blind sector
  double length = 0;
  for (const WallLine& line : lines) {
    // Within 3 sigma of its own stated precision, and that precision is a small fraction of a degree.
    EXPECT_LT(std::abs(FoldToAxes(line.direction_rad + yaw - turn)), 3 * std::sqrt(line.variance_rad2)) << line.length_m;
    EXPECT_GT(line.direction_rad, -M_PI / 2);
    EXPECT_LE(line.direction_rad, M_PI / 2);
    EXPECT_GE(line.length_m, WallLineParams{}.min_length_m);
    EXPECT_GT(line.variance_rad2, 0);
    EXPECT_LT(std::sqrt(line.variance_rad2), 0.003);
    length += line.length_m;
  }
  EXPECT_GT(length, 15.0);  // most of the 26 m of wall
  EXPECT_GE(walls.surface_length_m, length);
  EXPECT_LT(walls.surface_length_m, 26.0);
  // Beams without a return do not split a wall: every 7th beam dropped, or 12 in a row in the
  // middle of a wall (a dark patch 0.16 m wide at 3 m), the same lines.
  std::vector<float> dropped = ranges;
  for (std::size_t k = 0; k < dropped.size(); k += 7) dropped[k] = 0;
  EXPECT_EQ(ExtractWallLines(dropped, -laser.fov_rad / 2, laser.AngleStepRad(), WallLineParams{}).lines.size(), lines.size());
  // Seen from the middle of a 6 x 6 m room, the wall ahead spans beams 360-720.
  Rng square_rng(2);
  const std::vector<float> square =
      PolygonSweep({Point2d(-3, -3), Point2d(3, -3), Point2d(3, 3), Point2d(-3, 3)}, Pose2d{Point2d(0, 0), 0.0}, square_rng);
  const std::size_t square_lines = ExtractWallLines(square, -laser.fov_rad / 2, laser.AngleStepRad(), WallLineParams{}).lines.size();
  std::vector<float> patch = square, far = square;
  for (std::size_t k = 534; k < 546; ++k) {
    patch[k] = 0;
    far[k] = 20.0f;
  }
  EXPECT_EQ(ExtractWallLines(patch, -laser.fov_rad / 2, laser.AngleStepRad(), WallLineParams{}).lines.size(), square_lines);
  // A return from beyond max_range_m ends the surface as a depth step does: two walls ahead.
  EXPECT_EQ(ExtractWallLines(far, -laser.fov_rad / 2, laser.AngleStepRad(), WallLineParams{}).lines.size(), square_lines + 1);
  WallLineParams bad;
  bad.min_points = 2;
  EXPECT_THROW(ExtractWallLines(ranges, -laser.fov_rad / 2, laser.AngleStepRad(), bad), ConfigError);
  bad = WallLineParams{};
  bad.max_deviation_m = std::nan("");
  EXPECT_THROW(ExtractWallLines(ranges, -laser.fov_rad / 2, laser.AngleStepRad(), bad), ConfigError);
}

TEST(WallLines, WallsAlongTheAxesMeasureTheHeading) {
  EXPECT_NEAR(FoldToAxes(M_PI / 2 + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(FoldToAxes(-M_PI + 0.2), 0.2, 1e-12);
  EXPECT_NEAR(FoldToAxes(-M_PI / 4), M_PI / 4, 1e-12);
  EXPECT_NEAR(FoldToAxes(0.7), 0.7, 1e-12);
  EXPECT_NEAR(FoldToAxes(1.0), 1.0 - M_PI / 2, 1e-12);
  // An axis-aligned room with one corner cut off by a 45-degree wall 2.8 m long, seen at heading
  // 0.2 rad. The axes come out at 0 from the true heading; an estimate 0.3 degrees off is
  // measured back to the truth, from the axis walls alone (the diagonal is no axis).
  const std::vector<Point2d> room{Point2d(-4, -2.5), Point2d(2, -2.5), Point2d(4, -0.5), Point2d(4, 2.5), Point2d(-4, 2.5)};
  const double yaw = 0.2;
  Rng rng(9);
  const LaserParams laser;
  const ScanWalls lines =
      ExtractWallLines(PolygonSweep(room, Pose2d{Point2d(-1, 0), yaw}, rng), -laser.fov_rad / 2, laser.AngleStepRad(), WallLineParams{});
  double axes = 1;
  const HeadingReferenceParams params;
  ASSERT_TRUE(EstimateAxes({lines}, {yaw}, params, axes));
  EXPECT_NEAR(axes, 0.0, 0.0015);
  const HeadingMeasurement m = MeasureHeading(lines, yaw + 0.3 * M_PI / 180, axes, params);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.yaw_rad, yaw, 0.0005);
  EXPECT_GE(m.variance_rad2, params.min_sigma_rad * params.min_sigma_rad);
  EXPECT_LT(m.axis_length_m, m.total_length_m - 2.0);  // the diagonal was seen, and not used
  EXPECT_GT(m.axis_length_m, 10.0);
  // Turned by 0.3 rad, the same room's axes are at 0.3 rad; without lines there are none.
  Rng again(9);
  const Eigen::Rotation2Dd r(0.3);
  std::vector<Point2d> turned;
  for (const Point2d& p : room) turned.push_back(r * p);
  const ScanWalls turned_lines = ExtractWallLines(PolygonSweep(turned, Pose2d{r * Point2d(-1, 0), yaw}, again),
                                                  -laser.fov_rad / 2, laser.AngleStepRad(), WallLineParams{});
  ASSERT_TRUE(EstimateAxes({turned_lines}, {yaw}, params, axes));
  EXPECT_NEAR(axes, 0.3, 0.0015);  // a few short walls at 1 cm noise: 0.05 degrees
  EXPECT_FALSE(EstimateAxes({}, {}, params, axes));
  EXPECT_FALSE(MeasureHeading(ScanWalls{}, yaw, 0.0, params).valid);
  HeadingReferenceParams bad;
  bad.axis_window_rad = M_PI / 4;
  EXPECT_THROW(bad.Validate(), ConfigError);
  bad = HeadingReferenceParams{};
  bad.min_axis_share = 1.5;
  EXPECT_THROW(bad.Validate(), ConfigError);
}

// A ring corridor 2 m wide around a 22 x 14 m block (outer 26 x 18 m).
OccupancyGrid BigRing() {
  return Walled(560, 400, [](const Point2d& p) {
    const bool outer = p.x() > 0 && p.x() < 26 && p.y() > 0 && p.y() < 18;
    const bool block = p.x() > 2 && p.x() < 24 && p.y() > 2 && p.y() < 16;
    return outer && !block;
  });
}

// A hexagonal hall, 10 m across its flats: two walls along y, four at +-30 degrees.
OccupancyGrid Hexagon() {
  return Walled(280, 260, [](const Point2d& p) {
    const Point2d q = p - Point2d(6, 5.5);
    for (int k = 0; k < 6; ++k) {
      if (q.x() * std::cos(k * M_PI / 3) + q.y() * std::sin(k * M_PI / 3) > 5.0) return false;
    }
    return true;
  });
}

double MeanHeadingError(const DiscoveryResult& r) {
  double sum = 0;
  for (std::size_t k = 0; k < r.true_path.size(); ++k) {
    sum += std::abs(WrapAngle(r.estimated_path[k].pose.yaw_rad - r.true_path[k].pose.yaw_rad));
  }
  return sum / static_cast<double>(r.true_path.size());
}

TEST(MapDiscovery, WallsAlongTheBuildingsAxesHoldTheHeading) {
  // Around the big ring with three times the P3-DX model's heading noise and turn scale error.
  // With each scan's axis walls as a heading measurement the headings stay within a few
  // hundredths of a degree (measured 0.012-0.018 on seeds 1-4, against 0.044-0.107 without).
  // Before the graph's online edges were measured again by the laser alone
  // (LoopClosureParams::rematch_online_edges) the headings were off by 0.15-0.29 degrees without
  // the reference, and seed 4 had 76 % of its walls right against 97 %; now 97.5 % either way.
  const OccupancyGrid truth = BigRing();
  const Pose2d start{Point2d(1, 6), M_PI / 2};
  DiscoveryParams params;
  params.odometry.rotation_from_rotation *= 3;
  params.odometry.rotation_from_translation *= 3;
  params.odometry.rotation_scale_error *= 3;
  for (std::uint64_t seed : {1, 4}) {
    Rng rng(seed);
    const DiscoveryResult with = DiscoverMap(truth, start, params, rng);
    DiscoveryParams off = params;
    off.heading_reference.enabled = false;
    Rng again(seed);
    const DiscoveryResult without = DiscoverMap(truth, start, off, again);
    EXPECT_GT(with.heading_measurements, with.scans_mapped / 2) << seed;
    EXPECT_GT(with.heading_axis_share, 0.8) << seed;
    EXPECT_NEAR(with.heading_axes_rad, 0.0, 0.001) << seed;
    EXPECT_LT(MeanHeadingError(with), 0.05 * M_PI / 180) << seed;
    EXPECT_GT(MeanHeadingError(without), 2 * MeanHeadingError(with)) << seed;
    EXPECT_GT(with.agreement.wall_cell_accuracy, 0.97) << seed;
    EXPECT_GT(with.agreement.wall_cell_accuracy, without.agreement.wall_cell_accuracy - 0.005) << seed;
    EXPECT_EQ(without.heading_measurements, 0) << seed;
  }
}

TEST(MapDiscovery, AHallOffTwoAxesGetsNoHeadingReference) {
  // Two of the hexagon's six walls lie along an axis: too few for the building to be taken as
  // laid out along two, so no scan is given a heading, and the map is the one without.
  const OccupancyGrid truth = Hexagon();
  const Pose2d start{Point2d(6, 5.5), 0.0};
  Rng rng(1);
  const DiscoveryResult with = DiscoverMap(truth, start, DiscoveryParams{}, rng);
  EXPECT_LT(with.heading_axis_share, DiscoveryParams{}.heading_reference.min_axis_share);
  EXPECT_EQ(with.heading_measurements, 0);
  DiscoveryParams off;
  off.heading_reference.enabled = false;
  Rng again(1);
  EXPECT_EQ(DiscoverMap(truth, start, off, again).map.cells(), with.map.cells());
  DiscoveryParams bad;
  bad.heading_reference.lines.min_length_m = -1;
  EXPECT_THROW(DiscoverMap(truth, start, bad, again), ConfigError);
}

TEST(MapDiscovery, ThePoseGraphKeepsAGoodOnlineMapAsGoodAsItWas) {
  // Around the ring the online matches are right to a few centimetres; the graph, built from
  // the same matches (edges from the scans that drew the walls matched) and the odometry, must
  // not spoil them. (Edges from each scan's predecessor instead, the matches' information
  // chained, lost 6-26 % of the walls on seeds 1-4; one source per scan instead of 8 loses 8 %
  // and 48 % on seeds 2 and 3, and fails here.)
  const OccupancyGrid truth = Ring();
  const Pose2d start{Point2d(1, 6), M_PI / 2};
  DiscoveryResult seed2;
  for (std::uint64_t seed : {2, 3}) {
    Rng rng(seed);
    const DiscoveryResult r = DiscoverMap(truth, start, DiscoveryParams{}, rng);
    EXPECT_GT(r.online_agreement.wall_cell_accuracy, 0.95) << seed;
    EXPECT_GT(r.agreement.wall_cell_accuracy, r.online_agreement.wall_cell_accuracy - 0.01) << seed;
    EXPECT_LT(r.pose_error_mean_m, r.online_pose_error_mean_m + 0.01) << seed;
    EXPECT_LT(r.pose_error_max_m, 0.08) << seed;
    EXPECT_GT(r.pose_graph_shift_mean_m, 0) << seed;  // the graph did run
    if (seed == 2) seed2 = r;
  }
  // Without the graph the online map is the result, unchanged by the graph's bookkeeping.
  DiscoveryParams off;
  off.loop_closure.enabled = false;
  Rng rng(2);
  const DiscoveryResult without = DiscoverMap(truth, start, off, rng);
  EXPECT_EQ(without.map.cells(), seed2.online_map.cells());
  EXPECT_EQ(without.agreement.wall_cell_accuracy, seed2.online_agreement.wall_cell_accuracy);
  EXPECT_EQ(without.pose_error_mean_m, seed2.online_pose_error_mean_m);
  EXPECT_EQ(without.loop_closures, 0);
  EXPECT_EQ(without.pose_graph_shift_mean_m, 0);
}

TEST(MapDiscovery, ARejectedMatchDrawsNoWallsForTheNextScansToMatch) {
  // A noisy heading (odometry noise 6 and 2 times the P3-DX model's) into a side corridor of the
  // comb: on seed 1 the match of one scan is rejected, off by more than the gate allows. Had its
  // walls been mapped, the next scans would match those walls at the wrong heading, and the map
  // would grow from them (measured: walls right 0.52, pose error 0.34 m).
  const OccupancyGrid truth = Comb();
  const Pose2d start{Point2d(1, 1), 0.0};
  DiscoveryParams params;
  params.odometry.rotation_from_translation = 0.03;
  params.odometry.rotation_from_rotation = 0.02;
  Rng rng(1);
  const DiscoveryResult r = DiscoverMap(truth, start, params, rng);
  EXPECT_TRUE(r.complete);
  EXPECT_LT(r.matches_accepted, r.scans_mapped - 1);  // some match was rejected
  EXPECT_GT(r.online_agreement.wall_cell_accuracy, 0.95);
  EXPECT_LT(r.online_pose_error_mean_m, 0.03);
  params.unmatched_walls_after_m = 0;  // every scan's walls mapped
  Rng again(1);
  const DiscoveryResult every = DiscoverMap(truth, start, params, again);
  EXPECT_LT(every.online_agreement.wall_cell_accuracy, 0.8);
  EXPECT_GT(every.online_pose_error_mean_m, 0.1);
}

TEST(MapDiscovery, AlignsAMapPlacedOffAsAWholeBeforeScoringItAgain) {
  // A perfect map turned by 0.5 degrees and shifted: 0.15 m off at its far corner, so the raw
  // score finds few walls; the alignment of the paths recovers the motion and the walls.
  const OccupancyGrid truth = Ring();
  const RigidAlignment off{0.5 * M_PI / 180, Point2d(0.2, -0.1)};
  std::vector<TimedPose> true_path, estimated_path;
  for (int k = 0; k < 40; ++k) {
    const Pose2d p{Point2d(1 + 0.35 * k, k % 2 == 0 ? 1.0 : 11.0), 0.0};
    true_path.push_back({0.1 * k, p});
    estimated_path.push_back({0.1 * k, Pose2d{off.Apply(p.position_m), 0.0}});
  }
  const RigidAlignment back = AlignTrajectory(estimated_path, true_path);
  EXPECT_NEAR(back.rotation_rad, -off.rotation_rad, 1e-9);
  for (std::size_t k = 0; k < true_path.size(); ++k) {
    EXPECT_NEAR((back.Apply(estimated_path[k].pose.position_m) - true_path[k].pose.position_m).norm(), 0.0, 1e-9);
  }
  const OccupancyGrid placed_off = TransformMap(truth, off);
  EXPECT_LT(CompareMaps(placed_off, truth).wall_cell_accuracy, 0.6);
  const MapAgreement aligned = CompareMaps(TransformMap(placed_off, back), truth);
  EXPECT_GT(aligned.wall_cell_accuracy, 0.99);
  EXPECT_GT(aligned.free_cell_accuracy, 0.99);
  EXPECT_THROW(AlignTrajectory(estimated_path, {}), InputError);
  // A run scores its own map both ways.
  Rng rng(2);
  const DiscoveryResult r = DiscoverMap(truth, Pose2d{Point2d(1, 6), M_PI / 2}, DiscoveryParams{}, rng);
  EXPECT_LE(r.aligned_pose_error_mean_m, r.pose_error_mean_m + 1e-12);
  EXPECT_GT(r.aligned_agreement.wall_cell_accuracy, 0.9);
}

TEST(MapDiscovery, ExploresAHallAndItsBackRoom) {
  const OccupancyGrid truth = Hall();
  Rng rng(11);
  const DiscoveryResult result = DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, DiscoveryParams{}, rng);
  EXPECT_TRUE(result.complete);
  EXPECT_GT(result.agreement.free_cell_accuracy, 0.95);
  EXPECT_GT(result.agreement.wall_cell_accuracy, 0.85);  // within one cell; the default floors are measured in the bench
  EXPECT_LT(result.pose_error_max_m, 0.2);
  EXPECT_GT(result.path_length_m, 1.0);
  EXPECT_GT(result.time_s, result.path_length_m / DiscoveryParams{}.speed_mps);
  // The back room (behind the wall at x = 6 m) was seen.
  EXPECT_EQ(result.map.at(*result.map.CellAt(Point2d(8.0, 1.0))), OccupancyGrid::kFree);
  // Deterministic.
  Rng again(11);
  EXPECT_EQ(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, DiscoveryParams{}, again).map.cells(), result.map.cells());
}

// `count` scans 0.4 m apart along +x from `start` on `truth`, with exact odometry (so `odometry`
// is also the true pose); each one's online estimate lies `online_scale` times its true distance
// from the start, and its online match used the walls of the scan `back` before it (one source,
// firm in every direction).
std::vector<MappedScan> ScansAlongX(const OccupancyGrid& truth, const Point2d& start, int count, double online_scale,
                                    int back, Rng& rng) {
  std::vector<MappedScan> scans;
  for (int k = 0; k < count; ++k) {
    const Pose2d at{start + Point2d(0.4 * k, 0.0), 0.0};
    MappedScan m;
    m.scan = SimulateLaserScan(truth, at, LaserParams{}, rng);
    m.odometry = at;
    m.travel_m = 0.4 * k;
    m.moved_m = k > 0 ? 0.4 : 0.0;
    m.variance_m2 = 1e-4;
    m.variance_rad2 = 1e-5;
    m.online = Pose2d{start + Point2d(online_scale * 0.4 * k, 0.0), 0.0};
    if (k > 0) m.sources.push_back(ScanMatch::Source{std::max(0, k - back), 200, Eigen::Vector3d(1e5, 1e5, 1e6).asDiagonal()});
    scans.push_back(m);
  }
  return scans;
}

TEST(PoseGraphRefinement, OnlineEdgesSayWhatTheLaserSaysNotWhatADistortedOnlineMapSays) {
  // Fifty scans along the comb's corridor, whose side corridors' walls pin the position along it.
  // The online estimates are 1 % short along x, as online maps drawn by drifting estimates are
  // (3F seed 8: 0.27 %), and each scan's online match used the walls of the scan five before it.
  // The odometry is exact. Without the rematch each edge's value is the online estimates'
  // relative pose, and the graph's odometry scale bends to them: the path stays 1 % short.
  Rng rng(3);
  const std::vector<MappedScan> scans = ScansAlongX(Comb(), Point2d(0.6, 1.0), 50, 0.99, 5, rng);
  DiscoveryParams params;
  const PoseGraphRefinement rematched = RefineWithPoseGraph(scans, 1.0, params);
  params.loop_closure.rematch_online_edges = false;
  const PoseGraphRefinement online = RefineWithPoseGraph(scans, 1.0, params);
  ASSERT_EQ(rematched.poses.size(), scans.size());
  double worst_rematched = 0, worst_online = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    worst_rematched = std::max(worst_rematched, (rematched.poses[k].position_m - scans[k].odometry.position_m).norm());
    worst_online = std::max(worst_online, (online.poses[k].position_m - scans[k].odometry.position_m).norm());
  }
  // Measured 0.028: the rematched path comes out 0.13 % long on this comb (0.015 with the first
  // pass alone; on the default floors' corridors the pass pair is within 1 mm over 1-4 m).
  EXPECT_LT(worst_rematched, 0.04);
  EXPECT_GT(worst_online, 0.1);  // 1 % of 19.6 m is 0.2 m
  EXPECT_NEAR(rematched.scale, 1.0, 0.003);  // 1.0012
  EXPECT_LT(online.scale, 0.995);  // 0.9915
  EXPECT_THROW(RefineWithPoseGraph({}, 1.0, params), InputError);
  EXPECT_THROW(RefineWithPoseGraph(scans, 0.0, params), InputError);
}

TEST(PoseGraphRefinement, TheSecondRematchPassTakesOutTheCornersPull) {
  // Along the default 3F floor's middle corridor, past its junctions, with exact online estimates
  // and odometry: each edge from the scan 4 m back. In one pass the end points just past a corner
  // that the source did not see match the nearest face it saw and pull every edge short (9 mm in
  // 4 m on these corridors), and the graph's scale follows them; the second pass drops them.
  const ScenarioParams scenario = DefaultScenario();
  Rng floor_rng(scenario.seed);
  const Floor floor = GenerateFloor(scenario.floors[0], 0, floor_rng);
  Rng rng(5);
  const std::vector<MappedScan> scans = ScansAlongX(floor.map, Point2d(14.0, 45.0), 80, 1.0, 10, rng);
  for (const MappedScan& m : scans) ASSERT_EQ(floor.map.at(*floor.map.CellAt(m.odometry.position_m)), OccupancyGrid::kFree);
  DiscoveryParams params;
  params.heading_reference.enabled = false;
  const PoseGraphRefinement two = RefineWithPoseGraph(scans, 1.0, params);
  params.loop_closure.rematch_outlier_m = 0;
  const PoseGraphRefinement one = RefineWithPoseGraph(scans, 1.0, params);
  const double end_two = two.poses.back().position_m.x() - scans.back().odometry.position_m.x();
  const double end_one = one.poses.back().position_m.x() - scans.back().odometry.position_m.x();
  EXPECT_LT(std::abs(end_two), 0.01);  // measured +2.7 mm at 31.6 m
  EXPECT_LT(end_one, -0.015);          // -22 mm: every edge pulled short
  EXPECT_NEAR(two.scale, 1.0, 0.0003);  // 1.00008 (one pass: 0.99936)
  params.loop_closure.rematch_outlier_m = -0.1;
  EXPECT_THROW(params.Validate(), ConfigError);
}

TEST(MapDiscovery, LearnsHowLongItsOdometryReads) {
  // Odometry 5 % long and otherwise noise-free: straight stretches between pinning matches that
  // end where the laser had looked from their start (the corridor, between the rooms) teach the
  // robot the scale (a weak prior here, as there are few).
  const OccupancyGrid truth = Dumbbell();
  DiscoveryParams params;
  params.odometry = OdometryParams{0, 0, 0, 0, 0.05, 0};
  params.calibration_prior_m = 1.0;
  Rng rng(11);
  const DiscoveryResult learned = DiscoverMap(truth, Pose2d{Point2d(2.0, 4.0), 0.0}, params, rng);
  EXPECT_GT(learned.calibration_stretches, 0);
  EXPECT_NEAR(learned.odometry_scale, 1 / 1.05, 0.01);
  // The pose graph estimates it once more from every match and closure; without that it keeps
  // the learned one.
  EXPECT_NEAR(learned.graph_odometry_scale, 1 / 1.05, 0.01);
  EXPECT_NE(learned.graph_odometry_scale, learned.odometry_scale);
  DiscoveryParams kept = params;
  kept.loop_closure.odometry_scale_sigma = 0;
  Rng same(11);
  EXPECT_EQ(DiscoverMap(truth, Pose2d{Point2d(2.0, 4.0), 0.0}, kept, same).graph_odometry_scale, learned.odometry_scale);
  params.calibrate_odometry = false;
  Rng again(11);
  const DiscoveryResult fixed = DiscoverMap(truth, Pose2d{Point2d(2.0, 4.0), 0.0}, params, again);
  EXPECT_EQ(fixed.odometry_scale, 1.0);
  EXPECT_EQ(fixed.calibration_stretches, 0);
  // The learned scale is applied: the odometry's predictions need smaller corrections.
  EXPECT_LT(learned.match_correction_mean_m, fixed.match_correction_mean_m);
  params.calibration_prior_m = 0;
  EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 4.0), 0.0}, params, again), ConfigError);
}

TEST(MapDiscovery, RejectsAStartInAWallAndBadParams) {
  const OccupancyGrid truth = Hall();
  Rng rng(1);
  EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(6.05, 1.0), 0.0}, DiscoveryParams{}, rng), RegionUnreachable);
  DiscoveryParams bad;
  bad.speed_mps = 0;
  EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, bad, rng), ConfigError);
  DiscoveryParams no_closures;
  no_closures.loop_closure.every_scans = 0;
  EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, no_closures, rng), ConfigError);
  DiscoveryParams bad_solver;
  bad_solver.loop_closure.optimizer.initial_damping = 0;
  EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, bad_solver, rng), ConfigError);
  for (double bad_value : {-0.1, 1.5, std::nan("")}) {
    DiscoveryParams bad_weak;
    bad_weak.loop_closure.online_weak_fraction = bad_value;
    EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, bad_weak, rng), ConfigError);
    DiscoveryParams bad_scale;
    bad_scale.loop_closure.odometry_scale_sigma = bad_value < 0 ? bad_value : std::nan("");
    EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, bad_scale, rng), ConfigError);
  }
  for (double bad_m : {-1.0, std::nan("")}) {
    DiscoveryParams bad_walls;
    bad_walls.unmatched_walls_after_m = bad_m;
    EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, bad_walls, rng), ConfigError);
    DiscoveryParams bad_backoff;
    bad_backoff.backoff_m = bad_m;
    EXPECT_THROW(DiscoverMap(truth, Pose2d{Point2d(2.0, 3.0), 0.0}, bad_backoff, rng), ConfigError);
  }
}

}  // namespace
}  // namespace auf::robot
