#pragma once
// Numerical Jacobians for checking the analytic ones.

#include <Eigen/Core>
#include <algorithm>
#include <limits>

namespace mimic::test {

// J(i, j) = (f(x + h e_j) - f(x - h e_j))_i / 2h: second-order accurate, so with h ~ 1e-6 the
// truncation error (~h^2) and the rounding error (~eps/h) both stay near 1e-10 relative.
template <typename Function>
Eigen::MatrixXd CentralDifferences(Function f, const Eigen::VectorXd& x0, double step) {
  const Eigen::VectorXd f0 = f(x0);
  Eigen::MatrixXd J(f0.size(), x0.size());
  for (int i = 0; i < x0.size(); ++i) {
    Eigen::VectorXd plus = x0, minus = x0;
    plus[i] += step;
    minus[i] -= step;
    J.col(i) = (f(plus) - f(minus)) / (2.0 * step);
  }
  return J;
}

// ||A - B|| / ||B|| (Frobenius), B the reference.
inline double RelativeError(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& reference) {
  return (analytic - reference).norm() /
         std::max(reference.norm(), std::numeric_limits<double>::min());
}

}  // namespace mimic::test
