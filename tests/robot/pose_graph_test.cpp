#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include "auf/core/error.hpp"
#include "auf/core/rng.hpp"
#include "auf/robot/map_discovery/laser.hpp"
#include "auf/robot/map_discovery/pose_graph.hpp"

namespace auf::robot {
namespace {

// A 10 x 6 m rectangle driven once around, a pose every 0.5 m, turning 90 degrees at each corner.
std::vector<Pose2d> Loop() {
  std::vector<Pose2d> poses;
  Pose2d p{Point2d(0, 0), 0};
  const double sides[4] = {10, 6, 10, 6};
  for (double side : sides) {
    for (double s = 0; s < side - 1e-9; s += 0.5) {
      poses.push_back(p);
      p = ComposePoses(p, Pose2d{Point2d(0.5, 0), 0});
    }
    p.yaw_rad = WrapAngle(p.yaw_rad + M_PI / 2);
  }
  return poses;
}

double MaxError(const std::vector<Pose2d>& a, const std::vector<Pose2d>& b) {
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k].position_m - b[k].position_m).norm());
  return worst;
}

Eigen::Matrix3d Information(double sigma_m, double sigma_rad) {
  return Eigen::Vector3d(1 / (sigma_m * sigma_m), 1 / (sigma_m * sigma_m), 1 / (sigma_rad * sigma_rad)).asDiagonal();
}

TEST(PoseGraph, ComposeAndRelativeAreInverse) {
  const Pose2d a{Point2d(1.5, -2.0), 2.8}, b{Point2d(-0.3, 4.0), -2.9};
  const Pose2d ab = RelativePose(a, b);
  const Pose2d back = ComposePoses(a, ab);
  EXPECT_NEAR((back.position_m - b.position_m).norm(), 0, 1e-12);
  EXPECT_NEAR(WrapAngle(back.yaw_rad - b.yaw_rad), 0, 1e-12);
  // In a's frame, a point straight ahead of a is at (d, 0).
  const Pose2d ahead = RelativePose(a, Pose2d{a.position_m + 2.0 * Point2d(std::cos(a.yaw_rad), std::sin(a.yaw_rad)), a.yaw_rad});
  EXPECT_NEAR(ahead.position_m.x(), 2.0, 1e-12);
  EXPECT_NEAR(ahead.position_m.y(), 0.0, 1e-12);
}

TEST(PoseGraph, RecoversTheTrajectoryFromExactEdgesAndAPoorStart) {
  // Exact relative poses between neighbours and one closure; a start 0.3 m and 0.1 rad off per
  // node. Levenberg-Marquardt with the right Jacobians ends on the truth (node 0 is the gauge).
  const std::vector<Pose2d> truth = Loop();
  Rng rng(3);
  PoseGraph graph;
  graph.AddNode(truth[0]);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    graph.AddNode(Pose2d{truth[k].position_m + Point2d(rng.Normal(0, 0.3), rng.Normal(0, 0.3)),
                         WrapAngle(truth[k].yaw_rad + rng.Normal(0, 0.1))});
  }
  const int n = static_cast<int>(truth.size());
  for (int k = 1; k < n; ++k) graph.AddEdge({k - 1, k, RelativePose(truth[k - 1], truth[k]), Information(0.02, 0.01), 0});
  graph.AddEdge({n - 1, 0, RelativePose(truth[n - 1], truth[0]), Information(0.02, 0.01), 0});
  const double start_cost = graph.Cost();
  const PoseGraphSummary summary = graph.Optimize();
  EXPECT_TRUE(summary.converged);
  EXPECT_DOUBLE_EQ(summary.initial_cost, start_cost);
  EXPECT_LT(summary.final_cost, 1e-12);
  EXPECT_LT(summary.iterations, 20);
  EXPECT_LT(MaxError(graph.poses(), truth), 1e-6);
  EXPECT_EQ(graph.poses()[0], truth[0]);
}

TEST(PoseGraph, ALoopClosureSpreadsTheOdometrysDrift) {
  // Odometry turning 1 % too far at the corners and reading 1 % long: around the loop the chain
  // ends 0.35 m from where it began. One closure back to the start, as a scan match would give
  // it, puts the end back within centimetres and the worst pose within a third of the drift
  // (uniform edges spread a systematic error evenly, where it grew corner by corner).
  const std::vector<Pose2d> truth = Loop();
  const int n = static_cast<int>(truth.size());
  std::vector<Pose2d> dead_reckoned{truth[0]};
  std::vector<Pose2d> odometry;
  for (int k = 1; k < n; ++k) {
    Pose2d step = RelativePose(truth[k - 1], truth[k]);
    step.position_m *= 1.01;
    step.yaw_rad *= 1.01;
    odometry.push_back(step);
    dead_reckoned.push_back(ComposePoses(dead_reckoned.back(), step));
  }
  const double drift = MaxError(dead_reckoned, truth);
  ASSERT_GT(drift, 0.3);
  PoseGraph graph;
  for (const Pose2d& p : dead_reckoned) graph.AddNode(p);
  for (int k = 1; k < n; ++k) graph.AddEdge({k - 1, k, odometry[static_cast<std::size_t>(k) - 1], Information(0.02, 0.01), 0});
  const double unclosed_cost = graph.Cost();
  EXPECT_LT(unclosed_cost, 1e-12);  // the chain alone agrees with its odometry
  graph.AddEdge({n - 1, 0, RelativePose(truth[n - 1], truth[0]), Information(0.01, 0.005), 0});
  graph.Optimize();
  EXPECT_LT(MaxError(graph.poses(), truth), 0.35 * drift);
  EXPECT_LT((graph.poses()[static_cast<std::size_t>(n) - 1].position_m - truth.back().position_m).norm(), 0.05);
}

TEST(PoseGraph, TheRobustKernelBoundsAFalseClosure) {
  // Exact, stiff odometry (quadratic, scan-matched quality) and one false closure, as sure of
  // itself as a scan match, that claims the far corner is 2 m from where it is. Quadratic, it
  // bends the loop by more than that; with Huber's kernel its pull is bounded and the loop
  // bends a third as much. (Against a soft chain no kernel helps: bending costs less than any
  // closure's pull. Discovery therefore also drops closures that disagree after a first solve.)
  const std::vector<Pose2d> truth = Loop();
  const int n = static_cast<int>(truth.size());
  auto solve = [&](double huber) {
    PoseGraph graph;
    for (const Pose2d& p : truth) graph.AddNode(p);
    for (int k = 1; k < n; ++k) graph.AddEdge({k - 1, k, RelativePose(truth[k - 1], truth[k]), Information(0.005, 0.002), 0});
    Pose2d wrong = RelativePose(truth[0], truth[static_cast<std::size_t>(n) / 2]);
    wrong.position_m.x() += 2.0;
    graph.AddEdge({0, n / 2, wrong, Information(0.02, 0.01), huber});
    graph.Optimize();
    return MaxError(graph.poses(), truth);
  };
  const double quadratic = solve(0), robust = solve(3.0);
  EXPECT_GT(quadratic, 2.0);
  EXPECT_LT(robust, 0.4 * quadratic);
}

TEST(PoseGraph, HeadingPriorsTakeOutAHeadingDriftThatNoClosureSees) {
  // Odometry turning 1 % too far at the corners, and no closure: the chain alone keeps the drift
  // (4 corners, 0.063 rad by the end). Absolute heading measurements on every node, as walls
  // along the building's axes give them, put every heading back within their noise, and the
  // positions with them; the gauge stays where it was.
  const std::vector<Pose2d> truth = Loop();
  const int n = static_cast<int>(truth.size());
  PoseGraph graph;
  graph.AddNode(truth[0]);
  for (int k = 1; k < n; ++k) {
    Pose2d step = RelativePose(truth[k - 1], truth[k]);
    step.yaw_rad *= 1.01;
    graph.AddNode(ComposePoses(graph.poses().back(), step));
    graph.AddEdge({k - 1, k, step, Information(0.02, 0.01), 0});
  }
  auto heading_error = [&](const PoseGraph& g) {
    double worst = 0;
    for (int k = 0; k < n; ++k) {
      worst = std::max(worst, std::abs(WrapAngle(g.poses()[static_cast<std::size_t>(k)].yaw_rad - truth[static_cast<std::size_t>(k)].yaw_rad)));
    }
    return worst;
  };
  ASSERT_GT(heading_error(graph), 0.04);
  const double drift_m = MaxError(graph.poses(), truth);
  Rng rng(5);
  for (int k = 1; k < n; ++k) {
    graph.AddHeading({k, WrapAngle(truth[static_cast<std::size_t>(k)].yaw_rad + rng.Normal(0, 0.001)), 1 / (0.001 * 0.001), 3.0});
  }
  EXPECT_EQ(graph.headings().size(), static_cast<std::size_t>(n) - 1);
  graph.Optimize();
  EXPECT_LT(heading_error(graph), 0.004);
  EXPECT_LT(MaxError(graph.poses(), truth), 0.3 * drift_m);
  EXPECT_EQ(graph.poses()[0], truth[0]);
  // A heading prior alone (no edges) is a problem too: it moves its node's heading only.
  PoseGraph lone;
  lone.AddNode(Pose2d{});
  lone.AddNode(Pose2d{Point2d(1, 0), 0.2});
  lone.AddHeading({1, 0.05, 1e4, 0});
  lone.Optimize();
  EXPECT_NEAR(lone.poses()[1].yaw_rad, 0.05, 1e-9);
  EXPECT_EQ(lone.poses()[1].position_m, Point2d(1, 0));
}

TEST(PoseGraph, AnEstimatedScaleTakesOutTheOdometrysLengthError) {
  // A 40 m corridor, a pose every 0.5 m, odometry reading 1 % long with the lateral firmness of
  // scan-matched steps, and four laser fixes along it (the end wall seen from the start: the
  // relative pose of nodes 20, 40, 60 and 80 m / 4 from node 0, to 5 cm). As independent noise
  // on 80 steps, the 1 % adds up to a length the chain holds to 4.5 cm, against 0.4 m of error:
  // the fixes and the chain meet half-way. With the scale as a variable the chain is free to
  // shrink as a whole: the scale comes out at 1 / 1.01 and every pose within 1 cm.
  const int n = 81;
  std::vector<Pose2d> truth;
  for (int k = 0; k < n; ++k) truth.push_back(Pose2d{Point2d(0.5 * k, 0), 0});
  auto solve = [&](bool estimate, double* scale) {
    PoseGraph graph;
    if (estimate) graph.EstimateScale(1.0, 0.02);
    for (int k = 0; k < n; ++k) graph.AddNode(Pose2d{truth[static_cast<std::size_t>(k)].position_m * 1.01, 0});
    for (int k = 1; k < n; ++k) {
      PoseGraphEdge odometry{k - 1, k, Pose2d{Point2d(0.505, 0), 0}, Information(0.005, 0.001), 0};
      odometry.scaled = true;
      graph.AddEdge(odometry);
    }
    for (int k = 20; k < n; k += 20) graph.AddEdge({0, k, RelativePose(truth[0], truth[static_cast<std::size_t>(k)]), Information(0.05, 0.01), 0});
    graph.Optimize();
    *scale = graph.scale();
    return MaxError(graph.poses(), truth);
  };
  double fixed_scale = 0, estimated_scale = 0;
  const double fixed = solve(false, &fixed_scale), estimated = solve(true, &estimated_scale);
  EXPECT_EQ(fixed_scale, 1.0);
  EXPECT_GT(fixed, 0.1);
  EXPECT_NEAR(estimated_scale, 1 / 1.01, 5e-4);
  EXPECT_LT(estimated, 0.01);
  // A scaled edge without an estimated scale is an ordinary edge; a bad prior is refused.
  PoseGraph graph;
  EXPECT_FALSE(graph.estimates_scale());
  EXPECT_THROW(graph.EstimateScale(0.0, 0.01), InputError);
  EXPECT_THROW(graph.EstimateScale(1.0, 0.0), InputError);
  EXPECT_THROW(graph.EstimateScale(1.0, std::nan("")), InputError);
  EXPECT_THROW(graph.EstimateScale(1.0, 0.01, -1.0), InputError);
}

TEST(PoseGraph, DropsTheWeakDirectionOfAMatchAlongACorridor) {
  // A match in a corridor at 30 degrees: firm across it (1 cm), weak along it (10 cm), and firm
  // in heading. With the weak direction dropped nothing is said along the corridor, the rest
  // stays as it was; with the directions closer than the fraction, nothing changes.
  const double a = 30 * M_PI / 180;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  info.topLeftCorner<2, 2>() = r * Eigen::Vector2d(1 / 0.01, 1 / 1e-4).asDiagonal() * r.transpose();
  info(2, 2) = 1e4;
  info(0, 2) = info(2, 0) = 5.0;  // a little coupling of position and heading
  const Eigen::Matrix3d dropped = DropWeakPositionDirection(info, 0.5);
  const Eigen::Vector3d along(std::cos(a), std::sin(a), 0), across(-std::sin(a), std::cos(a), 0);
  EXPECT_NEAR(along.dot(dropped * along), 0.0, 1e-9);
  EXPECT_NEAR(across.dot(dropped * across), across.dot(info * across), 0.01 * across.dot(info * across));
  EXPECT_NEAR(dropped(2, 2), info(2, 2), 0.01 * info(2, 2));
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(dropped).eigenvalues().minCoeff(), -1e-9);
  EXPECT_EQ(DropWeakPositionDirection(info, 0.005), info);  // 1/100 is not below 1/200
  EXPECT_EQ(DropWeakPositionDirection(info, 0.0), info);
}

TEST(PoseGraph, RejectsBadEdgesAndParams) {
  PoseGraph graph;
  graph.AddNode(Pose2d{});
  graph.AddNode(Pose2d{Point2d(1, 0), 0});
  EXPECT_THROW(graph.AddEdge({0, 2, Pose2d{}, Eigen::Matrix3d::Identity(), 0}), InputError);
  EXPECT_THROW(graph.AddEdge({1, 1, Pose2d{}, Eigen::Matrix3d::Identity(), 0}), InputError);
  EXPECT_THROW(graph.AddEdge({0, 1, Pose2d{Point2d(std::nan(""), 0), 0}, Eigen::Matrix3d::Identity(), 0}), InputError);
  EXPECT_THROW(graph.AddEdge({0, 1, Pose2d{}, Eigen::Matrix3d::Identity(), -1}), InputError);
  EXPECT_THROW(graph.AddNode(Pose2d{Point2d(0, 0), std::nan("")}), InputError);
  EXPECT_THROW(graph.AddHeading({2, 0.0, 1.0, 0}), InputError);
  EXPECT_THROW(graph.AddHeading({-1, 0.0, 1.0, 0}), InputError);
  EXPECT_THROW(graph.AddHeading({1, std::nan(""), 1.0, 0}), InputError);
  EXPECT_THROW(graph.AddHeading({1, 0.0, -1.0, 0}), InputError);
  EXPECT_THROW(graph.AddHeading({1, 0.0, 1.0, -1}), InputError);
  PoseGraphParams bad;
  bad.max_iterations = 0;
  EXPECT_THROW(graph.Optimize(bad), ConfigError);
  // No edges: nothing to do, nothing moves.
  const PoseGraphSummary summary = graph.Optimize();
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(graph.poses()[1].position_m, Point2d(1, 0));
}

}  // namespace
}  // namespace auf::robot
