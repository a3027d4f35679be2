#include "backend/ekf_update.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>

namespace mimic::backend {

namespace {

constexpr double kHalf = 0.5;

}  // namespace

Eigen::MatrixXd InnovationCovariance(const EkfState& state, const std::vector<JacobianBlock>& H,
                                     const Eigen::MatrixXd& R) {
  Eigen::MatrixXd S = R;
  for (const JacobianBlock& a : H) {
    for (const JacobianBlock& b : H) {
      S.noalias() += a.J * state.Covariance(*a.variable, *b.variable) * b.J.transpose();
    }
  }
  return kHalf * (S + S.transpose());
}

UpdateResult Update(const MeasurementStack& measurement, EkfState* state,
                    const std::vector<const Variable*>& consider) {
  CHECK(state != nullptr);
  UpdateResult result;
  if (measurement.empty()) return result;
  if (!measurement.AllFinite()) {
    result.status = EkfStatus::kNonFiniteInput;
    return result;
  }
  const int n = state->dim();
  const int m = measurement.rows();

  // P Hᵀ (n x m): each block J at rows [row, row + r) of H contributes P(:, var) Jᵀ to
  // columns [row, row + r).
  Eigen::MatrixXd PHt = Eigen::MatrixXd::Zero(n, m);
  for (const MeasurementStack::Term& t : measurement.terms()) {
    const JacobianBlock& b = t.block;
    PHt.middleCols(t.row, b.J.rows()).noalias() +=
        state->CovarianceColumns(*b.variable) * b.J.transpose();
  }
  // S = H (P Hᵀ) + R, again one block at a time: rows of H times the variable's rows of P Hᵀ.
  Eigen::MatrixXd S = measurement.NoiseCovariance();
  for (const MeasurementStack::Term& t : measurement.terms()) {
    const JacobianBlock& b = t.block;
    S.middleRows(t.row, b.J.rows()).noalias() +=
        b.J * PHt.middleRows(b.variable->index(), b.variable->size());
  }
  S = (kHalf * (S + S.transpose())).eval();
  result.innovation = measurement.Innovation();
  result.S = S;

  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    result.status = EkfStatus::kNotPositiveDefinite;
    return result;
  }
  // w = L⁻¹ ν (whitened innovation), W = P Hᵀ L⁻ᵀ.
  const Eigen::VectorXd w = llt.matrixL().solve(result.innovation);
  result.nis = w.squaredNorm();
  Eigen::MatrixXd W = std::move(PHt);
  llt.matrixU().solveInPlace<Eigen::OnTheRight>(W);
  Eigen::VectorXd dx = W * w;
  if (!dx.allFinite() || !W.allFinite()) {
    result.status = EkfStatus::kNonFiniteResult;
    return result;
  }
  std::vector<Eigen::MatrixXd> kept;  // W_c W_cᵀ of each consider variable, restored below
  for (const Variable* c : consider) {
    const Eigen::MatrixXd W_c = W.middleRows(c->index(), c->size());
    kept.push_back(W_c * W_c.transpose());
    dx.segment(c->index(), c->size()).setZero();
  }
  state->ApplyCorrection(dx, W);
  for (size_t i = 0; i < consider.size(); ++i) state->AddCovariance(*consider[i], kept[i]);
  return result;
}

}  // namespace mimic::backend
