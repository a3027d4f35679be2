#pragma once
// The EKF prediction with Armesto's motion model (motion_model.h):
//   x_I ← normalize_q(f(x_I, 0, Δt)),
//   P_II ← F̃ P_II F̃ᵀ + G̃ Q(Δt) G̃ᵀ,  P_IY ← F̃ P_IY,  P_YY unchanged,
// where F̃ = T F and G̃ = T G with T = I except the quaternion normalization's Jacobian
// (I − q qᵀ)/|q| on the q rows: renormalizing is part of the step function, so its Jacobian is
// part of the step's Jacobian. (q(θ) ⊗ q is already unit up to rounding; T mainly removes
// the radial part of P_qq, which has no meaning for a unit quaternion.)
// Cost O(19²·n): the map block is never multiplied.

#include "backend/ekf_state.h"
#include "backend/ekf_status.h"
#include "backend/filter_options.h"

namespace mimic::backend {

// Advances the state by dt_s >= 0 (dt_s = 0 is a no-op). kInvalidTimeStep for a negative or
// non-finite dt_s; kNonFiniteResult when the predicted state or covariance would not be
// finite. On any status but kOk the state is unchanged.
EkfStatus Predict(const ProcessNoiseOptions& noise, double dt_s, EkfState* state);

}  // namespace mimic::backend
