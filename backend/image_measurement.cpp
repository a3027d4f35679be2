#include "backend/image_measurement.h"

#include <glog/logging.h>

#include "backend/ekf_update.h"
#include "core/rotation.h"

#include <limits>

namespace mimic::backend {

std::optional<DirectionProjection> ProjectWorldDirection(const core::CameraModel& camera,
                                                         const Eigen::Vector4d& q_WI_wxyz,
                                                         const Eigen::Vector3d& d_W) {
  const Eigen::Matrix3d R_IW = core::RotationMatrixFromWxyz(q_WI_wxyz).transpose();
  DirectionProjection out;
  out.d_I = R_IW * d_W;
  Eigen::Matrix<double, 2, 3> J_uv_dI;
  if (!camera.Project(out.d_I, &out.uv_px, &J_uv_dI)) return std::nullopt;
  out.H_d = J_uv_dI * R_IW;
  out.H_q = J_uv_dI * core::dRotateInverse_dWxyz(q_WI_wxyz, d_W);
  return out;
}

std::optional<PointProjection> ProjectWorldPoint(const core::CameraModel& camera,
                                                 const Eigen::Vector3d& p_WI_m,
                                                 const Eigen::Vector4d& q_WI_wxyz,
                                                 const Eigen::Vector3d& y_W_m) {
  const std::optional<DirectionProjection> d = ProjectWorldDirection(camera, q_WI_wxyz, y_W_m - p_WI_m);
  if (!d) return std::nullopt;
  PointProjection out;
  out.uv_px = d->uv_px;
  out.y_I_m = d->d_I;
  out.H_y = d->H_d;
  out.H_p = -d->H_d;
  out.H_q = d->H_q;
  return out;
}

namespace {

// Fills R, S from the Jacobian blocks already in `prediction`.
void FinishPrediction(const EkfState& state, double sigma_px, ImagePrediction* prediction) {
  prediction->R_px2 = sigma_px * sigma_px * Eigen::Matrix2d::Identity();
  prediction->S_px2 = InnovationCovariance(state, prediction->H, prediction->R_px2);
}

// The pose blocks (exposure_pose.h) followed by the feature's.
std::vector<JacobianBlock> WithFeatureBlock(std::vector<JacobianBlock> pose_blocks,
                                            JacobianBlock feature_block) {
  pose_blocks.push_back(std::move(feature_block));
  return pose_blocks;
}

}  // namespace

std::optional<ImagePrediction> PredictPointFeature(const EkfState& state,
                                                   const core::CameraModel& camera,
                                                   const PointFeature& feature, double sigma_px,
                                                   const ExposurePose* exposure) {
  std::optional<ExposurePose> at_state;
  const ExposurePose& pose = ExposureOrState(state, exposure, &at_state);
  const std::optional<PointProjection> proj =
      ProjectWorldPoint(camera, pose.p_WI_m, pose.q_WI_wxyz, state.Value(feature));
  if (!proj) return std::nullopt;
  ImagePrediction prediction;
  prediction.uv_px = proj->uv_px;
  prediction.depth_m = proj->y_I_m.z();
  prediction.H = WithFeatureBlock(ExposurePoseBlocks(state, pose, proj->H_p, proj->H_q),
                                  {&feature, proj->H_y});
  FinishPrediction(state, sigma_px, &prediction);
  return prediction;
}

std::optional<ImagePrediction> PredictRayFeature(const EkfState& state,
                                                 const core::CameraModel& camera,
                                                 const RayFeature& feature, double depth_m,
                                                 double sigma_px, const ExposurePose* exposure) {
  std::optional<ExposurePose> at_state;
  const ExposurePose& pose = ExposureOrState(state, exposure, &at_state);
  const RayFeature::Vector ray = state.Value(feature);
  const std::optional<PointProjection> proj = ProjectWorldPoint(
      camera, pose.p_WI_m, pose.q_WI_wxyz, RayFeature::PointAtDepth(ray, depth_m));
  if (!proj) return std::nullopt;
  ImagePrediction prediction;
  prediction.uv_px = proj->uv_px;
  prediction.depth_m = proj->y_I_m.z();
  prediction.H = WithFeatureBlock(ExposurePoseBlocks(state, pose, proj->H_p, proj->H_q),
                                  {&feature, proj->H_y * RayFeature::dPointAtDepth_dRay(depth_m)});
  FinishPrediction(state, sigma_px, &prediction);
  return prediction;
}

std::optional<ImagePrediction> PredictInverseDepthFeature(const EkfState& state,
                                                          const core::CameraModel& camera,
                                                          const InverseDepthFeature& feature,
                                                          double sigma_px,
                                                          const ExposurePose* exposure) {
  std::optional<ExposurePose> at_state;
  const ExposurePose& pose = ExposureOrState(state, exposure, &at_state);
  const InverseDepthFeature::Vector f = state.Value(feature);
  const double rho = InverseDepthFeature::InverseDepth(f);
  const Eigen::Vector3d x0_minus_p = InverseDepthFeature::Anchor(f) - pose.p_WI_m;
  const std::optional<DirectionProjection> proj = ProjectWorldDirection(
      camera, pose.q_WI_wxyz, rho * x0_minus_p + InverseDepthFeature::Direction(f));
  if (!proj) return std::nullopt;
  ImagePrediction prediction;
  prediction.uv_px = proj->uv_px;
  // d^I = ρ y^I: its z is the depth times ρ; at ρ ≤ 0 (beyond infinity) the point is in front
  // when d^I is.
  prediction.depth_m = rho > 0.0 ? proj->d_I.z() / rho
                                 : (proj->d_I.z() > 0.0 ? std::numeric_limits<double>::infinity() : -1.0);
  Eigen::Matrix<double, 2, InverseDepthFeature::kSize> H_f;
  H_f << rho * proj->H_d, proj->H_d * InverseDepthFeature::dDirection_dAngles(f), proj->H_d * x0_minus_p;
  prediction.H = WithFeatureBlock(ExposurePoseBlocks(state, pose, -rho * proj->H_d, proj->H_q),
                                  {&feature, H_f});
  FinishPrediction(state, sigma_px, &prediction);
  return prediction;
}

void AppendImageMeasurement(const ImagePrediction& prediction, const Eigen::Vector2d& uv_measured_px,
                            MeasurementStack* stack) {
  CHECK(stack != nullptr);
  stack->Append(uv_measured_px, prediction.uv_px, prediction.R_px2, prediction.H);
}

}  // namespace mimic::backend
