#pragma once
// A stacked measurement z = h(x) + v, v ~ N(0, R), built from pieces (an orientation, an
// acceleration, several image features) that each depend on a few typed variables. Each piece
// brings its own rows of z, h(x̂), R (R is block-diagonal over the pieces) and its Jacobian as
// dense blocks per variable; every other column of H is zero. The update (ekf_update.h) works
// on these blocks only, so P Hᵀ costs O(n) per row and variable size instead of O(n²).

#include <Eigen/Core>
#include <vector>

#include "backend/ekf_variable.h"

namespace mimic::backend {

class MeasurementStack {
 public:
  // One Jacobian block placed at rows [row, row + J.rows()) of the stacked H.
  struct Term {
    int row = 0;
    JacobianBlock block;
  };

  // Appends rows: the measurement z, the prediction h(x̂) (same size), their noise covariance R
  // (square, symmetric positive definite) and ∂h/∂(variable) blocks (each J has z.size() rows
  // and the variable's size as columns). Sizes are CHECKed; finiteness is not (the update
  // rejects non-finite input with a status, so a bad sample never reaches the state).
  void Append(const Eigen::VectorXd& z, const Eigen::VectorXd& h, const Eigen::MatrixXd& R,
              std::vector<JacobianBlock> blocks);

  int rows() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  const std::vector<Term>& terms() const { return terms_; }

  Eigen::VectorXd z() const;
  Eigen::VectorXd h() const;
  Eigen::VectorXd Innovation() const { return z() - h(); }  // ν = z − h(x̂)
  Eigen::MatrixXd NoiseCovariance() const;                  // block-diagonal R (rows x rows)
  // The full H (rows x state_dim), for tests and debugging; the filter never forms it.
  Eigen::MatrixXd DenseJacobian(int state_dim) const;
  // z, h, R and every Jacobian block finite.
  bool AllFinite() const;

 private:
  struct Piece {
    int row = 0;
    Eigen::VectorXd z, h;
    Eigen::MatrixXd R;
  };
  std::vector<Piece> pieces_;
  std::vector<Term> terms_;
  int rows_ = 0;
};

}  // namespace mimic::backend
