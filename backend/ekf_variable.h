#pragma once
// Typed variables of the EKF state (in the style of OpenVINS's Type): each knows its own slice
// (index, size) of the state vector x and of the covariance P. Only EkfState sets the index,
// and it keeps every index current as variables are added and removed, so nothing outside
// the state class does offset arithmetic.
//
// A variable is created by EkfState (EkfState::Add...) and handed out as a shared_ptr; the
// handle stays valid after removal (index() is then −1 and the state rejects it).

#include <Eigen/Core>
#include <cmath>

namespace mimic::backend {

class EkfState;

// The part of a variable that must stay a unit vector: (offset inside the variable, size);
// size 0 when there is none.
struct UnitNormSlice {
  int offset = 0;
  int size = 0;
};

class Variable {
 public:
  virtual ~Variable() = default;
  Variable(const Variable&) = delete;
  Variable& operator=(const Variable&) = delete;

  // First row of the variable in x and P; −1 when it is not (or no longer) in a state.
  int index() const { return index_; }
  int size() const { return size_; }
  // Short frame-explicit name for logs ("p_WI", "y_W", ...).
  virtual const char* name() const = 0;
  virtual UnitNormSlice unit_norm_slice() const { return {}; }

 protected:
  explicit Variable(int size) : size_(size) {}

 private:
  friend class EkfState;
  int size_;
  int index_ = -1;
  const EkfState* owner_ = nullptr;
};

template <int Dim>
class VectorVariable : public Variable {
 public:
  static constexpr int kSize = Dim;
  using Vector = Eigen::Matrix<double, Dim, 1>;

 protected:
  VectorVariable() : Variable(Dim) {}
};

// ---- The interface block (19 numbers, always rows 0..18; see interface_state.h) ------------

class Position final : public VectorVariable<3> {  // p^W of the interface, m
 public:
  const char* name() const override { return "p_WI"; }
};

class Orientation final : public VectorVariable<4> {  // q^WI, Hamilton, stored (w, x, y, z)
 public:
  const char* name() const override { return "q_WI"; }
  UnitNormSlice unit_norm_slice() const override { return {0, kSize}; }
};

class Velocity final : public VectorVariable<3> {  // v^W, m/s
 public:
  const char* name() const override { return "v_W"; }
};

class AngularVelocity final : public VectorVariable<3> {  // ω^W, rad/s, expressed in W
 public:
  const char* name() const override { return "w_W"; }
};

class Acceleration final : public VectorVariable<3> {  // a^W, m/s²
 public:
  const char* name() const override { return "a_W"; }
};

class AccelBias final : public VectorVariable<3> {  // b^W, m/s², accelerometer bias in W
 public:
  const char* name() const override { return "b_W"; }
};

// ---- Calibration --------------------------------------------------------------------------

// The correction δθ (rotation vector, rad) of the orientation sensor's alignment: the true
// R^WO = R(δθ) R̂^WO with R̂^WO the estimator's fixed initial alignment (docs/design.md:
// R^WO from the first vision poses). Kept in the state so that vision keeps refining it and its error
// is in P instead of biasing every orientation and acceleration measurement unseen.
class SensorAlignment final : public VectorVariable<3> {
 public:
  const char* name() const override { return "dtheta_WO"; }
};

// The camera-inertial time offset t_d (s): the camera frame stamped t_c was exposed at
// t_c + t_d on the inertial clock, the clock the state runs on (OpenVINS' and VINS-Mono's
// convention). A camera stamped on arrival has t_d < 0 (its latency). The image measurement is
// predicted at t_c + t_d (backend/exposure_pose.h); the motion model leaves t_d constant, up
// to an optional random walk (a drifting clock).
class TimeOffset final : public VectorVariable<1> {
 public:
  const char* name() const override { return "t_d"; }
};

// ---- Map features -----------------------------------------------------------------------

// A 3-D point y^W (m). Known features (the screen corners) enter with zero or tiny covariance.
class PointFeature final : public VectorVariable<3> {
 public:
  explicit PointFeature(bool known = false) : known_(known) {}
  const char* name() const override { return "y_W"; }
  bool known() const { return known_; }

 private:
  bool known_;
};

// Davison's partially initialized feature: the 3-D line y^W(λ) = r^W + λ h^W through the
// camera centre at first sight, stored as (r^W (3, m), h^W (3, unit)), while its depth λ (m)
// is still a particle distribution in the frontend.
class RayFeature final : public VectorVariable<6> {
 public:
  static constexpr int kOriginOffset = 0;
  static constexpr int kDirectionOffset = 3;

  const char* name() const override { return "ray_W"; }
  UnitNormSlice unit_norm_slice() const override { return {kDirectionOffset, 3}; }

  static Vector Make(const Eigen::Vector3d& r_W_m, const Eigen::Vector3d& h_W) {
    Vector ray;
    ray << r_W_m, h_W;
    return ray;
  }
  static Eigen::Vector3d Origin(const Vector& ray) { return ray.segment<3>(kOriginOffset); }
  static Eigen::Vector3d Direction(const Vector& ray) { return ray.segment<3>(kDirectionOffset); }
  static Eigen::Vector3d PointAtDepth(const Vector& ray, double depth_m) {
    return Origin(ray) + depth_m * Direction(ray);
  }
  // ∂y^W/∂(r, h) = [I, λ I].
  static Eigen::Matrix<double, 3, kSize> dPointAtDepth_dRay(double depth_m) {
    Eigen::Matrix<double, 3, kSize> J;
    J << Eigen::Matrix3d::Identity(), depth_m * Eigen::Matrix3d::Identity();
    return J;
  }
};

// Civera, Davison and Montiel's inverse-depth point (2008): the anchor x0^W (3, m; the camera
// centre at first sight), the direction of the first ray as azimuth θ and elevation φ (rad),
// and the inverse depth ρ (1/m) along it:
//   y^W = x0^W + m(θ, φ) / ρ,   m = (cos φ sin θ, −sin φ, cos φ cos θ)
// (W's axes: θ about y from z toward x, φ the angle below the x-z plane, as in Civera's frames).
// Unlike a point, ρ's Gaussian covers depths out to infinity (ρ → 0) with a near-linear image
// measurement, so a far or low-parallax feature is measured from its first frame without a
// depth it does not have; once linear it is converted to a point (backend/inverse_depth.h).
class InverseDepthFeature final : public VectorVariable<6> {
 public:
  static constexpr int kAnchorOffset = 0;
  static constexpr int kAzimuthOffset = 3;
  static constexpr int kElevationOffset = 4;
  static constexpr int kInverseDepthOffset = 5;

  const char* name() const override { return "idp_W"; }

  static Eigen::Vector3d Anchor(const Vector& f) { return f.segment<3>(kAnchorOffset); }
  static double InverseDepth(const Vector& f) { return f[kInverseDepthOffset]; }
  static Eigen::Vector3d Direction(double theta_rad, double phi_rad) {
    return Eigen::Vector3d(std::cos(phi_rad) * std::sin(theta_rad), -std::sin(phi_rad),
                           std::cos(phi_rad) * std::cos(theta_rad));
  }
  static Eigen::Vector3d Direction(const Vector& f) {
    return Direction(f[kAzimuthOffset], f[kElevationOffset]);
  }
  // ∂m/∂(θ, φ) (3x2).
  static Eigen::Matrix<double, 3, 2> dDirection_dAngles(const Vector& f) {
    const double theta = f[kAzimuthOffset];
    const double phi = f[kElevationOffset];
    Eigen::Matrix<double, 3, 2> J;
    J << std::cos(phi) * std::cos(theta), -std::sin(phi) * std::sin(theta),
        0.0, -std::cos(phi),
        -std::cos(phi) * std::sin(theta), -std::sin(phi) * std::cos(theta);
    return J;
  }
  // The angles of a unit (or any non-zero) direction h^W: the inverse of Direction.
  static Eigen::Vector2d Angles(const Eigen::Vector3d& h_W) {
    return Eigen::Vector2d(std::atan2(h_W.x(), h_W.z()),
                           std::atan2(-h_W.y(), std::hypot(h_W.x(), h_W.z())));
  }
  // y^W for ρ > 0.
  static Eigen::Vector3d Point(const Vector& f) { return Anchor(f) + Direction(f) / InverseDepth(f); }
  // ∂y^W/∂(x0, θ, φ, ρ) = [I, ∂m/∂(θ, φ) / ρ, −m / ρ²], for ρ > 0.
  static Eigen::Matrix<double, 3, kSize> dPoint_dFeature(const Vector& f) {
    const double rho = InverseDepth(f);
    Eigen::Matrix<double, 3, kSize> J;
    J << Eigen::Matrix3d::Identity(), dDirection_dAngles(f) / rho, -Direction(f) / (rho * rho);
    return J;
  }
};

// d(something)/d(variable): a dense block whose columns are the variable's, used to say how a
// new variable or a measurement depends on the state (all other columns are zero).
struct JacobianBlock {
  const Variable* variable = nullptr;
  Eigen::MatrixXd J;
};

}  // namespace mimic::backend
