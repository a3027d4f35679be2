#include "backend/ekf_state.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "core/rotation.h"

namespace mimic::backend {

namespace {

using L = InterfaceLayout;

constexpr double kHalf = 0.5;

// A ← (A + Aᵀ)/2 for a square block: removes the rounding asymmetry of a product J P Jᵀ.
template <typename Derived>
void Symmetrize(Eigen::MatrixBase<Derived>& A) {
  A = (kHalf * (A + A.transpose())).eval();
}

// Copies the strict lower triangle onto the upper one, making P exactly symmetric.
void MirrorLowerToUpper(Eigen::MatrixXd* P) {
  const int n = static_cast<int>(P->rows());
  for (int j = 1; j < n; ++j) {
    for (int i = 0; i < j; ++i) (*P)(i, j) = (*P)(j, i);
  }
}

// d(v/|v|)/dv for a unit-norm slice of any size; the quaternion case is core's.
Eigen::MatrixXd UnitNormJacobian(const Eigen::VectorXd& v) {
  if (v.size() == Orientation::kSize) return core::NormalizationJacobian(v);
  const double norm = v.norm();
  CHECK_GT(norm, 0.0) << "cannot normalize a zero direction";
  const Eigen::VectorXd u = v / norm;
  return (Eigen::MatrixXd::Identity(v.size(), v.size()) - u * u.transpose()) / norm;
}

}  // namespace

EkfState::EkfState(const InterfaceState& x_I, const InterfaceMatrix& P_II)
    : x_(x_I.ToVector()), P_(P_II) {
  CHECK(x_.allFinite()) << "non-finite initial interface state";
  CHECK(P_.allFinite()) << "non-finite initial interface covariance";
  p_WI_ = std::make_shared<Position>();
  q_WI_ = std::make_shared<Orientation>();
  v_W_ = std::make_shared<Velocity>();
  w_W_ = std::make_shared<AngularVelocity>();
  a_W_ = std::make_shared<Acceleration>();
  b_W_ = std::make_shared<AccelBias>();
  variables_ = {p_WI_, q_WI_, v_W_, w_W_, a_W_, b_W_};
  int index = 0;
  for (const auto& v : variables_) {
    v->index_ = index;
    v->owner_ = this;
    index += v->size();
  }
  // The interface layout is fixed (interface_state.h); the variables must match it.
  CHECK_EQ(p_WI_->index(), L::kPosition);
  CHECK_EQ(q_WI_->index(), L::kOrientation);
  CHECK_EQ(v_W_->index(), L::kVelocity);
  CHECK_EQ(w_W_->index(), L::kAngularVelocity);
  CHECK_EQ(a_W_->index(), L::kAcceleration);
  CHECK_EQ(b_W_->index(), L::kAccelBias);
  CHECK_EQ(index, L::kSize);
  Symmetrize(P_);
  // The initial q need not be exactly unit (e.g. from a config); start on the sphere.
  NormalizeUnitVariables();
}

void EkfState::CheckContains(const Variable& v) const {
  CHECK(Contains(v)) << "variable " << v.name() << " is not in this state";
}

Eigen::Block<const Eigen::MatrixXd> EkfState::Covariance(const Variable& a, const Variable& b) const {
  CheckContains(a);
  CheckContains(b);
  return P_.block(a.index(), b.index(), a.size(), b.size());
}

Eigen::MatrixXd::ConstColsBlockXpr EkfState::CovarianceColumns(const Variable& v) const {
  CheckContains(v);
  return P_.middleCols(v.index(), v.size());
}

Eigen::MatrixXd EkfState::JointCovariance(const std::vector<const Variable*>& vars) const {
  int total = 0;
  for (const Variable* v : vars) total += v->size();
  Eigen::MatrixXd C(total, total);
  int row = 0;
  for (const Variable* a : vars) {
    int col = 0;
    for (const Variable* b : vars) {
      C.block(row, col, a->size(), b->size()) = Covariance(*a, *b);
      col += b->size();
    }
    row += a->size();
  }
  return C;
}

void EkfState::Insert(const std::shared_ptr<Variable>& var, const Eigen::VectorXd& value,
                      const std::vector<JacobianBlock>& blocks, const Eigen::MatrixXd& N) {
  const int k = var->size();
  const int n = dim();
  CHECK_EQ(value.size(), k);
  CHECK(N.rows() == k && N.cols() == k) << "noise of a new " << var->name() << " must be " << k
                                        << "x" << k;
  CHECK(value.allFinite()) << "non-finite value for a new " << var->name();
  CHECK(N.allFinite()) << "non-finite noise for a new " << var->name();
  for (const JacobianBlock& b : blocks) {
    CHECK(b.variable != nullptr);
    CheckContains(*b.variable);
    CHECK(b.J.rows() == k && b.J.cols() == b.variable->size())
        << "Jacobian of a new " << var->name() << " w.r.t. " << b.variable->name() << " is "
        << b.J.rows() << "x" << b.J.cols();
    CHECK(b.J.allFinite()) << "non-finite Jacobian for a new " << var->name();
  }

  // Cross-covariance J P (k x n) from the rows of the variables J depends on, then the new
  // block J P Jᵀ + N from its columns: O(n·k·Σsizes), never the full J.
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(k, n);
  for (const JacobianBlock& b : blocks) {
    cross.noalias() += b.J * P_.middleRows(b.variable->index(), b.variable->size());
  }
  Eigen::MatrixXd P_new = N;
  for (const JacobianBlock& b : blocks) {
    P_new.noalias() += cross.middleCols(b.variable->index(), b.variable->size()) * b.J.transpose();
  }
  Symmetrize(P_new);

  x_.conservativeResize(n + k);
  x_.tail(k) = value;
  P_.conservativeResize(n + k, n + k);
  P_.bottomLeftCorner(k, n) = cross;
  P_.topRightCorner(n, k) = cross.transpose();
  P_.bottomRightCorner(k, k) = P_new;

  var->index_ = n;
  var->owner_ = this;
  variables_.push_back(var);
}

std::shared_ptr<PointFeature> EkfState::AddPointFeature(const Eigen::Vector3d& y_W_m,
                                                        const std::vector<JacobianBlock>& blocks,
                                                        const Eigen::Matrix3d& N) {
  auto point = std::make_shared<PointFeature>(/*known=*/false);
  Insert(point, y_W_m, blocks, N);
  return point;
}

std::shared_ptr<PointFeature> EkfState::AddKnownPoint(const Eigen::Vector3d& y_W_m, double sigma_m) {
  CHECK(std::isfinite(sigma_m) && sigma_m >= 0.0) << "bad known-feature sigma " << sigma_m;
  auto point = std::make_shared<PointFeature>(/*known=*/true);
  Insert(point, y_W_m, {}, sigma_m * sigma_m * Eigen::Matrix3d::Identity());
  return point;
}

std::shared_ptr<SensorAlignment> EkfState::AddSensorAlignment(const Eigen::Vector3d& dtheta_WO_rad,
                                                              const Eigen::Matrix3d& P_dtheta_rad2) {
  CHECK(!has_alignment_) << "the state already has a sensor alignment";
  auto alignment = std::make_shared<SensorAlignment>();
  Insert(alignment, dtheta_WO_rad, {}, P_dtheta_rad2);
  has_alignment_ = true;
  return alignment;
}

std::shared_ptr<TimeOffset> EkfState::AddTimeOffset(double t_d_s, double variance_s2) {
  CHECK(!has_time_offset_) << "the state already has a time offset";
  CHECK(std::isfinite(variance_s2) && variance_s2 >= 0.0) << "bad time-offset variance " << variance_s2;
  auto offset = std::make_shared<TimeOffset>();
  Insert(offset, Eigen::Matrix<double, 1, 1>(t_d_s), {}, Eigen::Matrix<double, 1, 1>(variance_s2));
  has_time_offset_ = true;
  return offset;
}

std::shared_ptr<RayFeature> EkfState::AddRayFeature(const RayFeature::Vector& ray_W,
                                                    const std::vector<JacobianBlock>& blocks,
                                                    const Eigen::Matrix<double, 6, 6>& N) {
  auto ray = std::make_shared<RayFeature>();
  Insert(ray, ray_W, blocks, N);
  // Davison's line has a unit direction; a caller's slightly non-unit h is projected here.
  NormalizeVariable(*ray);
  return ray;
}

void EkfState::Remove(const Variable& feature) {
  CheckContains(feature);
  const auto it = std::find_if(variables_.begin(), variables_.end(),
                               [&](const std::shared_ptr<Variable>& v) { return v.get() == &feature; });
  CHECK(it != variables_.end());
  CHECK_GE(it - variables_.begin(), kNumInterfaceVariables) << "the interface variables stay";
  if (dynamic_cast<const SensorAlignment*>(&feature) != nullptr) has_alignment_ = false;
  if (dynamic_cast<const TimeOffset*>(&feature) != nullptr) has_time_offset_ = false;

  const int i = feature.index();
  const int k = feature.size();
  const int n = dim();
  const int tail = n - i - k;
  // Copy the four blocks that remain (a marginalization keeps the rest of P as it is).
  Eigen::MatrixXd P_kept(n - k, n - k);
  P_kept.topLeftCorner(i, i) = P_.topLeftCorner(i, i);
  P_kept.topRightCorner(i, tail) = P_.topRightCorner(i, tail);
  P_kept.bottomLeftCorner(tail, i) = P_.bottomLeftCorner(tail, i);
  P_kept.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
  P_ = std::move(P_kept);
  Eigen::VectorXd x_kept(n - k);
  x_kept.head(i) = x_.head(i);
  x_kept.tail(tail) = x_.tail(tail);
  x_ = std::move(x_kept);

  Variable& removed = **it;
  removed.index_ = -1;
  removed.owner_ = nullptr;
  for (auto behind = variables_.erase(it); behind != variables_.end(); ++behind) {
    (*behind)->index_ -= k;
  }
}

std::shared_ptr<InverseDepthFeature> EkfState::AddInverseDepthFeature(
    const InverseDepthFeature::Vector& f_W, const std::vector<JacobianBlock>& blocks,
    const Eigen::Matrix<double, 6, 6>& N) {
  auto feature = std::make_shared<InverseDepthFeature>();
  Insert(feature, f_W, blocks, N);
  return feature;
}

std::shared_ptr<PointFeature> EkfState::ReplaceInverseDepthByPoint(const InverseDepthFeature& feature) {
  CheckContains(feature);
  const InverseDepthFeature::Vector f = Value(feature);
  CHECK(InverseDepthFeature::InverseDepth(f) > 0.0)
      << "inverse depth " << InverseDepthFeature::InverseDepth(f) << " is not a point";
  auto point = AddPointFeature(InverseDepthFeature::Point(f),
                               {{&feature, InverseDepthFeature::dPoint_dFeature(f)}},
                               Eigen::Matrix3d::Zero());
  Remove(feature);
  return point;
}

std::shared_ptr<PointFeature> EkfState::ReplaceRayByPoint(const RayFeature& ray, double depth_m,
                                                          double sigma_depth_m) {
  CheckContains(ray);
  CHECK(std::isfinite(depth_m) && depth_m > 0.0) << "bad depth " << depth_m;
  CHECK(std::isfinite(sigma_depth_m) && sigma_depth_m >= 0.0) << "bad depth sigma " << sigma_depth_m;
  const RayFeature::Vector r = Value(ray);
  const Eigen::Vector3d h_W = RayFeature::Direction(r);
  const Eigen::Matrix3d N = sigma_depth_m * sigma_depth_m * h_W * h_W.transpose();
  auto point = AddPointFeature(RayFeature::PointAtDepth(r, depth_m),
                               {{&ray, RayFeature::dPointAtDepth_dRay(depth_m)}}, N);
  Remove(ray);
  return point;
}

void EkfState::PropagateInterface(const InterfaceVector& x_I_new, const InterfaceMatrix& F,
                                  const InterfaceMatrix& Q_II) {
  constexpr int kI = L::kSize;
  const int num_map = dim() - kI;
  x_.head<kI>() = x_I_new;
  // P = [P_II P_IY; P_YI P_YY] → [F P_II Fᵀ + Q, F P_IY; (F P_IY)ᵀ, P_YY].
  InterfaceMatrix P_II = F * P_.topLeftCorner<kI, kI>() * F.transpose() + Q_II;
  Symmetrize(P_II);
  P_.topLeftCorner<kI, kI>() = P_II;
  if (num_map > 0) {
    // Eigen evaluates a product into a temporary before assigning it, so reading and writing
    // the same block is safe here.
    P_.topRightCorner(kI, num_map) = F * P_.topRightCorner(kI, num_map);
    P_.bottomLeftCorner(num_map, kI) = P_.topRightCorner(kI, num_map).transpose();
  }
}

void EkfState::ApplyCorrection(const Eigen::VectorXd& dx, const Eigen::MatrixXd& W) {
  CHECK_EQ(dx.size(), dim());
  CHECK_EQ(W.rows(), dim());
  x_ += dx;
  // One triangle of P − W Wᵀ (a SYRK, half the flops of the full product), then mirrored.
  P_.selfadjointView<Eigen::Lower>().rankUpdate(W, -1.0);
  MirrorLowerToUpper(&P_);
  NormalizeUnitVariables();
}

void EkfState::TransformSlice(int index, const Eigen::MatrixXd& M) {
  const int s = static_cast<int>(M.rows());
  // C = P(:, s) Mᵀ gives every row of the new columns except the slice's own rows, which are
  // M P_ss Mᵀ. Then the columns are written and the rows mirrored from them.
  Eigen::MatrixXd C = P_.middleCols(index, s) * M.transpose();
  Eigen::MatrixXd C_ss = M * C.middleRows(index, s);
  Symmetrize(C_ss);
  C.middleRows(index, s) = C_ss;
  P_.middleCols(index, s) = C;
  P_.middleRows(index, s) = C.transpose();
}

void EkfState::NormalizeVariable(const Variable& v) {
  const UnitNormSlice slice = v.unit_norm_slice();
  if (slice.size == 0) return;
  const int index = v.index() + slice.offset;
  const Eigen::VectorXd value = x_.segment(index, slice.size);
  const Eigen::MatrixXd J = UnitNormJacobian(value);
  x_.segment(index, slice.size) = value / value.norm();
  TransformSlice(index, J);
}

void EkfState::NormalizeUnitVariables() {
  for (const auto& v : variables_) NormalizeVariable(*v);
}

void EkfState::AddPointFeatureNoise(double variance_m2) {
  CHECK(std::isfinite(variance_m2) && variance_m2 >= 0.0);
  if (variance_m2 == 0.0) return;
  for (const auto& v : variables_) {
    const auto* point = dynamic_cast<const PointFeature*>(v.get());
    if (point == nullptr || point->known()) continue;
    P_.block<3, 3>(v->index(), v->index()).diagonal().array() += variance_m2;
  }
}

void EkfState::AddCovariance(const Variable& v, const Eigen::MatrixXd& Q) {
  CheckContains(v);
  CHECK(Q.rows() == v.size() && Q.cols() == v.size() && Q.allFinite()) << "bad covariance for " << v.name();
  P_.block(v.index(), v.index(), v.size(), v.size()) += 0.5 * (Q + Q.transpose());
}

}  // namespace mimic::backend
