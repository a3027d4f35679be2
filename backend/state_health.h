#pragma once
// A health check of the filter state, reported by the estimator every frame: a filter that
// diverged numerically must be noticed (and reset) rather than drive the robot.

#include <string>

#include "backend/ekf_state.h"

namespace mimic::backend {

enum class HealthStatus {
  kOk,
  kNonFiniteState,       // some element of x is NaN/inf
  kNonFiniteCovariance,  // some element of P is NaN/inf
  kNegativeVariance,     // a diagonal element of P below −tolerance (see below)
  kAsymmetricCovariance, // |P − Pᵀ| beyond the tolerance
  kQuaternionNotUnit,    // | |q_WI| − 1 | beyond the tolerance
};

struct HealthTolerances {
  // P's diagonal must be >= −this · max(diag P). Zero variances are legitimate: fixed known
  // features, and the radial direction of a renormalized quaternion (e.g. P_ww = 0 at q = 1).
  double negative_variance_relative = 1e-9;
  // max |P_ij − P_ji| <= this · max(diag P); the filter keeps P exactly symmetric.
  double asymmetry_relative = 1e-12;
  // The filter renormalizes q after every step; anything farther from unit is a bug.
  double quaternion_norm = 1e-9;
};

struct HealthReport {
  HealthStatus status = HealthStatus::kOk;
  std::string message;  // what and where, empty when ok
  bool ok() const { return status == HealthStatus::kOk; }
};

HealthReport CheckHealth(const EkfState& state, const HealthTolerances& tolerances = {});

const char* HealthStatusName(HealthStatus status);

}  // namespace mimic::backend
