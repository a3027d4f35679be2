// The verified start (issue 22; backend/bootstrap_check.h, docs/filter.md "A verified start"):
// the assumed start pose counts only when the known features' corners are found where it puts
// them and their PnP pose agrees with it; a bootstrap whose known features stop matching in
// its probation is withdrawn. Checked on the paper's screen rendered from known poses (its
// corners are exactly the configured known features) and on a room without it.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "backend/bootstrap_check.h"
#include "backend/estimator.h"
#include "backend/image_measurement.h"
#include "backend/known_feature_bootstrap.h"
#include "core/rotation.h"
#include "tests/test_calibrations.h"
#include "tools/common/app_config.h"

namespace mimic::backend {
namespace {

using ::testing::HasSubstr;

constexpr char kPaperConfig[] = "configs/paper.yaml";  // tests run from the project root
constexpr core::Timestamp_ns kFramePeriod_ns = 33333333;  // 30 Hz
// The screen of configs/scenarios/*.yaml: 1.22 m x 0.91 m at z^W = 2 m, a bright bezel around
// the dark screen, on a grey wall.
constexpr double kScreenHalfWidth_m = 0.61;
constexpr double kScreenHalfHeight_m = 0.455;
constexpr double kBezel_m = 0.15;
constexpr double kWall_z_m = 2.0;
constexpr double kScreenGrey = 30.0, kBezelGrey = 235.0, kWallGrey = 120.0;
constexpr int kSubsamples = 3;  // per pixel side: the corners' area sampling, to ~0.1 px

struct Pose {
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
};

// The front wall with the screen as `camera` sees it from `pose` (each pixel the mean over a
// kSubsamples² grid of rays); with `screen` false the wall alone carries a smooth random
// texture instead (the wrong room).
cv::Mat RenderView(const core::CameraModel& camera, const Pose& pose, bool screen = true) {
  cv::Mat texture(64, 64, CV_32F);
  cv::RNG rng(5);
  rng.fill(texture, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.5);
  cv::normalize(texture, texture, 40, 220, cv::NORM_MINMAX);
  const Eigen::Matrix3d R_WI = pose.q_WI.toRotationMatrix();
  cv::Mat image(camera.height_px(), camera.width_px(), CV_8UC1);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      double sum = 0.0;
      for (int i = 0; i < kSubsamples; ++i) {
        for (int j = 0; j < kSubsamples; ++j) {
          const Eigen::Vector2d uv(u - 0.5 + (i + 0.5) / kSubsamples, v - 0.5 + (j + 0.5) / kSubsamples);
          const Eigen::Vector3d ray_W = R_WI * camera.Unproject(uv);
          double grey = kWallGrey;
          if (ray_W.z() > 0.0) {
            const Eigen::Vector3d y_W = pose.p_WI_m + ray_W * ((kWall_z_m - pose.p_WI_m.z()) / ray_W.z());
            const double ax = std::abs(y_W.x()), ay = std::abs(y_W.y());
            if (!screen) {
              // 2 cm texels.
              const int tx = static_cast<int>(std::floor(y_W.x() / 0.02)) & 63;
              const int ty = static_cast<int>(std::floor(y_W.y() / 0.02)) & 63;
              grey = texture.at<float>(ty, tx);
            } else if (ax <= kScreenHalfWidth_m && ay <= kScreenHalfHeight_m) {
              grey = kScreenGrey;
            } else if (ax <= kScreenHalfWidth_m + kBezel_m && ay <= kScreenHalfHeight_m + kBezel_m) {
              grey = kBezelGrey;
            }
          }
          sum += grey;
        }
      }
      image.at<uchar>(v, u) = cv::saturate_cast<uchar>(sum / (kSubsamples * kSubsamples));
    }
  }
  return image;
}

class VerifiedStart : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = tools::LoadAppConfig(kPaperConfig);
    camera_ = test::DavisonCamera();  // 320x240, f 195 px: the paper's camera
    for (const KnownFeature& f : config_.filter.known_features) {
      names_.push_back(f.name);
      p_W_m_.push_back(f.p_W_m);
    }
  }

  // The corners CutKnownFeature finds by each known feature's projection from the assumed
  // start (NaN where none), as the estimator looks for them.
  std::vector<Eigen::Vector2d> FoundCorners(const cv::Mat& image) const {
    std::vector<Eigen::Vector2d> out;
    for (const Eigen::Vector3d& p : p_W_m_) {
      const auto projection = ProjectWorldPoint(*camera_, assumed_.p_WI_m, core::QuatToWxyz(assumed_.q_WI), p);
      const Eigen::Vector2d uv = projection ? projection->uv_px : Eigen::Vector2d::Constant(NAN);
      out.push_back(CutKnownFeature(image, uv, config_.filter.bootstrap,
                                    config_.frontend.detection.patch_size_px,
                                    config_.frontend.detection.min_eigenvalue_grey2)
                        .corner_uv_px);
    }
    return out;
  }

  AssumedStartCheck Check(const std::vector<Eigen::Vector2d>& corners_px) const {
    return CheckAssumedStart(*camera_, names_, p_W_m_, corners_px, assumed_.p_WI_m, assumed_.q_WI,
                             config_.filter.bootstrap);
  }

  // Exact projections of the known features from `pose`.
  std::vector<Eigen::Vector2d> ProjectionsFrom(const Pose& pose) const {
    std::vector<Eigen::Vector2d> out;
    for (const Eigen::Vector3d& p : p_W_m_) {
      out.push_back(ProjectWorldPoint(*camera_, pose.p_WI_m, core::QuatToWxyz(pose.q_WI), p)->uv_px);
    }
    return out;
  }

  tools::AppConfig config_;
  std::unique_ptr<core::CameraModel> camera_;
  std::vector<std::string> names_;
  std::vector<Eigen::Vector3d> p_W_m_;
  const Pose assumed_;  // the paper's start: the origin, facing the screen (I = W)
};

TEST_F(VerifiedStart, FoundCornersWhereTheAssumedPoseSeesThemVerifyIt) {
  // The user 1 cm and 0.1 deg from the assumed start: all four corners found, the PnP agrees.
  const Pose near{Eigen::Vector3d(0.01, 0.0, 0.0),
                  core::QuatFromRotationVector(Eigen::Vector3d(0.0, 0.0017, 0.0))};
  const std::vector<Eigen::Vector2d> corners = FoundCorners(RenderView(*camera_, near));
  const std::vector<Eigen::Vector2d> truth = ProjectionsFrom(near);
  for (size_t i = 0; i < corners.size(); ++i) {
    ASSERT_TRUE(corners[i].allFinite()) << names_[i];
    EXPECT_LT((corners[i] - truth[i]).norm(), 0.3) << names_[i];  // the corner finder's error
  }
  const AssumedStartCheck check = Check(corners);
  EXPECT_TRUE(check.verified) << check.missing;
  EXPECT_EQ(check.found, 4);
  EXPECT_NEAR(check.position_disagreement_m, 0.01, 0.01);
  EXPECT_NEAR(check.orientation_disagreement_rad, 0.0017, 0.001);
}

TEST_F(VerifiedStart, NoScreenOrTooFewCornersWait) {
  // The wrong room: texture where the screen's corners would be.
  AssumedStartCheck check = Check(FoundCorners(RenderView(*camera_, assumed_, /*screen=*/false)));
  EXPECT_FALSE(check.verified);
  EXPECT_LT(check.found, 4);
  EXPECT_THAT(check.missing, HasSubstr("of 4 known features found as corners (4 needed"));
  // The user turned 20 deg away: the corners are far from their projections.
  const Pose turned{Eigen::Vector3d::Zero(), core::QuatFromRotationVector(Eigen::Vector3d(0.0, 0.35, 0.0))};
  check = Check(FoundCorners(RenderView(*camera_, turned)));
  EXPECT_FALSE(check.verified);
  // One corner hidden (three found): not enough, and the missing one is named.
  std::vector<Eigen::Vector2d> three = ProjectionsFrom(assumed_);
  three[2] = Eigen::Vector2d::Constant(NAN);
  check = Check(three);
  EXPECT_FALSE(check.verified);
  EXPECT_EQ(check.found, 3);
  EXPECT_THAT(check.missing, HasSubstr("not found: " + names_[2]));
}

TEST_F(VerifiedStart, CornersWhosePnpDisagreesWithTheAssumedPoseWait) {
  // Corners as a user 0.4 m closer sees them (given directly: the check, whatever found them):
  // the PnP puts the start 0.4 m off, beyond max_position_disagreement_m (0.25 m).
  const Pose closer{Eigen::Vector3d(0.0, 0.0, 0.4), Eigen::Quaterniond::Identity()};
  AssumedStartCheck check = Check(ProjectionsFrom(closer));
  EXPECT_FALSE(check.verified);
  EXPECT_NEAR(check.position_disagreement_m, 0.4, 1e-6);
  EXPECT_THAT(check.missing, HasSubstr("from the assumed pose"));
  // Turned 0.5 deg (0.0087 rad, 1.7 px at the corners): beyond 0.005 rad.
  const Pose turned{Eigen::Vector3d::Zero(), core::QuatFromRotationVector(Eigen::Vector3d(0.0, 0.0087, 0.0))};
  check = Check(ProjectionsFrom(turned));
  EXPECT_FALSE(check.verified);
  EXPECT_NEAR(check.orientation_disagreement_rad, 0.0087, 1e-6);
  // Within both bounds: verified.
  const Pose slightly{Eigen::Vector3d(0.0, 0.0, 0.2), core::QuatFromRotationVector(Eigen::Vector3d(0.003, 0.0, 0.0))};
  check = Check(ProjectionsFrom(slightly));
  EXPECT_TRUE(check.verified) << check.missing;
  // Four corners no rigid screen explains (one 15 px off): the PnP itself fails (with 4 points
  // its 2 residual degrees of freedom leave some of the offset unexplained).
  std::vector<Eigen::Vector2d> bent = ProjectionsFrom(assumed_);
  bent[1] += Eigen::Vector2d(15.0, 0.0);
  check = Check(bent);
  EXPECT_FALSE(check.verified);
  EXPECT_THAT(check.missing, HasSubstr("give no pose"));
}

TEST(BootstrapProbation, PassesWhenEveryFrameMatchesEnoughElseWithdraws) {
  KnownFeatureBootstrapOptions options;  // 1 s, 3 known features per frame
  BootstrapProbation probation(options);
  // Frame k at round(k / 30 s), as the datasets stamp them.
  const auto frame_ns = [](int k) { return core::SecondsToNanoseconds(k / 30.0); };
  probation.Start(0);
  using V = BootstrapProbation::Verdict;
  EXPECT_EQ(probation.Judge(frame_ns(0), 4), V::kHolding);
  EXPECT_EQ(probation.Judge(frame_ns(15), 3), V::kHolding);
  EXPECT_EQ(probation.Judge(frame_ns(29), 4), V::kHolding);
  EXPECT_EQ(probation.Judge(frame_ns(30), 4), V::kPassed);  // 1 s after the start
  EXPECT_TRUE(probation.passed());
  EXPECT_EQ(probation.Judge(frame_ns(31), 0), V::kPassed);  // verified: no longer judged

  probation.Start(frame_ns(100));
  EXPECT_EQ(probation.Judge(frame_ns(100), 4), V::kHolding);
  EXPECT_EQ(probation.Judge(frame_ns(112), 2), V::kWithdrawn);
  EXPECT_FALSE(probation.passed());
  EXPECT_THAT(probation.withdrawal_reason(), HasSubstr("2 known features matched (3 needed) 0.4 s after"));
}

TEST_F(VerifiedStart, TheEstimatorWaitsBootstrapsOnTheScreenAndWithdrawsWhenItVanishes) {
  Estimator estimator(config_.filter, config_.frontend, *camera_, config_.filter.q_IS);
  const cv::Mat room = RenderView(*camera_, assumed_, /*screen=*/false);
  const cv::Mat screen = RenderView(*camera_, assumed_);
  const cv::Mat blank(camera_->height_px(), camera_->width_px(), CV_8UC1, cv::Scalar(kWallGrey));
  core::Timestamp_ns t_ns = 0;
  const auto frame = [&](const cv::Mat& image) {
    const FrameResult r = estimator.ProcessFrame(core::CameraFrame{t_ns, image, ""});
    t_ns += kFramePeriod_ns;
    return r;
  };
  // The wrong room: no state, however long; each frame says what is missing.
  for (int k = 0; k < 10; ++k) {
    const FrameResult r = frame(room);
    EXPECT_FALSE(r.bootstrapped);
    EXPECT_EQ(r.bootstrap_stage, BootstrapStage::kWaiting);
    EXPECT_THAT(r.bootstrap_missing, HasSubstr("known features found as corners"));
  }
  EXPECT_TRUE(estimator.MapPoints().empty());
  // The screen comes into view: the bootstrap, on probation.
  FrameResult r = frame(screen);
  ASSERT_TRUE(r.bootstrapped) << r.bootstrap_missing;
  EXPECT_EQ(r.bootstrap_stage, BootstrapStage::kProbation);
  EXPECT_EQ(estimator.MapPoints().size(), 4u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(frame(screen).bootstrap_stage, BootstrapStage::kProbation);
  // It vanishes within the probation: the bootstrap is withdrawn, the state and map forgotten.
  r = frame(blank);
  EXPECT_FALSE(r.bootstrapped);
  EXPECT_TRUE(r.bootstrap_withdrawn);
  EXPECT_THAT(r.bootstrap_missing, HasSubstr("bootstrap withdrawn: 0 known features matched"));
  EXPECT_EQ(estimator.state(), nullptr);
  EXPECT_TRUE(estimator.MapPoints().empty());
  EXPECT_EQ(estimator.bootstrap_withdrawals(), 1);
  EXPECT_FALSE(frame(blank).bootstrapped);
  // Back in view: a new bootstrap, verified once the known features kept matching for 1 s.
  r = frame(screen);
  ASSERT_TRUE(r.bootstrapped);
  const core::Timestamp_ns bootstrap_ns = r.t_ns;
  while (r.bootstrap_stage == BootstrapStage::kProbation) {
    r = frame(screen);
    ASSERT_TRUE(r.bootstrapped);
  }
  EXPECT_EQ(r.bootstrap_stage, BootstrapStage::kVerified);
  EXPECT_NEAR(core::NanosecondsToSeconds(r.t_ns - bootstrap_ns), config_.filter.bootstrap.probation_s,
              core::NanosecondsToSeconds(kFramePeriod_ns));
  EXPECT_LT(r.p_WI_m.norm(), 0.01);  // the user stands at the assumed start
  // Verified: a vanishing screen no longer withdraws the bootstrap (tracking-lost rules apply).
  EXPECT_TRUE(frame(blank).bootstrapped);

  // Without verification the wrong room bootstraps at once, as before issue 22.
  FilterOptions unverified = config_.filter;
  unverified.bootstrap.verify = false;
  Estimator trusting(unverified, config_.frontend, *camera_, unverified.q_IS);
  r = trusting.ProcessFrame(core::CameraFrame{0, room, ""});
  EXPECT_TRUE(r.bootstrapped);
  EXPECT_EQ(r.bootstrap_stage, BootstrapStage::kVerified);
}

}  // namespace
}  // namespace mimic::backend
