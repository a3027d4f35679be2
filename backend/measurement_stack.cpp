#include "backend/measurement_stack.h"

#include <glog/logging.h>

namespace mimic::backend {

void MeasurementStack::Append(const Eigen::VectorXd& z, const Eigen::VectorXd& h,
                              const Eigen::MatrixXd& R, std::vector<JacobianBlock> blocks) {
  const int m = static_cast<int>(z.size());
  CHECK_GT(m, 0);
  CHECK_EQ(h.size(), m);
  CHECK(R.rows() == m && R.cols() == m) << "R must be " << m << "x" << m;
  for (JacobianBlock& b : blocks) {
    CHECK(b.variable != nullptr);
    CHECK(b.J.rows() == m && b.J.cols() == b.variable->size())
        << "Jacobian w.r.t. " << b.variable->name() << " is " << b.J.rows() << "x" << b.J.cols()
        << ", expected " << m << "x" << b.variable->size();
    terms_.push_back({rows_, std::move(b)});
  }
  pieces_.push_back({rows_, z, h, R});
  rows_ += m;
}

Eigen::VectorXd MeasurementStack::z() const {
  Eigen::VectorXd out(rows_);
  for (const Piece& p : pieces_) out.segment(p.row, p.z.size()) = p.z;
  return out;
}

Eigen::VectorXd MeasurementStack::h() const {
  Eigen::VectorXd out(rows_);
  for (const Piece& p : pieces_) out.segment(p.row, p.h.size()) = p.h;
  return out;
}

Eigen::MatrixXd MeasurementStack::NoiseCovariance() const {
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(rows_, rows_);
  for (const Piece& p : pieces_) R.block(p.row, p.row, p.R.rows(), p.R.cols()) = p.R;
  return R;
}

Eigen::MatrixXd MeasurementStack::DenseJacobian(int state_dim) const {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(rows_, state_dim);
  for (const Term& t : terms_) {
    CHECK_GE(t.block.variable->index(), 0) << t.block.variable->name() << " is not in a state";
    H.block(t.row, t.block.variable->index(), t.block.J.rows(), t.block.J.cols()) += t.block.J;
  }
  return H;
}

bool MeasurementStack::AllFinite() const {
  for (const Piece& p : pieces_) {
    if (!p.z.allFinite() || !p.h.allFinite() || !p.R.allFinite()) return false;
  }
  for (const Term& t : terms_) {
    if (!t.block.J.allFinite()) return false;
  }
  return true;
}

}  // namespace mimic::backend
