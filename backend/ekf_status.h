#pragma once
// Outcome of an EKF step. Bad input (a non-finite measurement, a negative time step, an
// innovation covariance that is not positive definite) is reported, never applied: on any
// status other than kOk the state and its covariance are exactly as before the call.
// Programming errors (a variable that is not in the state, blocks of the wrong size) are
// CHECK failures instead, because no caller can recover from them.

namespace mimic::backend {

enum class EkfStatus {
  kOk,
  kNonFiniteInput,         // a measurement, prediction, Jacobian or noise was NaN/inf
  kInvalidTimeStep,        // dt_s negative or not finite
  kNotPositiveDefinite,    // the innovation covariance S failed its Cholesky factorization
  kNonFiniteResult,        // the correction would have made the state or P non-finite
  kProjectionFailed,       // a feature is behind the camera or outside the model's domain
};

// "ok", "non-finite input", ... for logs and reports.
const char* EkfStatusName(EkfStatus status);

}  // namespace mimic::backend
