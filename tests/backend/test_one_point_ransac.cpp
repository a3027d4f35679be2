// The outlier tests of the image update (backend/one_point_ransac.h) against hand-made
// outliers: eight points seen from a camera whose true pose is 3-4 cm and 1 deg off the
// estimate, so every true match shares one innovation pattern; one wrong match far outside its
// gate, and one just inside it but inconsistent with the others.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "backend/ekf_state.h"
#include "backend/image_measurement.h"
#include "backend/one_point_ransac.h"
#include "core/rotation.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

constexpr double kSigmaPixel_px = 1.0;
constexpr double kChi2Gate = 9.21;         // χ²(2), 99 %
constexpr double kInlierThreshold_px = 2.0;

struct Frame {
  std::unique_ptr<EkfState> state;
  std::vector<std::shared_ptr<PointFeature>> points;
  std::vector<ImagePrediction> predictions;
  std::vector<Eigen::Vector2d> true_px;  // where the points are seen from the true pose
};

Frame MakeFrame(const core::CameraModel& camera) {
  Frame f;
  InterfaceState x;  // the estimate: at the origin, facing +z
  InterfaceSigmas sigmas;
  sigmas.position_m = 0.05;
  sigmas.orientation_rad = 0.03;
  f.state = std::make_unique<EkfState>(x, InterfaceCovariance(x.q_WI, sigmas));
  const Eigen::Vector3d p_true(0.03, -0.02, 0.04);
  const Eigen::Vector4d q_true = core::QuatToWxyz(core::QuatFromRotationVector(Eigen::Vector3d(0.0, 0.017, 0.0)));
  // Points on a wall 2-3 m ahead, spread over the image.
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d y_W(-0.9 + 0.25 * k, (k % 3 - 1) * 0.5, 2.0 + 0.15 * k);
    f.points.push_back(f.state->AddKnownPoint(y_W, 0.0));
    const auto truth = ProjectWorldPoint(camera, p_true, q_true, y_W);
    EXPECT_TRUE(truth.has_value());
    f.true_px.push_back(truth->uv_px);
  }
  for (const auto& point : f.points) {
    const auto prediction = PredictPointFeature(*f.state, camera, *point, kSigmaPixel_px);
    EXPECT_TRUE(prediction.has_value());
    f.predictions.push_back(*prediction);
  }
  return f;
}

// A pixel whose innovation from the prediction has νᵀ S⁻¹ ν = d2, in the direction `dir`.
Eigen::Vector2d AtMahalanobis(const ImagePrediction& p, const Eigen::Vector2d& dir, double d2) {
  const double scale = std::sqrt(d2 / dir.dot(p.S_px2.inverse() * dir));
  return p.uv_px + scale * dir;
}

TEST(OnePointRansac, TrueMatchesSupportEachOther) {
  const auto camera = test::DavisonCamera();
  const Frame f = MakeFrame(*camera);
  std::vector<ImageMatch> matches;
  for (size_t k = 0; k < f.points.size(); ++k) matches.push_back({&f.predictions[k], f.true_px[k]});
  // The true innovations are several pixels, none zero: the test is not trivially passed.
  for (const ImageMatch& m : matches) {
    EXPECT_GT((m.z_px - m.prediction->uv_px).norm(), 2.0 * kInlierThreshold_px);
    EXPECT_LT(MatchMahalanobisSquared(m), kChi2Gate);
  }
  const std::vector<int> support = OnePointRansacSupport(*f.state, matches, kInlierThreshold_px);
  EXPECT_EQ(support, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(OnePointRansac, GateRejectsAFarMatchAndTheJointTestOneJustInsideIt) {
  const auto camera = test::DavisonCamera();
  const Frame f = MakeFrame(*camera);
  std::vector<ImageMatch> matches;
  for (size_t k = 0; k < f.points.size(); ++k) matches.push_back({&f.predictions[k], f.true_px[k]});
  // Match 2 far outside: νᵀ S⁻¹ ν = 25 (5σ). Match 5 just inside (8.5 < 9.21), but against the
  // direction the true pose shifts every other match.
  const Eigen::Vector2d common = f.true_px[5] - f.predictions[5].uv_px;
  matches[2].z_px = AtMahalanobis(f.predictions[2], Eigen::Vector2d(1.0, 0.3), 25.0);
  matches[5].z_px = AtMahalanobis(f.predictions[5], -common, 8.5);

  EXPECT_GT(MatchMahalanobisSquared(matches[2]), kChi2Gate);
  EXPECT_NEAR(MatchMahalanobisSquared(matches[5]), 8.5, 1e-9);
  EXPECT_LT(MatchMahalanobisSquared(matches[5]), kChi2Gate);  // the gate alone would take it

  std::vector<ImageMatch> gated;
  std::vector<int> gated_index;
  for (int k = 0; k < static_cast<int>(matches.size()); ++k) {
    if (MatchMahalanobisSquared(matches[k]) <= kChi2Gate) {
      gated.push_back(matches[k]);
      gated_index.push_back(k);
    }
  }
  EXPECT_EQ(gated_index, (std::vector<int>{0, 1, 3, 4, 5, 6, 7}));
  std::vector<int> support;
  for (const int v : OnePointRansacSupport(*f.state, gated, kInlierThreshold_px)) support.push_back(gated_index[v]);
  EXPECT_EQ(support, (std::vector<int>{0, 1, 3, 4, 6, 7}));
}

TEST(OnePointRansac, OutlierHypothesisSupportsOnlyItself) {
  // With the true matches replaced by a lone wrong one among three true ones, the wrong one's
  // hypothesis moves the state so that no true match agrees with it.
  const auto camera = test::DavisonCamera();
  const Frame f = MakeFrame(*camera);
  std::vector<ImageMatch> matches;
  for (int k : {0, 3, 6}) matches.push_back({&f.predictions[k], f.true_px[k]});
  const Eigen::Vector2d common = f.true_px[7] - f.predictions[7].uv_px;
  matches.push_back({&f.predictions[7], AtMahalanobis(f.predictions[7], -common, 8.0)});
  EXPECT_EQ(OnePointRansacSupport(*f.state, matches, kInlierThreshold_px), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(OnePointRansacSupport(*f.state, {}, kInlierThreshold_px).empty());
}

}  // namespace
}  // namespace mimic::backend
