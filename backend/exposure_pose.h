#pragma once
// The interface pose at the camera's exposure when the filter estimates the camera-inertial
// time offset t_d (TimeOffset, ekf_variable.h). The state stands at the frame's stamp t_c on the
// inertial clock; the frame was exposed at t_c + t_d. Instead of moving the filter there (which
// would reorder the frame among the inertial samples), the pose is extrapolated over δ = t̂_d
// with the motion model's mean (ArmestoPropagate at zero noise; δ may be negative):
//   p' = p + v δ + δ²/2 a + δ³/6 (ω × a),   q' = q(ω δ) ⊗ q,
// so the image model is evaluated at (p', q'), and its Jacobians w.r.t. the state follow by the
// chain rule (Li and Mourikis 2014, VINS-Mono's and OpenVINS' online temporal calibration):
//   ∂(p', q')/∂x_I = the position and orientation rows of the motion model's F(δ),
//   ∂p'/∂t_d = v + δ a + δ²/2 (ω × a),   ∂q'/∂t_d = QuatRightMatrix(q) ∂q(θ)/∂θ|_{θ=ωδ} ω.
// Without a time offset the exposure pose is the state's pose, with identity Jacobians.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "backend/ekf_state.h"
#include "backend/interface_state.h"

namespace mimic::backend {

struct ExposurePose {
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_WI_wxyz = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  // Null: the pose at the frame's stamp (no time offset in the state).
  const TimeOffset* time_offset = nullptr;
  double t_d_s = 0.0;
  // ∂(p', q')/∂x_I (rows: p' then q') and ∂(p', q')/∂t_d; set with a time offset only.
  Eigen::Matrix<double, 7, InterfaceLayout::kSize> dpose_dx_I =
      Eigen::Matrix<double, 7, InterfaceLayout::kSize>::Zero();
  Eigen::Matrix<double, 7, 1> dpose_dt_d = Eigen::Matrix<double, 7, 1>::Zero();
};

// The pose at t_c + t̂_d; `time_offset` may be null (then the state's pose). With
// `w_I_gyro_radps` (the gyro's mean rate between exposure and stamp, gyro_window.h) the
// rotation over δ is the gyro's, q' = q ⊗ q(ω̄^I δ), instead of the state's ω̂:
//   ∂q'/∂q = QuatRightMatrix(q(ω̄^I δ)),   ∂q'/∂t_d = QuatLeftMatrix(q) ∂q(θ)/∂θ|_{θ=ω̄δ} ω̄^I,
// and q' no longer depends on ω̂ (the gyro's noise over the interval is left out of R: its
// effect, σ_ω/√n · |δ|, is well below a pixel).
ExposurePose ExposurePoseOf(const EkfState& state, const TimeOffset* time_offset,
                            const Eigen::Vector3d* w_I_gyro_radps = nullptr);

// `exposure`, or when it is null the state's own pose, made in *storage. A reference, not a
// copy: the ray particles predict hundreds of times per frame from one exposure.
const ExposurePose& ExposureOrState(const EkfState& state, const ExposurePose* exposure,
                                    std::optional<ExposurePose>* storage);

// The Jacobian blocks, w.r.t. the state, of a measurement whose Jacobians w.r.t. the exposure
// pose are H_p (rows x 3) and H_q (rows x 4): {p_WI: H_p, q_WI: H_q} without a time offset;
// with one, a block for each interface variable the pose depends on and one for t_d.
std::vector<JacobianBlock> ExposurePoseBlocks(const EkfState& state, const ExposurePose& pose,
                                              const Eigen::MatrixXd& H_p, const Eigen::MatrixXd& H_q);

}  // namespace mimic::backend
