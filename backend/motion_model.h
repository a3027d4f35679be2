#pragma once
// Armesto's inertial motion model as the paper writes it (Sec. III.A), for the interface block
// x_I = (p, q, v, ω, a, b) with noise n = (j, ᾱ, b̄') (all in W):
//   a'  = j + ᾱ × v + ω × a                        (tangential + centripetal jerk)
//   p'  = p + v Δt + Δt²/2 a + Δt³/6 a'
//   q'  = q(ω Δt + Δt²/2 ᾱ) ⊗ q                    (ω in W: composed on the left)
//   v'  = v + a Δt + Δt²/2 a'
//   ω'  = ω + ᾱ Δt
//   a'' = a + a' Δt
//   b'  = b + b̄' Δt
// The noise is held constant over the step. See docs/filter.md for the Jacobians' derivation
// and for the rate-independent scaling of the noise covariance (ProcessNoiseCovariance).

#include "backend/filter_options.h"
#include "backend/interface_state.h"

namespace mimic::backend {

// f(x_I, n, Δt) exactly as above; q' is not renormalized here (Predict does that).
InterfaceVector ArmestoPropagate(const InterfaceVector& x_I, const ProcessNoiseVector& n,
                                 double dt_s);

// F = ∂f/∂x_I (19x19) and G = ∂f/∂n (19x9), analytic, at n = 0. Either output may be null.
void ArmestoJacobians(const InterfaceVector& x_I, double dt_s, InterfaceMatrix* F,
                      InterfaceNoiseJacobian* G);

// The covariance of n for one step of dt_s > 0:
//   Q(Δt) = diag(σ_j² I, σ_α² I, σ_b'² I) · Δt₀/Δt,   Δt₀ = options.nominal_period_s,
// i.e. the paper's Q is the noise of a step of Δt₀ (its 30 Hz camera period), and the noise is
// treated as white with spectral density σ²·Δt₀, so a held-constant sample over Δt has variance
// σ²·Δt₀/Δt. The state's uncertainty then grows by the same amount over a fixed time whatever
// the step count (to first order in each noise path; docs/filter.md), and equals the paper's at
// Δt = Δt₀.
ProcessNoiseMatrix ProcessNoiseCovariance(const ProcessNoiseOptions& options, double dt_s);

}  // namespace mimic::backend
