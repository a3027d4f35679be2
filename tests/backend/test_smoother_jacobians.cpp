// Every residual of the smoother's window graph against numeric differences, by one generic
// check over the built ceres::Problem (tests/problem_jacobian_check.h): a short window through
// EuRoC's distorted camera with every residual kind the graph makes (reprojections, the
// orientation sensor, the accelerometer, the gyroscope, point priors, the start prior and,
// after a keyframe is marginalized, the linear prior it leaves), the focal scale and the
// alignment's yaw (a SubsetManifold) free. A residual kind added to SmootherGraph is checked
// here without a test of its own; the test fails naming the residual whose Jacobian is wrong.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "backend/smoother/keyframe_input.h"
#include "backend/smoother/smoother_graph.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"
#include "core/rotation.h"
#include "tests/problem_jacobian_check.h"
#include "tests/test_calibrations.h"

namespace mimic::backend::smoother {
namespace {

constexpr double kStep = 1e-6;                // central-difference step (tangent units)
constexpr double kJacobianTolerance = 1e-6;   // relative (tests/problem_jacobian_check.h)
constexpr core::Timestamp_ns kKeyframePeriod_ns = 100'000'000;  // 0.1 s
constexpr core::Timestamp_ns kSamplePeriod_ns = 5'000'000;      // 200 Hz inertial samples
constexpr int kKnownPoints = 2, kUnknownPoints = 10;
constexpr double kMinDepth_m = 2.0, kMaxDepth_m = 4.0;
constexpr double kSpawnBorderFraction = 0.25;  // points spawn in the first view's centre
// The window's inputs are the truth perturbed by these (so no residual is zero).
constexpr double kSigmaPixel_px = 0.5;
constexpr double kSigmaPose_m = 0.02, kSigmaPose_rad = 0.01;
constexpr double kSigmaPoint_m = 0.05;
constexpr double kSigmaVelocity_mps = 0.05;
constexpr double kSigmaSample = 0.05;  // accelerometer [m/s²] and gyroscope [rad/s] noise
constexpr unsigned kSeed = 3;

Eigen::Vector3d Gaussian3(std::mt19937* rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
}

// A smooth path: half a metre a second with a sideways sway, turning by tens of degrees.
Eigen::Vector3d TruePosition(double t_s) {
  return Eigen::Vector3d(0.5 * t_s, 0.1 * std::sin(2.0 * t_s), 0.2 * t_s * t_s);
}
Eigen::Quaterniond TrueOrientation(double t_s) {
  return core::QuatFromRotationVector(Eigen::Vector3d(0.1 * t_s, 0.3 * std::sin(t_s), 0.05));
}

struct TruePoint {
  int id = 0;
  Eigen::Vector3d p_W;
  bool known = false;
};

// The inputs of keyframe k (observations of the points in view, the filter's perturbed estimate,
// an orientation reading, and accelerometer and gyroscope samples since keyframe k − 1).
KeyframeInput MakeKeyframe(int k, const std::vector<TruePoint>& points,
                           const core::CameraModel& camera, std::mt19937* rng) {
  KeyframeInput in;
  in.frame = k;
  in.t_ns = k * kKeyframePeriod_ns;
  const double t_s = core::NanosecondsToSeconds(in.t_ns);
  const Eigen::Vector3d p_true = TruePosition(t_s);
  const Eigen::Quaterniond q_true = TrueOrientation(t_s);
  in.filter.p_WI_m = p_true + Gaussian3(rng, kSigmaPose_m);
  in.filter.q_WI = core::QuatFromRotationVector(Gaussian3(rng, kSigmaPose_rad)) * q_true;
  in.filter.v_W_mps = Eigen::Vector3d(0.5, 0.2, 0.4 * t_s) + Gaussian3(rng, kSigmaVelocity_mps);
  in.filter.P_p_W_m2 = kSigmaPose_m * kSigmaPose_m * Eigen::Matrix3d::Identity();
  in.filter.P_theta_W_rad2 = kSigmaPose_rad * kSigmaPose_rad * Eigen::Matrix3d::Identity();
  std::normal_distribution<double> pixel_noise(0.0, kSigmaPixel_px);
  for (const TruePoint& p : points) {
    Eigen::Vector2d uv;
    if (!camera.Project(q_true.conjugate() * (p.p_W - p_true), &uv) || !camera.IsInImage(uv, 0.0)) {
      continue;
    }
    PointEstimate e;
    e.id = p.id;
    e.known = p.known;
    e.p_W_m = p.known ? p.p_W : Eigen::Vector3d(p.p_W + Gaussian3(rng, kSigmaPoint_m));
    e.P_p_W_m2 = p.known ? Eigen::Matrix3d::Zero()
                         : Eigen::Matrix3d(kSigmaPoint_m * kSigmaPoint_m * Eigen::Matrix3d::Identity());
    in.points.push_back(e);
    in.observations.push_back({p.id, uv + Eigen::Vector2d(pixel_noise(*rng), pixel_noise(*rng))});
  }
  in.z_q_WI = core::QuatFromRotationVector(Gaussian3(rng, kSigmaPose_rad)) * q_true;
  if (k > 0) {
    for (core::Timestamp_ns t = in.t_ns - kKeyframePeriod_ns; t <= in.t_ns; t += kSamplePeriod_ns) {
      // s^W = a − g + b: about gravity's reaction, with the path's acceleration and noise.
      in.accel.push_back({t, Eigen::Vector3d(0.0, 9.81, 0.4) + Gaussian3(rng, kSigmaSample)});
      in.gyro.push_back({t, Eigen::Vector3d(0.1, 0.3, 0.0) + Gaussian3(rng, kSigmaSample)});
    }
  }
  return in;
}

// Every (residual block, parameter block) of the graph's problem passes, and every residual
// kind the graph makes was among those checked.
void ExpectAllJacobiansCorrect(const SmootherGraph& graph, const std::set<std::string>& kinds) {
  const ceres::Problem& problem = graph.problem();
  const test::ProblemJacobianCheck check = test::CheckProblemJacobians(
      problem, [&](ceres::ResidualBlockId id) { return graph.ResidualKindName(id); }, kStep,
      kJacobianTolerance);
  for (const std::string& failure : check.failures) ADD_FAILURE() << failure;
  // All blocks were checked: counted independently of the check, from the problem.
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  int jacobian_blocks = 0;
  for (ceres::ResidualBlockId id : ids) {
    std::vector<double*> blocks;
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    jacobian_blocks += static_cast<int>(blocks.size());
  }
  EXPECT_EQ(check.residual_blocks, graph.num_residual_blocks());
  EXPECT_EQ(check.jacobian_blocks, jacobian_blocks);
  std::set<std::string> checked;
  for (const auto& [name, count] : check.residual_blocks_by_name) {
    if (count > 0) checked.insert(name);
  }
  EXPECT_EQ(checked, kinds);
}

TEST(SmootherGraphJacobians, EveryResidualOfAWindowMatchesNumericDifferences) {
  const std::unique_ptr<core::CameraModel> camera = test::EurocCamera();
  std::mt19937 rng(kSeed);
  std::vector<TruePoint> points;
  const Eigen::Vector3d p0 = TruePosition(0.0);
  const Eigen::Quaterniond q0 = TrueOrientation(0.0);
  std::uniform_real_distribution<double> u(kSpawnBorderFraction * camera->width_px(),
                                           (1.0 - kSpawnBorderFraction) * camera->width_px());
  std::uniform_real_distribution<double> v(kSpawnBorderFraction * camera->height_px(),
                                           (1.0 - kSpawnBorderFraction) * camera->height_px());
  std::uniform_real_distribution<double> depth(kMinDepth_m, kMaxDepth_m);
  for (int i = 0; i < kKnownPoints + kUnknownPoints; ++i) {
    const Eigen::Vector3d ray = camera->Unproject(Eigen::Vector2d(u(rng), v(rng)));
    points.push_back({i, p0 + q0 * (ray * depth(rng)), i < kKnownPoints});
  }

  SmootherOptions options;  // every sensor on, the focal scale and R^WO's yaw estimated
  ASSERT_TRUE(options.noise.use_orientation && options.noise.use_accelerometer &&
              options.noise.use_gyroscope);
  ASSERT_GT(options.start_prior.sigma_focal_scale, 0.0);
  ASSERT_GT(options.start_prior.sigma_alignment_rad, 0.0);
  SmootherGraph graph(options, *camera);
  const std::set<std::string> every_kind = {"reprojection", "orientation", "accelerometer",
                                            "gyroscope",    "point prior", "linear prior"};
  constexpr int kFirstKeyframes = 4;
  for (int k = 0; k < kFirstKeyframes; ++k) graph.AddKeyframe(MakeKeyframe(k, points, *camera, &rng));
  {
    SCOPED_TRACE("the first keyframes with the start prior");
    ExpectAllJacobiansCorrect(graph, every_kind);
  }
  // Marginalizing the first keyframe replaces the start prior with the linear prior it leaves
  // (on rotation blocks too); a solve then moves the values off its linearization point.
  graph.MarginalizeOldest();
  graph.AddKeyframe(MakeKeyframe(kFirstKeyframes, points, *camera, &rng));
  SolverOptions solver;
  solver.max_iterations = 3;
  solver.max_solve_time_s = 10.0;  // the iterations bound the work, not the machine's load
  graph.Solve(solver);
  {
    SCOPED_TRACE("after a marginalization and a solve");
    ExpectAllJacobiansCorrect(graph, every_kind);
  }
}

}  // namespace
}  // namespace mimic::backend::smoother
