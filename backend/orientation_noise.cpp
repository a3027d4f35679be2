#include "backend/orientation_noise.h"

#include "core/rotation.h"

namespace mimic::backend {

Eigen::Matrix3d OrientationErrorCovariance_W(const MeasurementNoiseOptions& noise) {
  if (!noise.heading_tilt_orientation_noise()) {
    const double sigma_rad = kRotationVectorPerQuaternionComponent * noise.sigma_orientation;
    return sigma_rad * sigma_rad * Eigen::Matrix3d::Identity();
  }
  const double h = noise.sigma_orientation_heading_rad, t = noise.sigma_orientation_tilt_rad;
  return Eigen::Vector3d(t * t, h * h, t * t).asDiagonal();
}

Eigen::Matrix4d OrientationMeasurementCovariance(const MeasurementNoiseOptions& noise,
                                                 const Eigen::Quaterniond& z) {
  if (!noise.heading_tilt_orientation_noise()) {
    return noise.sigma_orientation * noise.sigma_orientation * Eigen::Matrix4d::Identity();
  }
  const Eigen::Vector4d z_wxyz = core::QuatToWxyz(z.normalized());
  const Eigen::Matrix<double, 4, 3> G = core::QuatRightMatrix(z.normalized()).rightCols<3>();
  const double sigma_norm =
      std::min(noise.sigma_orientation_heading_rad, noise.sigma_orientation_tilt_rad) /
      kRotationVectorPerQuaternionComponent;
  return 0.25 * G * OrientationErrorCovariance_W(noise) * G.transpose() +
         sigma_norm * sigma_norm * z_wxyz * z_wxyz.transpose();
}

}  // namespace mimic::backend
