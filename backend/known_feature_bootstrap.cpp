#include "backend/known_feature_bootstrap.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "backend/image_measurement.h"
#include "core/rotation.h"
#include "frontend/corner_detector.h"
#include "frontend/image_patch.h"
#include "frontend/search_region.h"

namespace mimic::backend {

namespace {

// Four points give a unique pose in general position (three give up to four).
constexpr int kMinPnpPoints = 4;
// Gauss-Newton on the pixels after SQPnP (which minimizes an algebraic error on the rays):
// it converges quadratically from there, so a few steps reach the optimum; it stops once a
// step moves the pose by less than the tolerance (m and rad alike: far below any noise, and
// above the round-off of a step of an ill-conditioned JᵀJ).
constexpr int kMaxGaussNewtonIterations = 20;
constexpr double kGaussNewtonStepTolerance = 1e-10;
// JᵀJ with a reciprocal condition number below this is singular (e.g. collinear points).
constexpr double kMinReciprocalCondition = 1e-12;
// A candidate's 3 x 3 neighbourhood as a disc: radius 1.5 px holds exactly those 9 pixels.
constexpr double kNeighbourhoodRadius_px = 1.5;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// I (x left, y up, z forward) from OpenCV's optical frame C (x right, y down, z forward).
const Eigen::Matrix3d& R_IC() {
  static const Eigen::Matrix3d R = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  return R;
}

// Residuals uv − h(pose) and J = ∂h/∂(p^W_I, δθ^W). False when a point does not project.
bool Linearize(const core::CameraModel& camera, const std::vector<Eigen::Vector3d>& p_W_m,
               const std::vector<Eigen::Vector2d>& uv_px, const Eigen::Vector3d& p_WI_m,
               const Eigen::Quaterniond& q_WI, Eigen::VectorXd* residual_px,
               Eigen::MatrixXd* J) {
  const size_t n = p_W_m.size();
  residual_px->resize(2 * n);
  J->resize(2 * n, 6);
  const Eigen::Vector4d q_wxyz = core::QuatToWxyz(q_WI);
  for (size_t i = 0; i < n; ++i) {
    const auto projection = ProjectWorldPoint(camera, p_WI_m, q_wxyz, p_W_m[i]);
    if (!projection || projection->y_I_m.z() <= 0.0) return false;
    residual_px->segment<2>(2 * i) = uv_px[i] - projection->uv_px;
    // With R^WI ← Exp(δθ) R^WI: y^I = R^IW Exp(−δθ) d ≈ R^IW (d + [d]× δθ), d = y^W − p^W.
    J->block<2, 3>(2 * i, 0) = projection->H_p;
    J->block<2, 3>(2 * i, 3) = projection->H_y * Skew(p_W_m[i] - p_WI_m);
  }
  return true;
}

KnownFeaturePose Failed(KnownFeaturePose pose, const std::string& why) {
  pose.ok = false;
  pose.failure = why;
  return pose;
}

// Up to max_count accepted matches of `patch` in `region`, best first: `best` (the search's
// winner) and then the next best local minima of the NSSD at least a patch side apart (so a
// wrong winner, e.g. a similar corner elsewhere, leaves the right match among them), each
// refined like the winner (the frontend's search over its 3 x 3 neighbourhood).
std::vector<frontend::MatchResult> AcceptedCandidates(const cv::Mat& image,
                                                      const frontend::PatchTemplate& patch,
                                                      const frontend::SearchRegion& region,
                                                      const frontend::MatchingOptions& matching,
                                                      int max_count,
                                                      const frontend::MatchResult& best) {
  std::vector<frontend::MatchResult> out = {best};
  if (max_count <= 1) return out;
  struct Scored {
    double normalized_ssd;
    int u_px, v_px;
  };
  std::vector<Scored> scored;
  for (const frontend::PixelRun& run : region.runs()) {
    for (int u = run.u_begin_px; u < run.u_end_px; ++u) {
      const frontend::PatchScore score = patch.ScoreAt(image, u, run.v_px);
      if (score.stddev_grey < matching.min_patch_stddev) continue;  // the texture check
      if (score.normalized_ssd <= matching.max_normalized_ssd) {
        scored.push_back({score.normalized_ssd, u, run.v_px});
      }
    }
  }
  std::sort(scored.begin(), scored.end(),
            [](const Scored& a, const Scored& b) { return a.normalized_ssd < b.normalized_ssd; });
  const cv::Rect centres = frontend::PatchCentreArea(image.size(), patch.size_px());
  const auto far_from_all = [&](int u, int v) {
    for (const frontend::MatchResult& m : out) {
      if (std::max(std::abs(u - m.uv_px.x()), std::abs(v - m.uv_px.y())) < patch.size_px()) return false;
    }
    return true;
  };
  for (const Scored& c : scored) {
    if (static_cast<int>(out.size()) >= max_count) break;
    if (!far_from_all(c.u_px, c.v_px)) continue;
    // The 3 x 3 neighbourhood (radius 1.5 px holds exactly its 9 pixels): the same pixel wins,
    // refined as the frontend refines.
    frontend::PredictedMeasurement around;
    around.h_px = Eigen::Vector2d(c.u_px, c.v_px);
    around.S_px2 = kNeighbourhoodRadius_px * kNeighbourhoodRadius_px * Eigen::Matrix2d::Identity();
    const frontend::MatchResult refined = frontend::SearchRegionForPatch(
        image, patch, frontend::SearchRegion::FromEllipse(around, 1.0, centres), matching);
    if (refined.matched()) out.push_back(refined);
  }
  return out;
}

}  // namespace

KnownFeaturePose SolveKnownFeaturePose(const core::CameraModel& camera,
                                       const std::vector<Eigen::Vector3d>& p_W_m,
                                       const std::vector<Eigen::Vector2d>& uv_px,
                                       const KnownFeatureBootstrapOptions& options) {
  CHECK_EQ(p_W_m.size(), uv_px.size());
  KnownFeaturePose pose;
  const int n = static_cast<int>(p_W_m.size());
  if (n < kMinPnpPoints) {
    return Failed(pose, std::to_string(n) + " correspondences, PnP needs " +
                            std::to_string(kMinPnpPoints));
  }
  // SQPnP on the undistorted rays in OpenCV's optical frame (identity intrinsics): the lens
  // model stays the camera model's own.
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> ray_points;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d ray_C = R_IC().transpose() * camera.Unproject(uv_px[i]);
    object_points.emplace_back(p_W_m[i].x(), p_W_m[i].y(), p_W_m[i].z());
    ray_points.emplace_back(ray_C.x() / ray_C.z(), ray_C.y() / ray_C.z());
  }
  cv::Mat rvec_CW, t_CW;
  bool solved = false;
  try {
    solved = cv::solvePnP(object_points, ray_points, cv::Mat::eye(3, 3, CV_64F), cv::noArray(),
                          rvec_CW, t_CW, /*useExtrinsicGuess=*/false, cv::SOLVEPNP_SQPNP);
  } catch (const cv::Exception& e) {
    return Failed(pose, std::string("cv::solvePnP: ") + e.what());
  }
  if (!solved) return Failed(pose, "cv::solvePnP found no pose");
  cv::Mat R_CW_cv;
  cv::Rodrigues(rvec_CW, R_CW_cv);
  Eigen::Matrix3d R_CW;
  Eigen::Vector3d t_CW_m;
  cv::cv2eigen(R_CW_cv, R_CW);
  cv::cv2eigen(t_CW, t_CW_m);
  // y^C = R^CW y^W + t, y^I = R^IC y^C, so R^WI = (R^IC R^CW)ᵀ and p^W_I = −R^WI R^IC t.
  const Eigen::Matrix3d R_WI = (R_IC() * R_CW).transpose();
  pose.q_WI = Eigen::Quaterniond(R_WI).normalized();
  pose.p_WI_m = -R_WI * (R_IC() * t_CW_m);

  // Gauss-Newton on the distorted pixels.
  Eigen::VectorXd residual_px;
  Eigen::MatrixXd J;
  for (int iteration = 0; iteration < kMaxGaussNewtonIterations; ++iteration) {
    if (!Linearize(camera, p_W_m, uv_px, pose.p_WI_m, pose.q_WI, &residual_px, &J)) {
      return Failed(pose, "a known feature does not project from the PnP pose");
    }
    const Eigen::Matrix<double, 6, 1> step = (J.transpose() * J).ldlt().solve(J.transpose() * residual_px);
    if (!step.allFinite()) return Failed(pose, "Gauss-Newton step is not finite");
    pose.p_WI_m += step.head<3>();
    pose.q_WI = (core::QuatFromRotationVector(step.tail<3>()) * pose.q_WI).normalized();
    pose.gauss_newton_iterations = iteration + 1;
    if (step.norm() < kGaussNewtonStepTolerance) break;
  }
  if (!Linearize(camera, p_W_m, uv_px, pose.p_WI_m, pose.q_WI, &residual_px, &J)) {
    return Failed(pose, "a known feature does not project from the refined pose");
  }
  pose.reprojection_error_px.resize(n);
  for (int i = 0; i < n; ++i) {
    pose.reprojection_error_px[i] = residual_px.segment<2>(2 * i).norm();
  }
  pose.max_reprojection_error_px =
      *std::max_element(pose.reprojection_error_px.begin(), pose.reprojection_error_px.end());

  const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(JtJ);
  const double max_eigenvalue = eigen.eigenvalues().maxCoeff();
  if (!(eigen.eigenvalues().minCoeff() > kMinReciprocalCondition * max_eigenvalue)) {
    return Failed(pose, "the pose is not determined by these points (JᵀJ singular)");
  }
  pose.P_pose = options.sigma_pixel_px * options.sigma_pixel_px * JtJ.inverse();
  pose.P_pose = (0.5 * (pose.P_pose + pose.P_pose.transpose())).eval();
  if (pose.max_reprojection_error_px > options.max_reprojection_error_px) {
    std::ostringstream why;
    why << "reprojection error " << pose.max_reprojection_error_px << " px above "
        << options.max_reprojection_error_px << " px (a wrong match?)";
    return Failed(pose, why.str());
  }
  pose.ok = true;
  return pose;
}

KnownFeatureBootstrap BootstrapFromKnownFeatures(const cv::Mat& image,
                                                 const core::CameraModel& camera,
                                                 const std::vector<KnownFeatureTemplate>& features,
                                                 const Eigen::Vector3d& p_WI_assumed_m,
                                                 const Eigen::Quaterniond& q_WI_assumed,
                                                 const KnownFeatureBootstrapOptions& options,
                                                 const frontend::MatchingOptions& matching) {
  CHECK_EQ(image.type(), CV_8UC1);
  frontend::MatchingOptions search_options = matching;
  search_options.max_normalized_ssd = options.max_normalized_ssd;
  KnownFeatureBootstrap out;
  out.searches.resize(features.size());
  // Per found feature: its index and its accepted candidates, best first.
  std::vector<size_t> found;
  std::vector<std::vector<frontend::MatchResult>> candidates;
  for (size_t i = 0; i < features.size(); ++i) {
    const KnownFeatureTemplate& feature = features[i];
    const frontend::PatchTemplate patch(feature.patch);
    const cv::Rect centres = frontend::PatchCentreArea(image.size(), patch.size_px());
    // The region as a round "ellipse" (S = r² I at one sigma) clipped to the patch centres.
    frontend::PredictedMeasurement region;
    if (options.search_radius_px > 0.0) {
      const auto projection = ProjectWorldPoint(camera, p_WI_assumed_m,
                                                core::QuatToWxyz(q_WI_assumed), feature.p_W_m);
      if (!projection || projection->y_I_m.z() <= 0.0) continue;
      region.h_px = projection->uv_px;
      region.S_px2 = options.search_radius_px * options.search_radius_px * Eigen::Matrix2d::Identity();
    } else {
      // The whole image: a circle through the image corners, around the image centre.
      const double half_diagonal_px = 0.5 * std::hypot(image.cols, image.rows);
      region.h_px = 0.5 * Eigen::Vector2d(image.cols - 1, image.rows - 1);
      region.S_px2 = half_diagonal_px * half_diagonal_px * Eigen::Matrix2d::Identity();
    }
    const frontend::SearchRegion pixels =
        frontend::SearchRegion::FromEllipse(region, /*n_sigma=*/1.0, centres);
    KnownFeatureSearch& search = out.searches[i];
    search.searched = !pixels.empty();
    if (!search.searched) continue;
    search.match = frontend::SearchRegionForPatch(image, patch, pixels, search_options);
    if (!search.match.matched()) continue;
    found.push_back(i);
    candidates.push_back(AcceptedCandidates(image, patch, pixels, search_options,
                                            options.candidates_per_feature, search.match));
  }
  out.num_matched = static_cast<int>(found.size());
  if (out.num_matched < options.min_features) {
    out.pose = Failed(out.pose, std::to_string(out.num_matched) + " of " +
                                    std::to_string(features.size()) +
                                    " known features found, the bootstrap needs " +
                                    std::to_string(options.min_features));
    return out;
  }
  // Every combination of one candidate per feature; the pose that reprojects worst-case
  // closest wins (a wrong candidate leaves a residual that 4+ points cannot absorb).
  std::vector<Eigen::Vector3d> p_W_m;
  for (const size_t i : found) p_W_m.push_back(features[i].p_W_m);
  std::vector<size_t> choice(found.size(), 0);  // candidate index per found feature
  std::vector<size_t> best_choice = choice;
  std::optional<KnownFeaturePose> best;
  bool first = true;
  while (true) {
    std::vector<Eigen::Vector2d> uv_px;
    for (size_t j = 0; j < found.size(); ++j) uv_px.push_back(candidates[j][choice[j]].uv_px);
    KnownFeaturePose pose = SolveKnownFeaturePose(camera, p_W_m, uv_px, options);
    if (pose.ok && (!best || pose.max_reprojection_error_px < best->max_reprojection_error_px)) {
      best = pose;
      best_choice = choice;
    }
    if (first) out.pose = std::move(pose);  // the best matches' outcome, reported on failure
    first = false;
    // The next combination, in odometer order.
    size_t j = 0;
    while (j < choice.size() && ++choice[j] == candidates[j].size()) choice[j++] = 0;
    if (j == choice.size()) break;
  }
  if (best) out.pose = std::move(*best);
  for (size_t j = 0; j < found.size(); ++j) out.searches[found[j]].match = candidates[j][best_choice[j]];
  return out;
}

KnownFeatureCut CutKnownFeature(const cv::Mat& image, const Eigen::Vector2d& projection_uv_px,
                                const KnownFeatureBootstrapOptions& options, int window_px,
                                double min_eigenvalue_grey2) {
  KnownFeatureCut cut;
  cut.uv_px = projection_uv_px;
  const bool in_image = projection_uv_px.allFinite() && projection_uv_px.x() >= 0.0 &&
                        projection_uv_px.y() >= 0.0 && projection_uv_px.x() <= image.cols - 1 &&
                        projection_uv_px.y() <= image.rows - 1;
  if (options.corner_search_radius_px <= 0.0 || !in_image) return cut;
  const int u = static_cast<int>(std::lround(projection_uv_px.x()));
  const int v = static_cast<int>(std::lround(projection_uv_px.y()));
  const std::optional<Eigen::Vector2d> corner = frontend::RefineScoredCorner(
      image, u, v, window_px, min_eigenvalue_grey2, cv::Rect(0, 0, image.cols, image.rows));
  if (!corner) return cut;
  const double offset_px = (*corner - projection_uv_px).norm();
  if (offset_px > options.corner_search_radius_px) return cut;
  cut.corner_offset_px = offset_px;
  cut.corner_uv_px = *corner;
  if (offset_px > options.corner_tolerance_px) {
    cut.uv_px = *corner;
    cut.at_corner = true;
  }
  return cut;
}

}  // namespace mimic::backend
