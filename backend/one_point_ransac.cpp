#include "backend/one_point_ransac.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace mimic::backend {

namespace {

// dx_i restricted to one variable b: Σ_c P(b, c) J_{i,c}ᵀ g_i, with g_i = S_i⁻¹ ν_i.
Eigen::VectorXd HypothesisStep(const EkfState& state, const Variable& b, const ImagePrediction& i,
                               const Eigen::Vector2d& g_i) {
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(b.size());
  for (const JacobianBlock& c : i.H) dx += state.Covariance(b, *c.variable) * (c.J.transpose() * g_i);
  return dx;
}

// g = S⁻¹ ν; false when S is not positive definite or the result not finite.
bool SolveInnovation(const ImageMatch& match, Eigen::Vector2d* g) {
  const Eigen::Vector2d nu = match.z_px - match.prediction->uv_px;
  const Eigen::LLT<Eigen::Matrix2d> llt(match.prediction->S_px2);
  if (llt.info() != Eigen::Success || !nu.allFinite()) return false;
  *g = llt.solve(nu);
  return g->allFinite();
}

}  // namespace

double MatchMahalanobisSquared(const ImageMatch& match) {
  Eigen::Vector2d g;
  if (!SolveInnovation(match, &g)) return std::numeric_limits<double>::infinity();
  return (match.z_px - match.prediction->uv_px).dot(g);
}

std::vector<int> OnePointRansacSupport(const EkfState& state, const std::vector<ImageMatch>& matches,
                                       double inlier_threshold_px) {
  const int m = static_cast<int>(matches.size());
  std::vector<int> best;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    Eigen::Vector2d g_i;
    if (!SolveInnovation(matches[i], &g_i)) continue;
    // dx_i per variable, computed once (the pose's blocks are shared by every match).
    std::unordered_map<const Variable*, Eigen::VectorXd> dx_i;
    std::vector<int> support;
    double sse = 0.0;
    for (int j = 0; j < m; ++j) {
      const ImagePrediction& pj = *matches[j].prediction;
      Eigen::Vector2d dh = Eigen::Vector2d::Zero();
      for (const JacobianBlock& b : pj.H) {
        auto it = dx_i.find(b.variable);
        if (it == dx_i.end()) {
          it = dx_i.emplace(b.variable, HypothesisStep(state, *b.variable, *matches[i].prediction, g_i)).first;
        }
        dh += b.J * it->second;
      }
      const double residual_px = (matches[j].z_px - pj.uv_px - dh).norm();
      if (residual_px < inlier_threshold_px) {
        support.push_back(j);
        sse += residual_px * residual_px;
      }
    }
    if (support.size() > best.size() || (support.size() == best.size() && sse < best_sse)) {
      best = std::move(support);
      best_sse = sse;
    }
  }
  return best;
}

}  // namespace mimic::backend
