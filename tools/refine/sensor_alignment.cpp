#include "tools/refine/sensor_alignment.h"

#include <Eigen/SVD>

#include "backend/orientation_measurement.h"

namespace mimic::tools::refine {

Eigen::Quaterniond ChordalMean(const std::vector<Eigen::Quaterniond>& rotations) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Eigen::Quaterniond& q : rotations) sum += q.normalized().toRotationMatrix();
  // argmin_R Σ ||R − R_k||_F over SO(3) is U diag(1, 1, det(U Vᵀ)) Vᵀ for sum = U S Vᵀ.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return Eigen::Quaterniond(svd.matrixU() * D * svd.matrixV().transpose()).normalized();
}

std::optional<SensorAlignment> MeanSensorAlignment(
    const core::Trajectory& trajectory_WI, const std::vector<core::OrientationSample>& readings,
    const Eigen::Quaterniond& q_IS) {
  std::vector<Eigen::Quaterniond> alignments;
  for (const core::OrientationSample& reading : readings) {
    const std::optional<core::StampedPose> T_WI = core::InterpolatePose(trajectory_WI, reading.t_ns);
    if (!T_WI) continue;
    alignments.push_back(backend::AlignSensorReference(T_WI->q_RB, q_IS, reading.q_OS));
  }
  if (alignments.empty()) return std::nullopt;
  SensorAlignment out;
  out.q_WO = ChordalMean(alignments);
  out.readings = static_cast<int>(alignments.size());
  return out;
}

}  // namespace mimic::tools::refine
