#include "backend/smoother/residuals.h"

#include <Eigen/Cholesky>
#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>
#include <cmath>
#include <glog/logging.h>

#include "backend/accel_measurement.h"
#include "backend/smoother/rotation_manifold.h"
#include "core/rotation.h"

namespace mimic::backend::smoother {

ReprojectionCost::ReprojectionCost(const core::CameraModel& camera, const Eigen::Vector2d& z_px,
                                   double sigma_px)
    : camera_(camera),
      z_px_(z_px),
      c_px_(camera.principal_point_px()),
      inv_sigma_px_(1.0 / sigma_px) {
  CHECK_GT(sigma_px, 0.0);
}

bool ReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> p_WI(parameters[0]);
  const Eigen::Map<const Eigen::Vector4d> q_WI_wxyz(parameters[1]);
  const Eigen::Map<const Eigen::Vector3d> p_W(parameters[2]);
  const double focal_scale = parameters[3][0];
  // The quadratic-form R(q) and its exact derivative (core/rotation.h); at a unit q (the
  // manifold keeps it unit) it is the rotation.
  const Eigen::Matrix3d R_WI = core::RotationMatrixFromWxyz(q_WI_wxyz);
  const Eigen::Vector3d d_W = p_W - p_WI;
  const Eigen::Vector3d y_I = R_WI.transpose() * d_W;
  Eigen::Vector2d uv_calibrated_px;
  Eigen::Matrix<double, 2, 3> J_uv_y;
  if (!camera_.Project(y_I, &uv_calibrated_px, &J_uv_y)) return false;
  const Eigen::Vector2d offset_px = uv_calibrated_px - c_px_;
  const Eigen::Vector2d uv_px = c_px_ + focal_scale * offset_px;
  Eigen::Map<Eigen::Vector2d>{residuals} = inv_sigma_px_ * (uv_px - z_px_);
  if (jacobians == nullptr) return true;
  const Eigen::Matrix<double, 2, 3> J_r_y = (inv_sigma_px_ * focal_scale) * J_uv_y;
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>{jacobians[0]} = -J_r_y * R_WI.transpose();
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 4, Eigen::RowMajor>>{jacobians[1]} =
        J_r_y * core::dRotateInverse_dWxyz(q_WI_wxyz, d_W);
  }
  if (jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>{jacobians[2]} = J_r_y * R_WI.transpose();
  }
  if (jacobians[3] != nullptr) {
    Eigen::Map<Eigen::Vector2d>{jacobians[3]} = inv_sigma_px_ * offset_px;
  }
  return true;
}

namespace {

// r = L⁻¹ θ for a 3-vector.
template <typename T>
void Whiten(const Eigen::Matrix3d& sqrt_information, const T theta[3], T* residual) {
  for (int i = 0; i < 3; ++i) {
    residual[i] = T(sqrt_information(i, 0)) * theta[0] + T(sqrt_information(i, 1)) * theta[1] +
                  T(sqrt_information(i, 2)) * theta[2];
  }
}

// Ceres' quaternion helpers use (w, x, y, z), the smoother's storage order.
struct OrientationResidual {
  template <typename T>
  bool operator()(const T* q_WI, const T* dtheta_WO, T* residual) const {
    T q_align[4];
    ceres::AngleAxisToQuaternion(dtheta_WO, q_align);
    const T z[4] = {T(z_wxyz[0]), T(z_wxyz[1]), T(z_wxyz[2]), T(z_wxyz[3])};
    T z_aligned[4];
    ceres::QuaternionProduct(q_align, z, z_aligned);
    const T z_inv[4] = {z_aligned[0], -z_aligned[1], -z_aligned[2], -z_aligned[3]};
    T error[4];
    ceres::QuaternionProduct(q_WI, z_inv, error);
    T theta[3];
    ShortRotationVector(error, theta);
    Whiten(sqrt_information, theta, residual);
    return true;
  }
  Eigen::Vector4d z_wxyz;
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();
};

struct GyroResidual {
  template <typename T>
  bool operator()(const T* q_i, const T* q_j, T* residual) const {
    const T q_i_inv[4] = {q_i[0], -q_i[1], -q_i[2], -q_i[3]};
    T relative[4];  // q_i⁻¹ ⊗ q_j, the rotation the poses say
    ceres::QuaternionProduct(q_i_inv, q_j, relative);
    const T dq_inv[4] = {T(dq_wxyz[0]), T(-dq_wxyz[1]), T(-dq_wxyz[2]), T(-dq_wxyz[3])};
    T error[4];
    ceres::QuaternionProduct(dq_inv, relative, error);
    T theta[3];
    ShortRotationVector(error, theta);
    Whiten(sqrt_information, theta, residual);
    return true;
  }
  Eigen::Vector4d dq_wxyz;
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();
};

struct AccelerationResidual {
  template <typename T>
  bool operator()(const T* p_i, const T* v_i, const T* b_i, const T* p_j, const T* v_j,
                  const T* b_j, const T* dtheta_WO, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Vec3> pi(p_i), vi(v_i), bi(b_i), pj(p_j), vj(v_j), bj(b_j);
    const Vec3 dp_s = dp_W_m.cast<T>(), dv_s = dv_W_mps.cast<T>();
    Vec3 dp_rotated, dv_rotated;
    ceres::AngleAxisRotatePoint(dtheta_WO, dp_s.data(), dp_rotated.data());
    ceres::AngleAxisRotatePoint(dtheta_WO, dv_s.data(), dv_rotated.data());
    const T dt(dt_s);
    const Vec3 g_minus_b = g_W_mps2.cast<T>() - bi;
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = pj - pi - vi * dt - dp_rotated - g_minus_b * (T(0.5) * dt * dt);
    e.template tail<3>() = vj - vi - dv_rotated - g_minus_b * dt;
    Eigen::Map<Eigen::Matrix<T, 9, 1>> r(residual);
    r.template head<6>() = sqrt_information.cast<T>() * e;
    r.template tail<3>() = (bj - bi) * T(inv_sigma_bias_walk_mps2);
    return true;
  }
  double dt_s = 0.0;
  Eigen::Vector3d dp_W_m, dv_W_mps, g_W_mps2;
  Eigen::Matrix<double, 6, 6> sqrt_information;
  double inv_sigma_bias_walk_mps2 = 0.0;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakeOrientationCost(const Eigen::Quaterniond& z_WI,
                                                         double sigma_rad) {
  CHECK_GT(sigma_rad, 0.0);
  return MakeOrientationCost(z_WI, sigma_rad * sigma_rad * Eigen::Matrix3d::Identity());
}

std::unique_ptr<ceres::CostFunction> MakeOrientationCost(const Eigen::Quaterniond& z_WI,
                                                         const Eigen::Matrix3d& covariance_W_rad2) {
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance_W_rad2);
  CHECK(llt.info() == Eigen::Success) << "orientation covariance not positive definite";
  auto* functor = new OrientationResidual;
  functor->z_wxyz = core::QuatToWxyz(z_WI.normalized());
  functor->sqrt_information = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  return std::make_unique<ceres::AutoDiffCostFunction<OrientationResidual, 3, 4, 3>>(functor);
}

std::unique_ptr<ceres::CostFunction> MakeAccelerationCost(const PreintegratedAccel& preintegrated,
                                                          double gravity_mps2,
                                                          double sigma_bias_rate_mps3) {
  CHECK_GT(preintegrated.dt_s, 0.0);
  CHECK_GT(sigma_bias_rate_mps3, 0.0);
  auto* functor = new AccelerationResidual;
  functor->dt_s = preintegrated.dt_s;
  functor->dp_W_m = preintegrated.dp_W_m;
  functor->dv_W_mps = preintegrated.dv_W_mps;
  functor->g_W_mps2 = GravityInWorld(gravity_mps2);
  // Σ = L Lᵀ, so L⁻¹ e is white: the square root of the information.
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(preintegrated.covariance);
  CHECK(llt.info() == Eigen::Success) << "preintegrated covariance not positive definite";
  functor->sqrt_information = llt.matrixL().solve(Eigen::Matrix<double, 6, 6>::Identity());
  functor->inv_sigma_bias_walk_mps2 = 1.0 / (sigma_bias_rate_mps3 * std::sqrt(preintegrated.dt_s));
  return std::make_unique<
      ceres::AutoDiffCostFunction<AccelerationResidual, 9, 3, 3, 3, 3, 3, 3, 3>>(functor);
}

std::unique_ptr<ceres::CostFunction> MakeGyroCost(const PreintegratedRotation& preintegrated) {
  const Eigen::LLT<Eigen::Matrix3d> llt(preintegrated.covariance_rad2);
  CHECK(llt.info() == Eigen::Success) << "gyro covariance not positive definite";
  auto* functor = new GyroResidual;
  functor->dq_wxyz = core::QuatToWxyz(preintegrated.dq_I.normalized());
  functor->sqrt_information = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  return std::make_unique<ceres::AutoDiffCostFunction<GyroResidual, 3, 4, 4>>(functor);
}

}  // namespace mimic::backend::smoother
