#include "backend/image_measurement.h"

#include <glog/logging.h>

#include "backend/ekf_update.h"
#include "core/rotation.h"

namespace mimic::backend {

std::optional<PointProjection> ProjectWorldPoint(const core::CameraModel& camera,
                                                 const Eigen::Vector3d& p_WI_m,
                                                 const Eigen::Vector4d& q_WI_wxyz,
                                                 const Eigen::Vector3d& y_W_m) {
  const Eigen::Vector3d d_W = y_W_m - p_WI_m;
  const Eigen::Matrix3d R_IW = core::RotationMatrixFromWxyz(q_WI_wxyz).transpose();
  PointProjection out;
  out.y_I_m = R_IW * d_W;
  Eigen::Matrix<double, 2, 3> J_uv_yI;
  if (!camera.Project(out.y_I_m, &out.uv_px, &J_uv_yI)) return std::nullopt;
  out.H_y = J_uv_yI * R_IW;
  out.H_p = -out.H_y;
  out.H_q = J_uv_yI * core::dRotateInverse_dWxyz(q_WI_wxyz, d_W);
  return out;
}

namespace {

// Fills R, S from the Jacobian blocks already in `prediction`.
void FinishPrediction(const EkfState& state, double sigma_px, ImagePrediction* prediction) {
  prediction->R_px2 = sigma_px * sigma_px * Eigen::Matrix2d::Identity();
  prediction->S_px2 = InnovationCovariance(state, prediction->H, prediction->R_px2);
}

}  // namespace

std::optional<ImagePrediction> PredictPointFeature(const EkfState& state,
                                                   const core::CameraModel& camera,
                                                   const PointFeature& feature, double sigma_px) {
  const std::optional<PointProjection> proj =
      ProjectWorldPoint(camera, state.Value(state.p_WI()), state.Value(state.q_WI()),
                        state.Value(feature));
  if (!proj) return std::nullopt;
  ImagePrediction prediction;
  prediction.uv_px = proj->uv_px;
  prediction.depth_m = proj->y_I_m.z();
  prediction.H = {{&state.p_WI(), proj->H_p}, {&state.q_WI(), proj->H_q}, {&feature, proj->H_y}};
  FinishPrediction(state, sigma_px, &prediction);
  return prediction;
}

std::optional<ImagePrediction> PredictRayFeature(const EkfState& state,
                                                 const core::CameraModel& camera,
                                                 const RayFeature& feature, double depth_m,
                                                 double sigma_px) {
  const RayFeature::Vector ray = state.Value(feature);
  const std::optional<PointProjection> proj =
      ProjectWorldPoint(camera, state.Value(state.p_WI()), state.Value(state.q_WI()),
                        RayFeature::PointAtDepth(ray, depth_m));
  if (!proj) return std::nullopt;
  ImagePrediction prediction;
  prediction.uv_px = proj->uv_px;
  prediction.depth_m = proj->y_I_m.z();
  prediction.H = {{&state.p_WI(), proj->H_p},
                  {&state.q_WI(), proj->H_q},
                  {&feature, proj->H_y * RayFeature::dPointAtDepth_dRay(depth_m)}};
  FinishPrediction(state, sigma_px, &prediction);
  return prediction;
}

void AppendImageMeasurement(const ImagePrediction& prediction, const Eigen::Vector2d& uv_measured_px,
                            MeasurementStack* stack) {
  CHECK(stack != nullptr);
  stack->Append(uv_measured_px, prediction.uv_px, prediction.R_px2, prediction.H);
}

}  // namespace mimic::backend
