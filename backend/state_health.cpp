#include "backend/state_health.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mimic::backend {

namespace {

HealthReport Fail(HealthStatus status, const std::string& message) { return {status, message}; }

// The variable holding state row `row`, for messages.
std::string WhereIs(const EkfState& state, int row) {
  for (const auto& v : state.variables()) {
    if (row >= v->index() && row < v->index() + v->size()) {
      std::ostringstream s;
      s << v->name() << "[" << row - v->index() << "] (state row " << row << ")";
      return s.str();
    }
  }
  return "state row " + std::to_string(row);
}

}  // namespace

HealthReport CheckHealth(const EkfState& state, const HealthTolerances& tolerances) {
  const Eigen::VectorXd& x = state.x();
  const Eigen::MatrixXd& P = state.P();
  const int n = state.dim();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return Fail(HealthStatus::kNonFiniteState, "x " + WhereIs(state, i) + " not finite");
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(P(i, j))) {
        return Fail(HealthStatus::kNonFiniteCovariance,
                    "P(" + WhereIs(state, i) + ", " + WhereIs(state, j) + ") not finite");
      }
    }
  }
  const double max_variance = std::max(P.diagonal().maxCoeff(), 0.0);
  for (int i = 0; i < n; ++i) {
    if (P(i, i) < -tolerances.negative_variance_relative * max_variance) {
      std::ostringstream s;
      s << "variance of " << WhereIs(state, i) << " is " << P(i, i);
      return Fail(HealthStatus::kNegativeVariance, s.str());
    }
  }
  const double asymmetry = (P - P.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > tolerances.asymmetry_relative * max_variance) {
    std::ostringstream s;
    s << "P asymmetric by " << asymmetry;
    return Fail(HealthStatus::kAsymmetricCovariance, s.str());
  }
  const double q_norm = state.Value(state.q_WI()).norm();
  if (std::abs(q_norm - 1.0) > tolerances.quaternion_norm) {
    std::ostringstream s;
    s << "|q_WI| = " << q_norm;
    return Fail(HealthStatus::kQuaternionNotUnit, s.str());
  }
  return {};
}

const char* HealthStatusName(HealthStatus status) {
  switch (status) {
    case HealthStatus::kOk:
      return "ok";
    case HealthStatus::kNonFiniteState:
      return "non-finite state";
    case HealthStatus::kNonFiniteCovariance:
      return "non-finite covariance";
    case HealthStatus::kNegativeVariance:
      return "negative variance";
    case HealthStatus::kAsymmetricCovariance:
      return "asymmetric covariance";
    case HealthStatus::kQuaternionNotUnit:
      return "quaternion not unit";
  }
  return "unknown";
}

}  // namespace mimic::backend
