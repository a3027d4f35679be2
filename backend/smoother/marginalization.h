#pragma once
// Marginalization by Schur complement (the sliding window's way of letting keyframes go
// without forgetting what they measured). The residuals R touching the leaving blocks m are
// linearized at the current values, r ≈ r̄ + J δx, giving the normal equations
//   H = Σ JᵀJ,  g = Σ Jᵀ r̄   over the blocks (m, k) that R touches,
// and m is eliminated:  H* = H_kk − H_km H_mm⁻¹ H_mk,  g* = g_k − H_km H_mm⁻¹ g_m.
// The result is the prior ½|r₀ + J* δx_k|² with J*ᵀJ* = H*, J*ᵀ r₀ = g* (from H*'s
// eigen-decomposition, directions with eigenvalues below the threshold dropped), a
// LinearPriorCost on the kept blocks, linearized at their current values.
// Residuals are taken with their robust loss applied (as the solver sees them); constant
// blocks (known features) are not variables and stay out of H. A residual that cannot be
// evaluated at the current values (a point behind the camera) is dropped with a warning.

#include <ceres/problem.h>
#include <memory>
#include <set>
#include <vector>

#include "backend/smoother/linear_prior.h"

namespace mimic::backend::smoother {

// nullptr when R touches no block outside `marginalized`. eigenvalue_floor: relative to the
// largest eigenvalue of H* (and of H_mm for its pseudo-inverse), below which a direction counts
// as unobserved.
std::unique_ptr<LinearPriorCost> Marginalize(ceres::Problem* problem,
                                             const std::vector<ceres::ResidualBlockId>& residuals,
                                             const std::set<double*>& marginalized,
                                             double eigenvalue_floor);

}  // namespace mimic::backend::smoother
