#pragma once
// The frame's image matches checked one by one and together before they enter the update
// (issue 17; Civera, Grasa, Davison and Montiel, "1-Point RANSAC for EKF Filtering", JFR 2010).
//
// 1. Individual gate: a match whose innovation ν = z − h has νᵀ S⁻¹ ν above the bound
//    (OutlierOptions::chi2_gate) is rejected. The search's ellipse already bounds a match, so
//    this matters for the rescue below and for any wider search.
// 2. Joint test: every match i is a hypothesis (the frame holds at most
//    selection.max_measured_per_frame of them, so trying all costs less than the update and
//    needs no random draws). Its state is the EKF update with that match alone,
//      dx_i = P H_iᵀ S_i⁻¹ ν_i,
//    and every match j is re-predicted at it to first order, ν_j(i) = ν_j − H_j dx_i. The
//    matches within ransac_inlier_threshold_px of their re-prediction support i; the largest
//    support (ties: the smaller sum of squared residuals) is the set of low-innovation inliers.
//    A wrong match far from the truth supports only itself and is supported by none.
// 3. Rescue (done by the estimator): after the update with the low-innovation inliers the
//    other matches are predicted again from the updated state and P; those inside the
//    individual gate of their new S are the high-innovation inliers and update too; the rest
//    are rejected.
//
// Only the blocks of H touch P: H_j P H_iᵀ costs O(d_i·d_j) for blocks of sizes d, so the test
// is O(m² d²) for m matches, independent of the map's size.

#include <Eigen/Core>
#include <vector>

#include "backend/ekf_state.h"
#include "backend/image_measurement.h"

namespace mimic::backend {

struct ImageMatch {
  const ImagePrediction* prediction = nullptr;  // h, H and S in the state before the update
  Eigen::Vector2d z_px = Eigen::Vector2d::Zero();
};

// νᵀ S⁻¹ ν of the match; +inf when S is not positive definite or the input not finite.
double MatchMahalanobisSquared(const ImageMatch& match);

// The indices (ascending) of the largest support set, as in step 2; empty for no match.
std::vector<int> OnePointRansacSupport(const EkfState& state, const std::vector<ImageMatch>& matches,
                                       double inlier_threshold_px);

}  // namespace mimic::backend
