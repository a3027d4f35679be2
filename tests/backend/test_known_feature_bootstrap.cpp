// The PnP bootstrap (backend/known_feature_bootstrap.h): the pose from known points and their
// pixels against a known truth (both camera models), its covariance against Monte Carlo, the
// search + PnP on a rendered image, Davison's frame 0, and the `filter.bootstrap` options.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "backend/estimator.h"
#include "backend/filter_options.h"
#include "backend/image_measurement.h"
#include "backend/known_feature_bootstrap.h"
#include "core/config.h"
#include "core/error.h"
#include "core/rotation.h"
#include "frontend/corner_detector.h"
#include "frontend/image_patch.h"
#include "tests/test_calibrations.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"

namespace mimic::backend {
namespace {

using ::testing::HasSubstr;

constexpr double kPoseTolerance = 1e-6;  // m and rad, for exact pixels

struct Pose {
  Eigen::Vector3d p_WI_m;
  Eigen::Quaterniond q_WI;
};

Eigen::Vector2d ProjectOrDie(const core::CameraModel& camera, const Pose& pose,
                             const Eigen::Vector3d& p_W_m) {
  const auto projection = ProjectWorldPoint(camera, pose.p_WI_m, core::QuatToWxyz(pose.q_WI), p_W_m);
  EXPECT_TRUE(projection.has_value());
  return projection ? projection->uv_px : Eigen::Vector2d::Zero();
}

// World points seen from `pose`: at the given pixels and depths along the optical axis.
std::vector<Eigen::Vector3d> PointsAtPixels(const core::CameraModel& camera, const Pose& pose,
                                            const std::vector<Eigen::Vector2d>& uv_px,
                                            const std::vector<double>& depths_m) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < uv_px.size(); ++i) {
    const Eigen::Vector3d y_I = camera.Unproject(uv_px[i]) * depths_m[i];
    out.push_back(pose.p_WI_m + pose.q_WI * y_I);
  }
  return out;
}

double RotationError_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// Random poses looking at points spread over the image at 0.5-3 m, planar (a rectangle, as the
// known features) or not, through both camera models: the pose comes back to 1e-6.
TEST(SolveKnownFeaturePose, RecoversTheTruePoseFromExactPixels) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto davison = test::DavisonCamera();
  const auto euroc = test::EurocCamera();
  const KnownFeatureBootstrapOptions options;
  int cases = 0;
  for (const core::CameraModel* camera : {davison.get(), euroc.get()}) {
    const double w = camera->width_px(), h = camera->height_px();
    for (int trial = 0; trial < 20; ++trial) {
      const Pose truth{Eigen::Vector3d(unit(rng), unit(rng), unit(rng)),
                       core::QuatFromRotationVector(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)))};
      std::vector<Eigen::Vector3d> p_W_m;
      if (trial % 2 == 0) {
        // A rectangle 0.4 m x 0.3 m, 1-2 m ahead, tilted: the known features' case.
        const Eigen::Vector3d centre_I(0.1 * unit(rng), 0.1 * unit(rng), 1.5 + 0.5 * unit(rng));
        const Eigen::Matrix3d R_tilt = core::QuatFromRotationVector(0.4 * Eigen::Vector3d(unit(rng), unit(rng), 0.0)).toRotationMatrix();
        for (const auto& corner : {Eigen::Vector2d(0.2, 0.15), Eigen::Vector2d(-0.2, 0.15),
                                   Eigen::Vector2d(0.2, -0.15), Eigen::Vector2d(-0.2, -0.15)}) {
          const Eigen::Vector3d y_I = centre_I + R_tilt * Eigen::Vector3d(corner.x(), corner.y(), 0.0);
          p_W_m.push_back(truth.p_WI_m + truth.q_WI * y_I);
        }
      } else {
        std::vector<Eigen::Vector2d> uv;
        std::vector<double> depths;
        for (int i = 0; i < 6; ++i) {
          uv.emplace_back(0.5 * w + 0.4 * w * unit(rng), 0.5 * h + 0.4 * h * unit(rng));
          depths.push_back(1.75 + 1.25 * unit(rng));
        }
        p_W_m = PointsAtPixels(*camera, truth, uv, depths);
      }
      std::vector<Eigen::Vector2d> uv_px;
      for (const auto& p : p_W_m) uv_px.push_back(ProjectOrDie(*camera, truth, p));
      const KnownFeaturePose pose = SolveKnownFeaturePose(*camera, p_W_m, uv_px, options);
      ASSERT_TRUE(pose.ok) << "trial " << trial << ": " << pose.failure;
      EXPECT_LT((pose.p_WI_m - truth.p_WI_m).norm(), kPoseTolerance) << "trial " << trial;
      EXPECT_LT(RotationError_rad(pose.q_WI, truth.q_WI), kPoseTolerance) << "trial " << trial;
      EXPECT_LT(pose.max_reprojection_error_px, 1e-6);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 40);
}

// With noise on the pixels, the pose errors are distributed as the covariance says: the
// average NEES of the 6-dof error over 400 trials is inside the chi-square 95 % bounds. The
// noise is 0.1 px: the rectangle spans only 60 x 40 px, and at 1 px the errors (0.1 rad,
// 6 cm) reach the non-linear range of the planar pose ambiguity (a rotation about y traded
// for a shift along x), where no Gaussian describes them (mean NEES 15 at 1 px, 6.5 at 0.2 px).
TEST(SolveKnownFeaturePose, CovarianceMatchesTheNoise) {
  const auto camera = test::DavisonCamera();
  const Pose truth{Eigen::Vector3d(0.02, -0.01, -0.6), core::QuatFromRotationVector(Eigen::Vector3d(0.05, -0.1, 0.02))};
  const std::vector<Eigen::Vector3d> p_W_m = {{0.105, 0.07425, 0.0}, {-0.105, 0.07425, 0.0},
                                              {0.105, -0.07425, 0.0}, {-0.105, -0.07425, 0.0}};
  std::vector<Eigen::Vector2d> uv_true;
  for (const auto& p : p_W_m) uv_true.push_back(ProjectOrDie(*camera, truth, p));
  KnownFeatureBootstrapOptions options;
  options.sigma_pixel_px = 0.1;
  options.max_reprojection_error_px = 10.0;  // noise, not wrong matches, here
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, options.sigma_pixel_px);
  constexpr int kTrials = 400;
  double nees_sum = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    std::vector<Eigen::Vector2d> uv = uv_true;
    for (auto& p : uv) p += Eigen::Vector2d(noise(rng), noise(rng));
    const KnownFeaturePose pose = SolveKnownFeaturePose(*camera, p_W_m, uv, options);
    ASSERT_TRUE(pose.ok) << pose.failure;
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = truth.p_WI_m - pose.p_WI_m;
    error.tail<3>() = core::RotationVectorFromQuat(truth.q_WI * pose.q_WI.conjugate());  // q = q(δθ) ⊗ q̂
    nees_sum += error.dot(pose.P_pose.ldlt().solve(error));
  }
  // chi2(6 * 400) / 400: 95 % two-sided bounds [5.66, 6.35].
  const double mean_nees = nees_sum / kTrials;
  EXPECT_GT(mean_nees, 5.66);
  EXPECT_LT(mean_nees, 6.35);
}

TEST(SolveKnownFeaturePose, RejectsTooFewPointsAndAWrongMatch) {
  const auto camera = test::DavisonCamera();
  const Pose truth{Eigen::Vector3d(0.0, 0.0, -0.6), Eigen::Quaterniond::Identity()};
  const std::vector<Eigen::Vector3d> p_W_m = {{0.105, 0.07425, 0.0}, {-0.105, 0.07425, 0.0},
                                              {0.105, -0.07425, 0.0}, {-0.105, -0.07425, 0.0}};
  std::vector<Eigen::Vector2d> uv_px;
  for (const auto& p : p_W_m) uv_px.push_back(ProjectOrDie(*camera, truth, p));
  const KnownFeatureBootstrapOptions options;
  const KnownFeaturePose three = SolveKnownFeaturePose(
      *camera, {p_W_m.begin(), p_W_m.begin() + 3}, {uv_px.begin(), uv_px.begin() + 3}, options);
  EXPECT_FALSE(three.ok);
  EXPECT_THAT(three.failure, HasSubstr("3 correspondences"));
  // One corner matched 15 px off (a wrong match): no pose fits all four within 2 px.
  std::vector<Eigen::Vector2d> wrong = uv_px;
  wrong[1] += Eigen::Vector2d(15.0, 0.0);
  const KnownFeaturePose rejected = SolveKnownFeaturePose(*camera, p_W_m, wrong, options);
  EXPECT_FALSE(rejected.ok);
  EXPECT_THAT(rejected.failure, HasSubstr("reprojection error"));
}

// A rendered frame: a smooth random texture; the known points are placed where the true pose
// sees them at integer pixels, and their patches are cut there. Search + PnP return the pose.
class RenderedBootstrap : public ::testing::Test {
 protected:
  void SetUp() override {
    camera_ = test::DavisonCamera();
    cv::Mat noise(camera_->height_px(), camera_->width_px(), CV_32F);
    cv::RNG rng(11);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
    cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
    noise.convertTo(image_, CV_8U);
    truth_ = {Eigen::Vector3d(0.03, -0.02, -0.55), core::QuatFromRotationVector(Eigen::Vector3d(0.05, 0.1, -0.03))};
    const std::vector<Eigen::Vector2d> uv = {{60, 50}, {250, 45}, {70, 190}, {260, 200}, {160, 120}};
    const std::vector<double> depths = {0.6, 0.65, 0.55, 0.7, 0.9};
    uv_px_ = uv;
    const auto p_W_m = PointsAtPixels(*camera_, truth_, uv, depths);
    for (size_t i = 0; i < uv.size(); ++i) {
      features_.push_back({"f" + std::to_string(i), p_W_m[i],
                           frontend::CopyPatch(image_, static_cast<int>(uv[i].x()), static_cast<int>(uv[i].y()), 11)});
    }
    // The best pixel itself (the parabola refinement would move an exact match off it by
    // the asymmetry of its neighbours' scores).
    matching_.refine_subpixel = false;
  }
  std::unique_ptr<core::CameraModel> camera_;
  cv::Mat image_;
  Pose truth_;
  std::vector<Eigen::Vector2d> uv_px_;
  std::vector<KnownFeatureTemplate> features_;
  frontend::MatchingOptions matching_;
};

TEST_F(RenderedBootstrap, WholeImageSearchAndPnpRecoverThePose) {
  const KnownFeatureBootstrapOptions options;  // search_radius_px 0: the whole image
  const KnownFeatureBootstrap result = BootstrapFromKnownFeatures(
      image_, *camera_, features_, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), options, matching_);
  ASSERT_EQ(result.num_matched, 5);
  for (size_t i = 0; i < features_.size(); ++i) {
    EXPECT_EQ(result.searches[i].match.uv_px, uv_px_[i]) << features_[i].name;
    EXPECT_NEAR(result.searches[i].match.normalized_ssd, 0.0, 1e-9);
  }
  ASSERT_TRUE(result.pose.ok) << result.pose.failure;
  EXPECT_LT((result.pose.p_WI_m - truth_.p_WI_m).norm(), kPoseTolerance);
  EXPECT_LT(RotationError_rad(result.pose.q_WI, truth_.q_WI), kPoseTolerance);
}

TEST_F(RenderedBootstrap, RegionSearchAroundTheAssumedPose) {
  KnownFeatureBootstrapOptions options;
  options.search_radius_px = 15.0;
  // Assumed 1 cm off the truth: every feature projects within a few px of where it is.
  const Eigen::Vector3d p_assumed_m = truth_.p_WI_m + Eigen::Vector3d(0.01, 0.0, 0.0);
  const KnownFeatureBootstrap near = BootstrapFromKnownFeatures(image_, *camera_, features_, p_assumed_m,
                                                                truth_.q_WI, options, matching_);
  ASSERT_TRUE(near.pose.ok) << near.pose.failure;
  EXPECT_LT((near.pose.p_WI_m - truth_.p_WI_m).norm(), kPoseTolerance);
  // Assumed 0.2 rad off: the regions miss the features, and the bootstrap says so.
  const Eigen::Quaterniond q_off = core::QuatFromRotationVector(Eigen::Vector3d(0.0, 0.2, 0.0)) * truth_.q_WI;
  const KnownFeatureBootstrap far = BootstrapFromKnownFeatures(image_, *camera_, features_, truth_.p_WI_m,
                                                               q_off, options, matching_);
  EXPECT_FALSE(far.pose.ok);
  EXPECT_LT(far.num_matched, 4);
  EXPECT_THAT(far.pose.failure, HasSubstr("known features found"));
}

// Davison's frame 0 with the patches of data/README.md and configs/davison.yaml: the four
// corners are found where the README says, and the PnP pose reprojects them onto the matches.
TEST(DavisonBootstrap, Frame0PoseReprojectsTheCornersOntoTheirMatches) {
  MIMIC_REQUIRE_DATA();
  ::setenv("MIMIC_DATA_DIR", test::DataDir().c_str(), /*overwrite=*/0);
  const tools::AppConfig config = tools::LoadAppConfig("configs/davison.yaml");  // cwd = repo root
  ASSERT_TRUE(config.camera.has_value());
  const auto camera = core::MakeCamera(*config.camera);
  const cv::Mat frame0 = cv::imread(test::DataPath("davison_testseq/frames/rawoutput0000.pgm"), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(frame0.empty());
  std::vector<KnownFeatureTemplate> features;
  for (const KnownFeature& known : config.filter.known_features) {
    features.push_back({known.name, known.p_W_m, cv::imread(known.patch_file, cv::IMREAD_GRAYSCALE)});
    ASSERT_FALSE(features.back().patch.empty()) << known.patch_file;
  }
  ASSERT_EQ(features.size(), 4u);
  const KnownFeatureBootstrap result = BootstrapFromKnownFeatures(
      frame0, *camera, features, config.filter.initial_p_WI_m, config.filter.initial_q_WI,
      config.filter.bootstrap, config.frontend.matching);
  // data/README.md: "about (120,112), (178,111), (120,153), (179,153)".
  const std::vector<Eigen::Vector2d> readme_px = {{120, 112}, {178, 111}, {120, 153}, {179, 153}};
  ASSERT_EQ(result.num_matched, 4);
  for (size_t i = 0; i < 4; ++i) {
    const frontend::MatchResult& m = result.searches[i].match;
    EXPECT_LT((m.uv_px - readme_px[i]).norm(), 1.0) << features[i].name << " at " << m.uv_px.transpose();
    EXPECT_LT(m.normalized_ssd, 0.1) << features[i].name;
  }
  ASSERT_TRUE(result.pose.ok) << result.pose.failure;
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d uv = ProjectOrDie(*camera, {result.pose.p_WI_m, result.pose.q_WI}, features[i].p_W_m);
    const double error_px = (uv - result.searches[i].match.uv_px).norm();
    EXPECT_LT(error_px, 1.0) << features[i].name;
    std::printf("%s: match (%.2f, %.2f) NSSD %.3f, reprojection error %.3f px\n", features[i].name.c_str(),
                result.searches[i].match.uv_px.x(), result.searches[i].match.uv_px.y(),
                result.searches[i].match.normalized_ssd, error_px);
  }
  // The camera is in front of the rectangle (negative z), about SceneLib's 0.6 m from it.
  EXPECT_LT(result.pose.p_WI_m.z(), -0.4);
  EXPECT_GT(result.pose.p_WI_m.z(), -0.8);
  EXPECT_LT(result.pose.p_WI_m.head<2>().norm(), 0.2);
  // Looking along +z^W, within 30 degrees.
  EXPECT_GT((result.pose.q_WI * Eigen::Vector3d::UnitZ()).z(), std::cos(30.0 * M_PI / 180.0));
  std::printf("frame 0 pose: p_WI (%.4f, %.4f, %.4f) m, sigma_p %.4f m, sigma_theta %.4f rad\n",
              result.pose.p_WI_m.x(), result.pose.p_WI_m.y(), result.pose.p_WI_m.z(),
              std::sqrt(result.pose.P_pose.topLeftCorner<3, 3>().trace()),
              std::sqrt(result.pose.P_pose.bottomRightCorner<3, 3>().trace()));
}

// The whole frame searched: the bottom-right corner's patch matches a desk edge better than
// the corner itself, so the best matches alone give no consistent pose; with 3 candidates per
// feature the combination of the true corners is found.
TEST(DavisonBootstrap, WholeFrameSearchNeedsCandidateCombinations) {
  MIMIC_REQUIRE_DATA();
  ::setenv("MIMIC_DATA_DIR", test::DataDir().c_str(), /*overwrite=*/0);
  const tools::AppConfig config = tools::LoadAppConfig("configs/davison.yaml");
  const auto camera = core::MakeCamera(*config.camera);
  const cv::Mat frame0 = cv::imread(test::DataPath("davison_testseq/frames/rawoutput0000.pgm"), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(frame0.empty());
  std::vector<KnownFeatureTemplate> features;
  for (const KnownFeature& known : config.filter.known_features) {
    features.push_back({known.name, known.p_W_m, cv::imread(known.patch_file, cv::IMREAD_GRAYSCALE)});
  }
  const std::vector<Eigen::Vector2d> readme_px = {{120, 112}, {178, 111}, {120, 153}, {179, 153}};
  KnownFeatureBootstrapOptions options = config.filter.bootstrap;
  options.search_radius_px = 0.0;
  options.candidates_per_feature = 1;
  const KnownFeatureBootstrap best_only = BootstrapFromKnownFeatures(
      frame0, *camera, features, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), options,
      config.frontend.matching);
  EXPECT_FALSE(best_only.pose.ok);
  EXPECT_GT((best_only.searches[3].match.uv_px - readme_px[3]).norm(), 50.0);
  options.candidates_per_feature = 3;
  const auto start = std::chrono::steady_clock::now();
  const KnownFeatureBootstrap combined = BootstrapFromKnownFeatures(
      frame0, *camera, features, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), options,
      config.frontend.matching);
  std::printf("whole-frame bootstrap, 3 candidates per feature: %.1f ms\n",
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  ASSERT_TRUE(combined.pose.ok) << combined.pose.failure;
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_LT((combined.searches[i].match.uv_px - readme_px[i]).norm(), 1.0) << features[i].name;
  }
  EXPECT_LT(combined.pose.max_reprojection_error_px, 1.0);
}

// The estimator's use of it: the start pose is the PnP's on Davison's frame 0; on a frame
// without the rectangle (flat grey) it waits when told to, and otherwise starts from the
// assumed pose.
TEST(DavisonBootstrap, EstimatorStartsFromThePnpPoseOrWaitsOrAssumes) {
  MIMIC_REQUIRE_DATA();
  ::setenv("MIMIC_DATA_DIR", test::DataDir().c_str(), /*overwrite=*/0);
  tools::AppConfig config = tools::LoadAppConfig("configs/davison.yaml");
  const auto camera = core::MakeCamera(*config.camera);
  core::CameraFrame frame0{0, cv::imread(test::DataPath("davison_testseq/frames/rawoutput0000.pgm"), cv::IMREAD_GRAYSCALE), ""};
  ASSERT_FALSE(frame0.image.empty());
  const core::CameraFrame grey{0, cv::Mat(240, 320, CV_8U, cv::Scalar(128)), ""};
  std::vector<KnownFeatureTemplate> features;
  for (const KnownFeature& known : config.filter.known_features) {
    features.push_back({known.name, known.p_W_m, cv::imread(known.patch_file, cv::IMREAD_GRAYSCALE)});
  }
  const KnownFeatureBootstrap pnp = BootstrapFromKnownFeatures(
      frame0.image, *camera, features, config.filter.initial_p_WI_m, config.filter.initial_q_WI,
      config.filter.bootstrap, config.frontend.matching);
  ASSERT_TRUE(pnp.pose.ok);

  // Verified (the default): no state until the PnP succeeds, however long the wait.
  {
    Estimator verified(config.filter, config.frontend, *camera, config.filter.q_IS);
    core::CameraFrame grey_k = grey;
    for (int k = 0; k < config.filter.bootstrap.max_wait_frames + 5; ++k) {
      grey_k.t_ns = k * 33333333;
      const FrameResult r = verified.ProcessFrame(grey_k);
      ASSERT_FALSE(r.bootstrapped) << "frame " << k;
      EXPECT_THAT(r.bootstrap_missing, HasSubstr("PnP on the known features' patches failed"));
    }
    core::CameraFrame frame = frame0;
    frame.t_ns = grey_k.t_ns + 33333333;
    const FrameResult r = verified.ProcessFrame(frame);
    ASSERT_TRUE(r.bootstrapped);
    EXPECT_EQ(r.bootstrap_stage, BootstrapStage::kProbation);
    EXPECT_TRUE(verified.start_pose_from_pnp());
  }
  // Unverified: the fall-backs of wait_for_pnp and max_wait_frames.
  config.filter.bootstrap.verify = false;
  config.filter.bootstrap.wait_for_pnp = true;
  config.filter.bootstrap.max_wait_frames = 2;
  {
    Estimator waiting(config.filter, config.frontend, *camera, config.filter.q_IS);
    EXPECT_FALSE(waiting.ProcessFrame(grey).bootstrapped);
    EXPECT_FALSE(waiting.bootstrapped());
    frame0.t_ns = 33333333;
    const FrameResult r = waiting.ProcessFrame(frame0);
    ASSERT_TRUE(r.bootstrapped);
    EXPECT_TRUE(waiting.start_pose_from_pnp());
    // One frame of prediction (and the frame's update) later, still at the PnP pose.
    EXPECT_LT((r.p_WI_m - pnp.pose.p_WI_m).norm(), 0.02);
  }
  {
    // Out of patience after max_wait_frames: the assumed pose.
    Estimator waiting(config.filter, config.frontend, *camera, config.filter.q_IS);
    EXPECT_FALSE(waiting.ProcessFrame(grey).bootstrapped);
    core::CameraFrame grey1 = grey;
    grey1.t_ns = 33333333;
    const FrameResult r = waiting.ProcessFrame(grey1);
    ASSERT_TRUE(r.bootstrapped);
    EXPECT_FALSE(waiting.start_pose_from_pnp());
    EXPECT_LT((r.p_WI_m - config.filter.initial_p_WI_m).norm(), 1e-6);
  }
  config.filter.bootstrap.wait_for_pnp = false;
  Estimator assuming(config.filter, config.frontend, *camera, config.filter.q_IS);
  EXPECT_TRUE(assuming.ProcessFrame(grey).bootstrapped);
  EXPECT_FALSE(assuming.start_pose_from_pnp());
  EXPECT_EQ(assuming.MapPoints().size(), 4u);  // the corners enter the map all the same
}

// ---- filter.bootstrap options and patch files ------------------------------------------------

FilterOptions LoadFilter(const std::string& path) {
  return LoadFilterOptions(core::ConfigFile::Open(path).Root().Section("filter"));
}

std::string ErrorLoading(const std::string& path) {
  try {
    LoadFilter(path);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(BootstrapOptions, PaperFileHoldsTheDefaults) {
  const FilterOptions paper = LoadFilter("configs/paper.yaml");
  const KnownFeatureBootstrapOptions d;
  EXPECT_EQ(paper.bootstrap.use_pnp, d.use_pnp);
  EXPECT_EQ(paper.bootstrap.search_radius_px, d.search_radius_px);
  EXPECT_EQ(paper.bootstrap.max_normalized_ssd, d.max_normalized_ssd);
  EXPECT_EQ(paper.bootstrap.candidates_per_feature, d.candidates_per_feature);
  EXPECT_EQ(paper.bootstrap.min_features, d.min_features);
  EXPECT_EQ(paper.bootstrap.max_reprojection_error_px, d.max_reprojection_error_px);
  EXPECT_EQ(paper.bootstrap.sigma_pixel_px, d.sigma_pixel_px);
  EXPECT_EQ(paper.bootstrap.wait_for_pnp, d.wait_for_pnp);
  EXPECT_EQ(paper.bootstrap.max_wait_frames, d.max_wait_frames);
  EXPECT_EQ(paper.bootstrap.corner_search_radius_px, d.corner_search_radius_px);
  EXPECT_EQ(paper.bootstrap.corner_tolerance_px, d.corner_tolerance_px);
  EXPECT_EQ(paper.bootstrap.verify, d.verify);
  EXPECT_EQ(paper.bootstrap.min_verified_features, d.min_verified_features);
  EXPECT_EQ(paper.bootstrap.max_position_disagreement_m, d.max_position_disagreement_m);
  EXPECT_EQ(paper.bootstrap.max_orientation_disagreement_rad, d.max_orientation_disagreement_rad);
  EXPECT_EQ(paper.bootstrap.probation_s, d.probation_s);
  EXPECT_EQ(paper.bootstrap.probation_min_known_matched, d.probation_min_known_matched);
  // The paper's screen corners have no patch files: the assumed start pose is used.
  for (const KnownFeature& f : paper.known_features) EXPECT_TRUE(f.patch_file.empty()) << f.name;
}

TEST(BootstrapOptions, RejectsBadValuesByKey) {
  test::ScopedTempDir dir("bootstrap_options");
  const auto error = [&](const std::string& bootstrap_yaml) {
    const std::string path = dir.Join("b.yaml");
    std::ofstream(path) << "%YAML:1.0\nfilter:\n  bootstrap:\n" << bootstrap_yaml;
    return ErrorLoading(path);
  };
  EXPECT_THAT(error("    min_features: 3\n"), HasSubstr("filter.bootstrap.min_features"));
  EXPECT_THAT(error("    max_normalized_ssd: 4.5\n"), HasSubstr("filter.bootstrap.max_normalized_ssd"));
  EXPECT_THAT(error("    search_radius_px: -1\n"), HasSubstr("filter.bootstrap.search_radius_px"));
  EXPECT_THAT(error("    max_reprojection_error_px: 0\n"), HasSubstr("filter.bootstrap.max_reprojection_error_px"));
  EXPECT_THAT(error("    sigma_pixel_px: 0\n"), HasSubstr("filter.bootstrap.sigma_pixel_px"));
  EXPECT_THAT(error("    max_wait_frames: 0\n"), HasSubstr("filter.bootstrap.max_wait_frames"));
  EXPECT_THAT(error("    candidates_per_feature: 0\n"), HasSubstr("filter.bootstrap.candidates_per_feature"));
  EXPECT_THAT(error("    wait_for_pnp: 2\n"), HasSubstr("filter.bootstrap.wait_for_pnp"));
  EXPECT_EQ(error("    search_radius_px: 40\n    wait_for_pnp: true\n"), "");
  EXPECT_THAT(error("    corner_search_radius_px: -1\n"),
              HasSubstr("filter.bootstrap.corner_search_radius_px"));
  EXPECT_THAT(error("    corner_tolerance_px: -0.5\n"), HasSubstr("filter.bootstrap.corner_tolerance_px"));
  // A tolerance at or above the radius would never cut at a corner.
  EXPECT_THAT(error("    corner_search_radius_px: 3\n    corner_tolerance_px: 3\n"),
              HasSubstr("filter.bootstrap.corner_tolerance_px"));
  EXPECT_EQ(error("    corner_search_radius_px: 0\n    corner_tolerance_px: 3\n    verify: false\n"), "");
  // A verified start finds the corners within the search radius: 0 would never start.
  EXPECT_THAT(error("    corner_search_radius_px: 0\n    corner_tolerance_px: 3\n"),
              HasSubstr("filter.bootstrap.corner_search_radius_px"));
  EXPECT_THAT(error("    verify: 2\n"), HasSubstr("filter.bootstrap.verify"));
  EXPECT_THAT(error("    min_verified_features: 3\n"), HasSubstr("filter.bootstrap.min_verified_features"));
  EXPECT_THAT(error("    max_position_disagreement_m: 0\n"),
              HasSubstr("filter.bootstrap.max_position_disagreement_m"));
  EXPECT_THAT(error("    max_orientation_disagreement_rad: -1\n"),
              HasSubstr("filter.bootstrap.max_orientation_disagreement_rad"));
  EXPECT_THAT(error("    probation_s: -1\n"), HasSubstr("filter.bootstrap.probation_s"));
  EXPECT_THAT(error("    probation_min_known_matched: 0\n"),
              HasSubstr("filter.bootstrap.probation_min_known_matched"));
  EXPECT_THAT(error("    probation_min_known_matched: 5\n"),
              HasSubstr("must not exceed min_verified_features (4)"));
  // A verified start with nothing to verify with would wait for ever: three corner features
  // (four needed), or patch files only and no PnP.
  const auto known = [&](const std::string& bootstrap_yaml, int corners, int patches) {
    const std::string path = dir.Join("k.yaml");
    std::ofstream(dir.Join("p.png")) << "";  // exists; its content is read at the bootstrap
    std::ofstream out(path);
    out << "%YAML:1.0\nfilter:\n  bootstrap:\n" << bootstrap_yaml << "  known_features:\n";
    for (int i = 0; i < corners + patches; ++i) {
      out << "    - { name: f" << i << ", p_W_m: [" << i << ", 0, 2]"
          << (i >= corners ? ", patch_file: p.png" : "") << " }\n";
    }
    out.close();
    return ErrorLoading(path);
  };
  EXPECT_EQ(known("    verify: true\n", 4, 0), "");
  EXPECT_THAT(known("    verify: true\n", 3, 0), HasSubstr("filter.bootstrap.verify"));
  EXPECT_THAT(known("    verify: true\n    use_pnp: false\n", 0, 4),
              HasSubstr("use_pnp: false"));
  EXPECT_EQ(known("    verify: false\n", 3, 0), "");
}

// A dark quadrant {x >= c_u, y >= c_v} on a bright ground, each pixel the area average over
// its square (pixel centres at integers), so the corner lies exactly at (c_u, c_v).
cv::Mat QuadrantCorner(const Eigen::Vector2d& corner_px, int size_px, double bright_grey = 200.0,
                       double dark_grey = 40.0) {
  cv::Mat image(size_px, size_px, CV_8UC1);
  for (int v = 0; v < size_px; ++v) {
    for (int u = 0; u < size_px; ++u) {
      const double cover_u = std::clamp(u + 0.5 - corner_px.x(), 0.0, 1.0);
      const double cover_v = std::clamp(v + 0.5 - corner_px.y(), 0.0, 1.0);
      image.at<uchar>(v, u) = cv::saturate_cast<uchar>(bright_grey + cover_u * cover_v * (dark_grey - bright_grey));
    }
  }
  return image;
}

TEST(CutKnownFeature, AtTheCornerWhenClearlyOffItsProjectionElseAtTheProjection) {
  const Eigen::Vector2d corner(30.3, 28.6);
  const cv::Mat image = QuadrantCorner(corner, 64);
  KnownFeatureBootstrapOptions options;  // radius 6 px, tolerance 1 px
  constexpr int kWindow_px = 11;
  constexpr double kMinEigenvalue = 165.0;  // frontend detection's default
  constexpr double kCornerTolerance_px = 0.3;  // Foerstner on an area-sampled corner

  // 3.2 px off (a focal length about 4 % off at the screen's corners): cut at the corner.
  const Eigen::Vector2d far = corner + Eigen::Vector2d(2.5, -2.0);
  KnownFeatureCut cut = CutKnownFeature(image, far, options, kWindow_px, kMinEigenvalue);
  EXPECT_TRUE(cut.at_corner);
  EXPECT_LT((cut.uv_px - corner).norm(), kCornerTolerance_px) << cut.uv_px.transpose();
  EXPECT_NEAR(cut.corner_offset_px, (far - corner).norm(), kCornerTolerance_px);

  // Within the tolerance: the corner finder's own error, the projection is kept.
  const Eigen::Vector2d near = corner + Eigen::Vector2d(0.4, 0.3);
  cut = CutKnownFeature(image, near, options, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_EQ(cut.uv_px, near);
  EXPECT_LT(cut.corner_offset_px, options.corner_tolerance_px);

  // A tolerance above the offset keeps the projection too; a radius below it finds no corner.
  KnownFeatureBootstrapOptions tolerant = options;
  tolerant.corner_tolerance_px = 4.0;
  cut = CutKnownFeature(image, far, tolerant, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_EQ(cut.uv_px, far);
  KnownFeatureBootstrapOptions narrow = options;
  narrow.corner_search_radius_px = 2.0;
  cut = CutKnownFeature(image, far, narrow, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_TRUE(std::isnan(cut.corner_offset_px));
  // Radius 0: always the projection, no search.
  KnownFeatureBootstrapOptions off = options;
  off.corner_search_radius_px = 0.0;
  cut = CutKnownFeature(image, far, off, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_EQ(cut.uv_px, far);
  EXPECT_TRUE(std::isnan(cut.corner_offset_px));

  // No corner to find: a flat image, and a straight edge (its gradients all parallel).
  const cv::Mat flat(64, 64, CV_8UC1, cv::Scalar(120));
  cut = CutKnownFeature(flat, far, options, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_TRUE(std::isnan(cut.corner_offset_px));
  cv::Mat edge(64, 64, CV_8UC1, cv::Scalar(200));
  edge(cv::Rect(31, 0, 33, 64)).setTo(cv::Scalar(40));
  cut = CutKnownFeature(edge, Eigen::Vector2d(29.0, 30.0), options, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_EQ(cut.uv_px, Eigen::Vector2d(29.0, 30.0));
  // A faint corner (10 grey levels): Foerstner still converges on it (its test is relative),
  // but the window scores far below the detector's threshold, so it is not taken.
  const cv::Mat faint = QuadrantCorner(corner, 64, 200.0, 190.0);
  cut = CutKnownFeature(faint, far, options, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_TRUE(std::isnan(cut.corner_offset_px));
  EXPECT_TRUE(frontend::RefineCorner(faint, 33, 27, kWindow_px).has_value());
  // A projection outside the image is not searched.
  cut = CutKnownFeature(image, Eigen::Vector2d(-3.0, 20.0), options, kWindow_px, kMinEigenvalue);
  EXPECT_FALSE(cut.at_corner);
  EXPECT_TRUE(std::isnan(cut.corner_offset_px));
}

TEST(BootstrapOptions, PatchFilesResolveFromTheConfigFolderOrTheDataDir) {
  test::ScopedTempDir dir("bootstrap_patch_files");
  const std::string config_dir = dir.Join("configs");
  const std::string data_dir = dir.Join("data");
  std::filesystem::create_directories(config_dir + "/patches");
  std::filesystem::create_directories(data_dir + "/seq");
  const cv::Mat patch(11, 11, CV_8U, cv::Scalar(128));
  cv::imwrite(config_dir + "/patches/p.pgm", patch);
  cv::imwrite(data_dir + "/seq/q.pgm", patch);
  const auto config_with = [&](const std::string& patch_file) {
    const std::string path = config_dir + "/c.yaml";
    std::ofstream(path) << "%YAML:1.0\nfilter:\n  known_features:\n    -\n      name: a\n"
                        << "      p_W_m: [0.0, 0.0, 0.0]\n      patch_file: \"" << patch_file << "\"\n";
    return path;
  };
  // Relative: from the config file's folder, whatever the working directory.
  EXPECT_EQ(LoadFilter(config_with("patches/p.pgm")).known_features[0].patch_file,
            config_dir + "/patches/p.pgm");
  // ${MIMIC_DATA_DIR}: the environment variable.
  const char* saved = std::getenv("MIMIC_DATA_DIR");
  const std::string saved_value = saved ? saved : "";
  ::setenv("MIMIC_DATA_DIR", data_dir.c_str(), 1);
  EXPECT_EQ(LoadFilter(config_with("${MIMIC_DATA_DIR}/seq/q.pgm")).known_features[0].patch_file,
            data_dir + "/seq/q.pgm");
  // A missing file is an error naming the key and the path it looked for.
  const std::string message = ErrorLoading(config_with("${MIMIC_DATA_DIR}/seq/missing.pgm"));
  EXPECT_THAT(message, HasSubstr("filter.known_features[0].patch_file"));
  EXPECT_THAT(message, HasSubstr(data_dir + "/seq/missing.pgm"));
  EXPECT_THAT(message, HasSubstr("MIMIC_DATA_DIR"));
  EXPECT_THAT(ErrorLoading(config_with("patches/missing.pgm")), HasSubstr(config_dir + "/patches/missing.pgm"));
  EXPECT_THAT(ErrorLoading(config_with("x/${MIMIC_DATA_DIR}/q.pgm")), HasSubstr("may only start"));
  if (saved) {
    ::setenv("MIMIC_DATA_DIR", saved_value.c_str(), 1);
  } else {
    ::unsetenv("MIMIC_DATA_DIR");
  }
}

}  // namespace
}  // namespace mimic::backend
