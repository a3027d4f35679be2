#include "backend/exposure_pose.h"

#include <glog/logging.h>

#include "backend/motion_model.h"
#include "core/rotation.h"

namespace mimic::backend {

namespace {
using L = InterfaceLayout;
constexpr int kPoseRows = 7;  // p' (3) then q' (4)
}  // namespace

ExposurePose ExposurePoseOf(const EkfState& state, const TimeOffset* time_offset,
                            const Eigen::Vector3d* w_I_gyro_radps) {
  ExposurePose pose;
  pose.p_WI_m = state.Value(state.p_WI());
  pose.q_WI_wxyz = state.Value(state.q_WI());
  if (time_offset == nullptr) return pose;
  pose.time_offset = time_offset;
  pose.t_d_s = state.Value(*time_offset)(0);
  const double delta_s = pose.t_d_s;
  const InterfaceVector x_I = state.interface_vector();
  const InterfaceVector x_exposed = ArmestoPropagate(x_I, ProcessNoiseVector::Zero(), delta_s);
  pose.p_WI_m = x_exposed.segment<3>(L::kPosition);
  pose.q_WI_wxyz = x_exposed.segment<4>(L::kOrientation);

  InterfaceMatrix F;
  ArmestoJacobians(x_I, delta_s, &F, nullptr);
  pose.dpose_dx_I.topRows<3>() = F.middleRows<3>(L::kPosition);
  pose.dpose_dx_I.bottomRows<4>() = F.middleRows<4>(L::kOrientation);

  const Eigen::Vector3d v = x_I.segment<3>(L::kVelocity);
  const Eigen::Vector3d w = x_I.segment<3>(L::kAngularVelocity);
  const Eigen::Vector3d a = x_I.segment<3>(L::kAcceleration);
  const Eigen::Vector4d q = x_I.segment<4>(L::kOrientation);
  pose.dpose_dt_d.head<3>() = v + delta_s * a + 0.5 * delta_s * delta_s * w.cross(a);
  pose.dpose_dt_d.tail<4>() = core::QuatRightMatrix(core::QuatFromWxyz(q)) *
                              core::dQuatFromRotationVector_dTheta(w * delta_s) * w;
  if (w_I_gyro_radps != nullptr) {
    const Eigen::Vector3d& w_I = *w_I_gyro_radps;
    const Eigen::Quaterniond q_WI = core::QuatFromWxyz(q);
    const Eigen::Quaterniond dq = core::QuatFromRotationVector(w_I * delta_s);
    pose.q_WI_wxyz = core::QuatToWxyz((q_WI * dq).normalized());
    pose.dpose_dx_I.bottomRows<4>().setZero();
    pose.dpose_dx_I.bottomRows<4>().middleCols<4>(L::kOrientation) = core::QuatRightMatrix(dq);
    pose.dpose_dt_d.tail<4>() =
        core::QuatLeftMatrix(q_WI) * core::dQuatFromRotationVector_dTheta(w_I * delta_s) * w_I;
  }
  return pose;
}

const ExposurePose& ExposureOrState(const EkfState& state, const ExposurePose* exposure,
                                    std::optional<ExposurePose>* storage) {
  if (exposure != nullptr) return *exposure;
  return storage->emplace(ExposurePoseOf(state, nullptr));
}

std::vector<JacobianBlock> ExposurePoseBlocks(const EkfState& state, const ExposurePose& pose,
                                              const Eigen::MatrixXd& H_p, const Eigen::MatrixXd& H_q) {
  CHECK_EQ(H_p.cols(), 3);
  CHECK_EQ(H_q.cols(), 4);
  CHECK_EQ(H_p.rows(), H_q.rows());
  if (pose.time_offset == nullptr) return {{&state.p_WI(), H_p}, {&state.q_WI(), H_q}};
  Eigen::MatrixXd H_pose(H_p.rows(), kPoseRows);
  H_pose << H_p, H_q;
  const Eigen::MatrixXd H_x_I = H_pose * pose.dpose_dx_I;
  // The exposure pose depends on p, q, v, ω and a (not on the bias: F's bias columns are zero
  // in the pose rows).
  const std::pair<const Variable*, int> parts[] = {
      {&state.p_WI(), L::kPosition},      {&state.q_WI(), L::kOrientation},
      {&state.v_W(), L::kVelocity},       {&state.w_W(), L::kAngularVelocity},
      {&state.a_W(), L::kAcceleration}};
  std::vector<JacobianBlock> blocks;
  for (const auto& [variable, column] : parts) {
    blocks.push_back({variable, H_x_I.middleCols(column, variable->size())});
  }
  blocks.push_back({pose.time_offset, H_pose * pose.dpose_dt_d});
  return blocks;
}

}  // namespace mimic::backend
