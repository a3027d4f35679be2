#include "backend/ekf_status.h"

namespace mimic::backend {

const char* EkfStatusName(EkfStatus status) {
  switch (status) {
    case EkfStatus::kOk:
      return "ok";
    case EkfStatus::kNonFiniteInput:
      return "non-finite input";
    case EkfStatus::kInvalidTimeStep:
      return "invalid time step";
    case EkfStatus::kNotPositiveDefinite:
      return "innovation covariance not positive definite";
    case EkfStatus::kNonFiniteResult:
      return "non-finite result";
    case EkfStatus::kProjectionFailed:
      return "projection failed";
  }
  return "unknown";
}

}  // namespace mimic::backend
