#pragma once
// The EKF update for a stacked measurement with block-sparse H (measurement_stack.h):
//   ν = z − h(x̂),  S = H P Hᵀ + R = L Lᵀ (Cholesky),
//   K = P Hᵀ S⁻¹,  x ← x + K ν,  P ← P − K S Kᵀ,
// computed in square-root form: W = P Hᵀ L⁻ᵀ, so K ν = W (L⁻¹ ν) and K S Kᵀ = W Wᵀ, and P is
// updated by a symmetric rank-m update of one triangle, mirrored (exactly symmetric). Then q_WI
// and ray directions are renormalized with their Jacobian (EkfState::NormalizeUnitVariables).
//
// Why not Joseph's (I − KH) P (I − KH)ᵀ + K R Kᵀ: with the sparse H it costs about three
// n²·m products instead of half of one, and its extra robustness (PSD even for a suboptimal K)
// is not needed with the optimal K and an S factorized by Cholesky. See docs/filter.md.
//
// Cost for n states and m rows over variables of total size d: P Hᵀ O(n·d·m) (O(n) per row and
// variable), S O(d·m²), Cholesky O(m³), the covariance update O(n²·m/2), the inevitable part.

#include <Eigen/Core>
#include <vector>

#include "backend/ekf_state.h"
#include "backend/ekf_status.h"
#include "backend/measurement_stack.h"

namespace mimic::backend {

struct UpdateResult {
  EkfStatus status = EkfStatus::kOk;
  Eigen::VectorXd innovation;  // ν = z − h(x̂) (empty when the input was rejected as non-finite)
  Eigen::MatrixXd S;           // H P Hᵀ + R (before the update)
  double nis = 0.0;            // normalized innovation squared νᵀ S⁻¹ ν, χ²(m) when consistent
};

// Applies the measurement. kNonFiniteInput when z, h, R or any Jacobian block is not finite;
// kNotPositiveDefinite when S has no Cholesky factor; kNonFiniteResult when the correction
// would not be finite. On any status but kOk the state and P are unchanged. An empty stack is
// a no-op with status kOk.
//
// `consider`: variables the update must not change (Schmidt's consider parameters): their
// uncertainty enters S and their cross-covariances with the rest are updated as by the optimal
// gain, but their mean and their own covariance block stay. This is the Joseph form
// (I − K H) P (I − K H)ᵀ + K R Kᵀ of the gain K = [K_x; 0], K_x = P_x Hᵀ S⁻¹, which reduces to
// P − W Wᵀ with the consider block restored (docs/filter.md, "Time offset").
UpdateResult Update(const MeasurementStack& measurement, EkfState* state,
                    const std::vector<const Variable*>& consider = {});

// S = H P Hᵀ + R for one measurement given by its Jacobian blocks (e.g. a single image
// feature: the blocks for p_WI, q_WI and the feature, 2x2), without updating. O(d²) in the
// blocks' total size d, independent of the map size.
Eigen::MatrixXd InnovationCovariance(const EkfState& state, const std::vector<JacobianBlock>& H,
                                     const Eigen::MatrixXd& R);

}  // namespace mimic::backend
