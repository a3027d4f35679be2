#pragma once
// The EKF state vector x and its covariance P, owned together (OpenVINS State/StateHelper
// style). Layout: the 19-dim interface block (p_WI, q_WI, v_W, w_W, a_W, b_W; see
// interface_state.h) at rows 0..18, then the map features (PointFeature, RayFeature, InverseDepthFeature) in the
// order they were added. Every access goes through a typed variable, which carries its slice;
// removing a variable re-indexes the ones behind it.
//
// Invariants kept by every operation here: P is exactly symmetric (each operation writes one
// triangle and mirrors it, or symmetrizes the block it computed) and positive semi-definite up
// to rounding (each operation is a congruence T P Tᵀ plus a PSD noise term, or a principal
// submatrix, or the EKF's P − K S Kᵀ).
//
// Cost: value access O(size); adding a variable O(n·k) for the cross-covariance plus the O(n²)
// reallocation of P; removing O(n²) (copying P); PropagateInterface O(19²·n); ApplyCorrection
// O(n²·m) for an m-row measurement. n is the state dimension, 19 + 3·(points) + 6·(rays).

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "backend/ekf_variable.h"
#include "backend/interface_state.h"

namespace mimic::backend {

class EkfState {
 public:
  // The interface block alone, with covariance P_II (19x19, symmetric PSD; symmetrized here).
  // q_WI is normalized on entry with P carried through (NormalizeUnitVariables), so a P_qq
  // with a radial part loses it. CHECK-fails on non-finite input.
  EkfState(const InterfaceState& x_I, const InterfaceMatrix& P_II);
  EkfState(const EkfState&) = delete;  // variables point back to their state
  EkfState& operator=(const EkfState&) = delete;

  // ---- The interface variables ----
  const Position& p_WI() const { return *p_WI_; }
  const Orientation& q_WI() const { return *q_WI_; }
  const Velocity& v_W() const { return *v_W_; }
  const AngularVelocity& w_W() const { return *w_W_; }
  const Acceleration& a_W() const { return *a_W_; }
  const AccelBias& b_W() const { return *b_W_; }

  InterfaceVector interface_vector() const { return x_.head<InterfaceLayout::kSize>(); }
  InterfaceState interface_state() const { return InterfaceState::FromVector(interface_vector()); }
  InterfaceMatrix interface_covariance() const {
    return P_.topLeftCorner<InterfaceLayout::kSize, InterfaceLayout::kSize>();
  }

  // ---- Whole state (read-only; for reports, health checks and tests) ----
  int dim() const { return static_cast<int>(x_.size()); }
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::MatrixXd& P() const { return P_; }
  // All variables in state order: the six interface variables, then the features.
  const std::vector<std::shared_ptr<Variable>>& variables() const { return variables_; }
  // Map features (points and rays): the variables after the interface block, less the
  // calibration variables (sensor alignment, time offset) there are.
  int num_features() const {
    return static_cast<int>(variables_.size()) - kNumInterfaceVariables - (has_alignment_ ? 1 : 0) -
           (has_time_offset_ ? 1 : 0);
  }
  bool Contains(const Variable& v) const { return v.owner_ == this; }

  // ---- Typed values ----
  template <typename T>
  typename T::Vector Value(const T& v) const {
    CheckContains(v);
    return x_.segment<T::kSize>(v.index());
  }
  // Overwrites the value, leaving P unchanged (e.g. to seed a simulation).
  template <typename T>
  void SetValue(const T& v, const typename T::Vector& value) {
    CheckContains(v);
    x_.segment<T::kSize>(v.index()) = value;
  }

  // P_aa and P_ab as read-only views of P (no copy).
  Eigen::Block<const Eigen::MatrixXd> Covariance(const Variable& a) const { return Covariance(a, a); }
  Eigen::Block<const Eigen::MatrixXd> Covariance(const Variable& a, const Variable& b) const;
  // P(:, v): all rows, the variable's columns (n × size), a view.
  Eigen::MatrixXd::ConstColsBlockXpr CovarianceColumns(const Variable& v) const;
  // The joint covariance of several variables (the sum of their sizes, in the given order).
  Eigen::MatrixXd JointCovariance(const std::vector<const Variable*>& vars) const;

  // ---- Adding and removing map features ----
  // A new variable z = g(x) + noise, linearized: its covariance is J P Jᵀ + N and its
  // cross-covariance with everything already in the state is J P, where J = Σ blocks (each
  // block's columns are one existing variable; the rest of J is zero) and N (size x size,
  // symmetric PSD) is the noise added by the initialization. An empty `blocks` adds an
  // independent variable with covariance N. CHECK-fails on non-finite input, wrong sizes or a
  // block naming a variable that is not in this state.
  std::shared_ptr<PointFeature> AddPointFeature(const Eigen::Vector3d& y_W_m,
                                                const std::vector<JacobianBlock>& blocks,
                                                const Eigen::Matrix3d& N);
  // A known feature: y^W exact up to sigma_m (0: fixed, zero covariance), independent of all.
  std::shared_ptr<PointFeature> AddKnownPoint(const Eigen::Vector3d& y_W_m, double sigma_m);
  // The orientation sensor's alignment correction δθ (SensorAlignment), independent of all,
  // with covariance P_dtheta (3x3, symmetric PSD). It stays in the state, after the interface
  // block's variables and among the features; the motion model leaves it constant.
  std::shared_ptr<SensorAlignment> AddSensorAlignment(const Eigen::Vector3d& dtheta_WO_rad,
                                                      const Eigen::Matrix3d& P_dtheta_rad2);
  // The camera-inertial time offset t_d (TimeOffset), independent of all, with variance
  // variance_s2; like the alignment it stays in the state among the features.
  std::shared_ptr<TimeOffset> AddTimeOffset(double t_d_s, double variance_s2);
  std::shared_ptr<RayFeature> AddRayFeature(const RayFeature::Vector& ray_W,
                                            const std::vector<JacobianBlock>& blocks,
                                            const Eigen::Matrix<double, 6, 6>& N);
  // An inverse-depth point (InverseDepthFeature), with blocks and N as for AddPointFeature.
  std::shared_ptr<InverseDepthFeature> AddInverseDepthFeature(const InverseDepthFeature::Vector& f_W,
                                                              const std::vector<JacobianBlock>& blocks,
                                                              const Eigen::Matrix<double, 6, 6>& N);
  // Drops a feature (its rows and columns; a marginalization). The interface variables cannot
  // be removed. The handle's index becomes −1.
  void Remove(const Variable& feature);
  // Converts a ray into the point at depth λ: y^W = r^W + λ h^W with ∂y/∂(r, h) = [I, λI]
  // and the depth's own uncertainty added as σ_λ² h hᵀ (along the ray). The ray is removed;
  // the point is appended. Requires depth_m > 0 and sigma_depth_m >= 0.
  std::shared_ptr<PointFeature> ReplaceRayByPoint(const RayFeature& ray, double depth_m,
                                                  double sigma_depth_m);
  // Converts an inverse-depth feature into its point y^W = x0 + m/ρ, with P carried through
  // ∂y/∂(x0, θ, φ, ρ) (exact to first order; the caller converts only once that is linear,
  // backend/inverse_depth.h). The feature is removed; the point is appended. Requires ρ > 0.
  std::shared_ptr<PointFeature> ReplaceInverseDepthByPoint(const InverseDepthFeature& feature);

  // ---- The filter steps (used by Predict and Update; see ekf_predict.h, ekf_update.h) ----
  // x_I ← x_I_new; P_II ← F P_II Fᵀ + Q_II; P_IY ← F P_IY (and P_YI = P_IYᵀ). The features'
  // block P_YY is not touched: O(19²·n) instead of the O(n³) of a full F P Fᵀ.
  void PropagateInterface(const InterfaceVector& x_I_new, const InterfaceMatrix& F,
                          const InterfaceMatrix& Q_II);
  // The EKF correction in square-root form: x ← x + dx, P ← P − W Wᵀ (W = K·L for S = L Lᵀ,
  // so W Wᵀ = K S Kᵀ), computed as a symmetric rank update of one triangle and mirrored, then
  // unit-norm variables renormalized (NormalizeUnitVariables). dx: n, W: n x m.
  void ApplyCorrection(const Eigen::VectorXd& dx, const Eigen::MatrixXd& W);
  // Renormalizes q_WI and every ray direction, carrying P through the normalization's Jacobian
  // J = (I − u uᵀ)/|v| (u = v/|v|): P ← T P Tᵀ with T = I except J on the slice. This removes
  // the (meaningless) radial part of those variables' covariance, leaving it tangent to the
  // unit sphere.
  void NormalizeUnitVariables();
  // P_yy ← P_yy + variance I for every point feature that is not known (a random walk of the
  // map points; ProcessNoiseOptions::sigma_point_drift_m_per_sqrt_s).
  void AddPointFeatureNoise(double variance_m2);
  // P_vv ← P_vv + Q (Q symmetric PSD, size x size): a random walk of one variable over a step
  // (the time offset), or a covariance an update must leave as it was (ekf_update.h).
  void AddCovariance(const Variable& v, const Eigen::MatrixXd& Q);

 private:
  static constexpr int kNumInterfaceVariables = 6;

  void CheckContains(const Variable& v) const;
  void Insert(const std::shared_ptr<Variable>& var, const Eigen::VectorXd& value,
              const std::vector<JacobianBlock>& blocks, const Eigen::MatrixXd& N);
  // Renormalizes one variable's unit-norm slice (see NormalizeUnitVariables).
  void NormalizeVariable(const Variable& v);
  // P ← T P Tᵀ with T = I except M on rows [index, index + size).
  void TransformSlice(int index, const Eigen::MatrixXd& M);

  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  std::vector<std::shared_ptr<Variable>> variables_;
  std::shared_ptr<Position> p_WI_;
  std::shared_ptr<Orientation> q_WI_;
  std::shared_ptr<Velocity> v_W_;
  std::shared_ptr<AngularVelocity> w_W_;
  std::shared_ptr<Acceleration> a_W_;
  std::shared_ptr<AccelBias> b_W_;
  bool has_alignment_ = false;
  bool has_time_offset_ = false;
};

}  // namespace mimic::backend
