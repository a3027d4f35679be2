#pragma once
// An interface state and bootstrap sigmas for the EKF update tests (test_ekf_update.cpp,
// test_ekf_update_truth.cpp): near the origin, slightly rotated and moving, so that every
// block of the state and of P is non-trivial.

#include <Eigen/Core>

#include "backend/interface_state.h"
#include "core/rotation.h"

namespace mimic::backend::test_states {

inline InterfaceState SomeInterface() {
  InterfaceState x;
  x.p_WI_m = {0.05, -0.03, 0.1};
  x.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.03, -0.05, 0.02));
  x.v_W_mps = {0.1, 0.0, 0.05};
  x.w_W_radps = {0.0, 0.2, 0.0};
  x.a_W_mps2 = {0.2, 0.1, 0.0};
  return x;
}

inline InterfaceSigmas SomeSigmas() {
  InterfaceSigmas s;
  s.position_m = 0.05;
  s.orientation_rad = 0.05;
  s.velocity_mps = 0.1;
  s.angular_velocity_radps = 0.1;
  s.accel_mps2 = 1.0;
  s.bias_mps2 = 0.1;
  return s;
}

}  // namespace mimic::backend::test_states
