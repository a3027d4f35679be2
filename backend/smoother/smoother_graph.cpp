#include "backend/smoother/smoother_graph.h"

#include <algorithm>
#include <Eigen/Cholesky>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <cmath>
#include <glog/logging.h>
#include <set>
#include <utility>

#include "backend/smoother/marginalization.h"
#include "backend/smoother/residuals.h"
#include "core/rotation.h"

namespace mimic::backend::smoother {

struct SmootherGraph::KeyframeNode {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  double p[3];
  double q[4];  // wxyz
  double v[3];
  double b[3];
  bool has_velocity = false;  // v and b exist only with the accelerometer
  std::vector<double*> Blocks() {
    std::vector<double*> out{p, q};
    if (has_velocity) {
      out.push_back(v);
      out.push_back(b);
    }
    return out;
  }
};

struct SmootherGraph::PointNode {
  int id = 0;
  double p[3];
  bool known = false;
  bool in_problem = false;
  bool removed = false;  // taken out by RemovePoint: never enters again
  // The filter's covariance of the point when it was first seen in the window (the prior).
  Eigen::Matrix3d P_entry_m2 = Eigen::Matrix3d::Zero();
  ceres::ResidualBlockId prior_id = nullptr;
  // Observations waiting for the point to enter the problem.
  std::vector<std::pair<KeyframeNode*, Eigen::Vector2d>> pending;
};

namespace {

void Store(const Eigen::Vector3d& x, double* out) { Eigen::Map<Eigen::Vector3d>{out} = x; }

}  // namespace

SmootherGraph::SmootherGraph(const SmootherOptions& options, const core::CameraModel& camera)
    : options_(options),
      camera_(camera),
      // δθ = (0, ψ, 0): components 0 and 2 held (SmootherOptions::alignment_yaw_only).
      yaw_only_manifold_(3, {0, 2}),
      problem_([] {
        ceres::Problem::Options o;
        o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
        o.enable_fast_removal = true;  // keyframes and points leave the window all the time
        return o;
      }()) {}

SmootherGraph::~SmootherGraph() = default;

void SmootherGraph::AddResidual(ResidualKind kind, ceres::CostFunction* cost,
                                ceres::LossFunction* loss, const std::vector<double*>& blocks) {
  const ceres::ResidualBlockId id = problem_.AddResidualBlock(cost, loss, blocks);
  kinds_[id] = kind;
  if (kind == ResidualKind::kPrior) prior_id_ = id;
}

void SmootherGraph::SetPrior(std::unique_ptr<LinearPriorCost> prior) {
  if (prior_id_ != nullptr) {
    kinds_.erase(prior_id_);
    problem_.RemoveResidualBlock(prior_id_);
  }
  prior_id_ = nullptr;
  if (prior == nullptr) return;
  const std::vector<double*> blocks = prior->parameter_blocks();
  AddResidual(ResidualKind::kPrior, prior.release(), nullptr, blocks);
}

void SmootherGraph::AddStartPrior(const KeyframeInput& input, KeyframeNode* node) {
  const StartPriorOptions& s = options_.start_prior;
  std::vector<PriorBlock> blocks;
  std::vector<Eigen::MatrixXd> covariances;
  auto add = [&](double* parameters, bool rotation, int size, const Eigen::MatrixXd& covariance) {
    PriorBlock b;
    b.parameters = parameters;
    b.rotation = rotation;
    b.linearization_point = Eigen::Map<const Eigen::VectorXd>(parameters, size);
    blocks.push_back(std::move(b));
    covariances.push_back(covariance);
  };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  add(node->p, false, 3, input.filter.P_p_W_m2 + s.min_sigma_position_m * s.min_sigma_position_m * I);
  add(node->q, true, 4,
      input.filter.P_theta_W_rad2 + s.min_sigma_orientation_rad * s.min_sigma_orientation_rad * I);
  if (node->has_velocity) {
    add(node->v, false, 3, s.sigma_velocity_mps * s.sigma_velocity_mps * I);
    add(node->b, false, 3, s.sigma_bias_mps2 * s.sigma_bias_mps2 * I);
  }
  // A zero sigma holds R^WO constant (AddKeyframe): then it needs no prior.
  if (alignment_in_problem_ && s.sigma_alignment_rad > 0.0) {
    add(alignment_rad_, false, 3, s.sigma_alignment_rad * s.sigma_alignment_rad * I);
  }
  // The calibration's focal length as a prior: s = 1 ± σ_s (a zero σ_s holds s at 1).
  if (s.sigma_focal_scale > 0.0) {
    const double variance = s.sigma_focal_scale * s.sigma_focal_scale;
    add(&focal_scale_, false, 1, Eigen::MatrixXd::Constant(1, 1, variance));
  }
  int dim = 0;
  for (const auto& c : covariances) dim += static_cast<int>(c.rows());
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(dim, dim);
  int offset = 0;
  for (const auto& c : covariances) {
    covariance.block(offset, offset, c.rows(), c.cols()) = c;
    offset += static_cast<int>(c.rows());
  }
  SetPrior(std::unique_ptr<LinearPriorCost>(
      LinearPriorCost::FromCovariance(std::move(blocks), covariance)));
}

void SmootherGraph::AddKeyframe(const KeyframeInput& input) {
  KeyframeNode* previous = keyframes_.empty() ? nullptr : keyframes_.back().get();
  CHECK(previous == nullptr || input.t_ns > previous->t_ns) << "keyframes out of time order";
  auto owned = std::make_unique<KeyframeNode>();
  KeyframeNode* node = owned.get();
  node->frame = input.frame;
  node->t_ns = input.t_ns;
  Store(input.filter.p_WI_m, node->p);
  Eigen::Map<Eigen::Vector4d>{node->q} = core::QuatToWxyz(input.filter.q_WI.normalized());
  Store(input.filter.v_W_mps, node->v);
  Store(input.filter.b_W_mps2, node->b);
  node->has_velocity = options_.noise.use_accelerometer;
  keyframes_.push_back(std::move(owned));

  problem_.AddParameterBlock(node->p, 3);
  problem_.AddParameterBlock(node->q, 4, &rotation_manifold_);
  if (node->has_velocity) {
    problem_.AddParameterBlock(node->v, 3);
    problem_.AddParameterBlock(node->b, 3);
  }
  const bool needs_alignment = options_.noise.use_orientation || options_.noise.use_accelerometer;
  if (!alignment_in_problem_ && needs_alignment) {
    problem_.AddParameterBlock(alignment_rad_, 3);
    // δθ = (0, ψ, 0): a yaw correction only (SmootherOptions::alignment_yaw_only).
    if (options_.alignment_yaw_only) {
      problem_.SetManifold(alignment_rad_, &yaw_only_manifold_);
    }
    alignment_in_problem_ = true;
    // Without a start sigma the filter holds R^WO fixed; so does the smoother.
    if (!(options_.start_prior.sigma_alignment_rad > 0.0)) {
      problem_.SetParameterBlockConstant(alignment_rad_);
    }
  }
  if (previous == nullptr) {
    problem_.AddParameterBlock(&focal_scale_, 1);
    const bool hold_focal_scale = !(options_.start_prior.sigma_focal_scale > 0.0);
    if (hold_focal_scale) problem_.SetParameterBlockConstant(&focal_scale_);
    AddStartPrior(input, node);
  }

  if (options_.noise.use_orientation && input.z_q_WI) {
    AddResidual(ResidualKind::kOrientation,
                MakeOrientationCost(*input.z_q_WI, options_.noise.orientation_covariance_W_rad2).release(),
                nullptr, {node->q, alignment_rad_});
  }
  if (options_.noise.use_accelerometer && previous != nullptr && !input.accel.empty()) {
    const PreintegratedAccel preintegrated = PreintegrateAccel(
        input.accel, previous->t_ns, node->t_ns, options_.noise.sigma_accel_mps2);
    AddResidual(ResidualKind::kAccel,
                MakeAccelerationCost(preintegrated, options_.noise.gravity_mps2,
                                     options_.noise.sigma_bias_rate_mps3)
                    .release(),
                nullptr,
                {previous->p, previous->v, previous->b, node->p, node->v, node->b, alignment_rad_});
  }
  if (options_.noise.use_gyroscope && previous != nullptr && !input.gyro.empty()) {
    AddResidual(ResidualKind::kGyro,
                MakeGyroCost(PreintegrateGyro(input.gyro, previous->t_ns, node->t_ns,
                                              options_.noise.sigma_gyro_radps))
                    .release(),
                nullptr, {previous->q, node->q});
  }
  AddPoints(input);
  for (const FeatureObservation& o : input.observations) AddObservation(node, o);
}

void SmootherGraph::AddPoints(const KeyframeInput& input) {
  for (const PointEstimate& estimate : input.points) {
    if (points_.count(estimate.id)) continue;
    auto point = std::make_unique<PointNode>();
    point->id = estimate.id;
    point->known = estimate.known;
    point->P_entry_m2 = estimate.P_p_W_m2;
    Store(estimate.p_W_m, point->p);
    if (point->known) {
      problem_.AddParameterBlock(point->p, 3);
      problem_.SetParameterBlockConstant(point->p);
      point->in_problem = true;
    }
    points_[estimate.id] = std::move(point);
  }
}

bool SmootherGraph::AddReprojection(KeyframeNode* node, PointNode* point,
                                    const Eigen::Vector2d& uv_px) {
  auto cost = std::make_unique<ReprojectionCost>(camera_, uv_px, options_.noise.sigma_pixel_px);
  const double* parameters[] = {node->p, node->q, point->p, &focal_scale_};
  double residual[2];
  if (!cost->Evaluate(parameters, residual, nullptr)) {
    VLOG(1) << "smoother: feature " << point->id << " behind keyframe " << node->frame
            << "; observation skipped";
    return false;
  }
  AddResidual(ResidualKind::kReprojection, cost.release(),
              new ceres::HuberLoss(options_.noise.huber_sigma),
              {node->p, node->q, point->p, &focal_scale_});
  return true;
}

void SmootherGraph::AddObservation(KeyframeNode* node, const FeatureObservation& observation) {
  const auto it = points_.find(observation.feature_id);
  if (it == points_.end()) return;  // not a point of the filter's map (a ray)
  PointNode* point = it->second.get();
  if (point->removed) return;
  if (point->in_problem) {
    AddReprojection(node, point, observation.uv_px);
    return;
  }
  point->pending.emplace_back(node, observation.uv_px);
  if (static_cast<int>(point->pending.size()) < options_.min_observations) return;
  problem_.AddParameterBlock(point->p, 3);
  point->in_problem = true;
  int added = 0;
  for (const auto& [kf, uv] : point->pending) added += AddReprojection(kf, point, uv) ? 1 : 0;
  point->pending.clear();
  // Every observation may have been behind a camera: then the point stays out.
  if (added == 0) {
    problem_.RemoveParameterBlock(point->p);
    point->in_problem = false;
    return;
  }
  AddPointPrior(point);
}

void SmootherGraph::AddPointPrior(PointNode* point) {
  // What the filter knew of the point from the frames before the window: without it a point
  // seen with little parallax (a turn on the spot) is free along its ray and runs off to
  // infinity. The filter's covariance also holds this window's first view, counted twice;
  // that one view is small beside the earlier ones.
  const Eigen::LLT<Eigen::Matrix3d> llt(point->P_entry_m2);
  if (llt.info() != Eigen::Success) return;  // no usable covariance: no prior
  PriorBlock block;
  block.parameters = point->p;
  block.linearization_point = Eigen::Map<const Eigen::Vector3d>(point->p);
  const ceres::ResidualBlockId id = problem_.AddResidualBlock(
      LinearPriorCost::FromCovariance({block}, point->P_entry_m2), nullptr, point->p);
  kinds_[id] = ResidualKind::kPointPrior;
  point->prior_id = id;
}

ceres::Solver::Summary SmootherGraph::Solve(const SolverOptions& solver,
                                            ceres::IterationCallback* progress) {
  ceres::Solver::Options o;
  o.linear_solver_type = solver.sparse ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
  o.max_num_iterations = solver.max_iterations;
  o.max_solver_time_in_seconds = solver.max_solve_time_s;
  o.num_threads = solver.num_threads;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  if (progress != nullptr) o.callbacks.push_back(progress);
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem_, &summary);
  // The manifold keeps q unit up to rounding; renormalize so no drift accumulates.
  for (auto& kf : keyframes_) {
    Eigen::Map<Eigen::Vector4d> q(kf->q);
    q.normalize();
  }
  return summary;
}

void SmootherGraph::MarginalizeOldest() {
  CHECK_GE(keyframes_.size(), 2u);
  KeyframeNode* oldest = keyframes_.front().get();
  std::set<double*> marginalized;
  std::set<ceres::ResidualBlockId> touching;
  for (double* block : oldest->Blocks()) {
    marginalized.insert(block);
    std::vector<ceres::ResidualBlockId> ids;
    problem_.GetResidualBlocksForParameterBlock(block, &ids);
    touching.insert(ids.begin(), ids.end());
  }
  if (prior_id_ != nullptr) touching.insert(prior_id_);
  // Points nothing outside these residuals constrains leave with the keyframe.
  std::vector<int> leaving_points;
  for (auto& [id, point] : points_) {
    if (point->known || !point->in_problem) continue;
    std::vector<ceres::ResidualBlockId> ids;
    problem_.GetResidualBlocksForParameterBlock(point->p, &ids);
    const bool only_here = std::all_of(ids.begin(), ids.end(), [&](ceres::ResidualBlockId r) {
      return touching.count(r) > 0 || r == point->prior_id;
    });
    if (only_here) {
      marginalized.insert(point->p);
      leaving_points.push_back(id);
      if (point->prior_id != nullptr) touching.insert(point->prior_id);
    }
  }
  const std::vector<ceres::ResidualBlockId> residuals(touching.begin(), touching.end());
  std::unique_ptr<LinearPriorCost> prior = Marginalize(
      &problem_, residuals, marginalized, options_.marginalization_eigenvalue_floor);

  for (ceres::ResidualBlockId id : residuals) {
    kinds_.erase(id);
    problem_.RemoveResidualBlock(id);
  }
  prior_id_ = nullptr;
  for (double* block : marginalized) problem_.RemoveParameterBlock(block);
  for (int id : leaving_points) points_.erase(id);
  for (auto& [id, point] : points_) {
    auto& p = point->pending;
    p.erase(std::remove_if(p.begin(), p.end(), [&](const auto& o) { return o.first == oldest; }),
            p.end());
  }
  keyframes_.pop_front();
  SetPrior(std::move(prior));
}

KeyframeEstimate SmootherGraph::Keyframe(int index) const {
  const KeyframeNode& n = *keyframes_.at(index);
  KeyframeEstimate e;
  e.frame = n.frame;
  e.t_ns = n.t_ns;
  e.p_WI_m = Eigen::Map<const Eigen::Vector3d>(n.p);
  e.q_WI = core::QuatFromWxyz(Eigen::Map<const Eigen::Vector4d>(n.q)).normalized();
  e.v_W_mps = Eigen::Map<const Eigen::Vector3d>(n.v);
  e.b_W_mps2 = Eigen::Map<const Eigen::Vector3d>(n.b);
  return e;
}

std::vector<KeyframeEstimate> SmootherGraph::Keyframes() const {
  std::vector<KeyframeEstimate> out;
  for (int i = 0; i < num_keyframes(); ++i) out.push_back(Keyframe(i));
  return out;
}

std::map<int, Eigen::Vector3d> SmootherGraph::Points() const {
  std::map<int, Eigen::Vector3d> out;
  for (const auto& [id, point] : points_) {
    if (point->in_problem) out[id] = Eigen::Map<const Eigen::Vector3d>(point->p);
  }
  return out;
}

int SmootherGraph::ObservationCount(int point_id) const {
  const auto it = points_.find(point_id);
  if (it == points_.end()) return 0;
  return static_cast<int>(ReprojectionsOf(*it->second).size());
}

std::vector<ceres::ResidualBlockId> SmootherGraph::ReprojectionsOf(const PointNode& point) const {
  std::vector<ceres::ResidualBlockId> ids;
  if (!point.in_problem) return ids;
  problem_.GetResidualBlocksForParameterBlock(point.p, &ids);
  ids.erase(std::remove_if(ids.begin(), ids.end(),
                           [&](ceres::ResidualBlockId r) {
                             return kinds_.at(r) != ResidualKind::kReprojection;
                           }),
            ids.end());
  return ids;
}

double SmootherGraph::PointParallax(int point_id) const {
  const auto it = points_.find(point_id);
  if (it == points_.end()) return 0.0;
  const PointNode& point = *it->second;
  const Eigen::Vector3d p_W = Eigen::Map<const Eigen::Vector3d>(point.p);
  std::vector<Eigen::Vector3d> rays;
  for (const ceres::ResidualBlockId r : ReprojectionsOf(point)) {
    std::vector<double*> blocks;
    problem_.GetParameterBlocksForResidualBlock(r, &blocks);
    rays.push_back((p_W - Eigen::Map<const Eigen::Vector3d>(blocks[0])).normalized());  // p_WI
  }
  // The widest pair: cos is smallest there.
  double min_cos = 1.0;
  for (size_t a = 0; a < rays.size(); ++a) {
    for (size_t b = a + 1; b < rays.size(); ++b) min_cos = std::min(min_cos, rays[a].dot(rays[b]));
  }
  return std::acos(std::clamp(min_cos, -1.0, 1.0));
}

std::vector<PointDiagnostics> SmootherGraph::DiagnosePoints(bool with_covariance) {
  std::vector<PointDiagnostics> out;
  std::vector<std::pair<const double*, const double*>> blocks;
  for (const auto& [id, point] : points_) {
    if (!point->in_problem || point->known) continue;
    PointDiagnostics d;
    d.id = id;
    d.parallax_rad = PointParallax(id);
    double sum_squares = 0.0;
    int components = 0;
    for (const ceres::ResidualBlockId r : ReprojectionsOf(*point)) {
      double cost = 0.0;
      Eigen::Vector2d residual;
      if (!problem_.EvaluateResidualBlock(r, /*apply_loss_function=*/false, &cost, residual.data(),
                                          nullptr)) {
        continue;
      }
      ++d.observations;
      sum_squares += residual.squaredNorm();
      components += 2;
      d.max_residual_sigma = std::max(d.max_residual_sigma, residual.norm());
    }
    if (components > 0) d.rms_residual_sigma = std::sqrt(sum_squares / components);
    out.push_back(d);
    blocks.emplace_back(point->p, point->p);
  }
  if (blocks.empty() || !with_covariance) return out;
  ceres::Covariance::Options o;
  o.algorithm_type = ceres::SPARSE_QR;  // as FocalScaleVariance: the Jacobian is sparse
  o.apply_loss_function = true;         // as the solver weighs the residuals
  ceres::Covariance covariance(o);
  if (!covariance.Compute(blocks, &problem_)) {
    LOG(WARNING) << "smoother: no marginal covariance of the points (rank-deficient problem); "
                    "each point's covariance given the poses instead";
    for (PointDiagnostics& d : out) {
      d.covariance_W_m2 = ConditionalPointCovariance(*points_.at(d.id));
      d.covariance_conditional = true;
    }
    return out;
  }
  for (size_t i = 0; i < out.size(); ++i) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> P;
    if (covariance.GetCovarianceBlock(blocks[i].first, blocks[i].second, P.data()) &&
        P.allFinite()) {
      out[i].covariance_W_m2 = P;
    }
  }
  return out;
}

std::optional<Eigen::Matrix3d> SmootherGraph::ConditionalPointCovariance(const PointNode& point) const {
  // The information of the point's own residuals (reprojections, with the robust loss as the
  // solver weighs them, and its prior) with everything else held: H = Σ Jᵀ J over them.
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  std::vector<ceres::ResidualBlockId> ids;
  problem_.GetResidualBlocksForParameterBlock(point.p, &ids);
  for (const ceres::ResidualBlockId r : ids) {
    std::vector<double*> blocks;
    problem_.GetParameterBlocksForResidualBlock(r, &blocks);
    const int m = problem_.GetCostFunctionForResidualBlock(r)->num_residuals();
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J;
    std::vector<double*> jacobians(blocks.size(), nullptr);
    for (size_t b = 0; b < blocks.size(); ++b) {
      J.emplace_back(m, problem_.ParameterBlockSize(blocks[b]));
      if (blocks[b] == point.p) jacobians[b] = J.back().data();
    }
    std::vector<double> residuals(m);
    double cost = 0.0;
    if (!problem_.EvaluateResidualBlock(r, /*apply_loss_function=*/true, &cost, residuals.data(),
                                        jacobians.data())) {
      continue;
    }
    for (size_t b = 0; b < blocks.size(); ++b) {
      if (blocks[b] == point.p) H += J[b].transpose() * J[b];
    }
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return std::nullopt;
  return Eigen::Matrix3d(ldlt.solve(Eigen::Matrix3d::Identity()));
}

void SmootherGraph::RemovePoint(int point_id) {
  const auto it = points_.find(point_id);
  CHECK(it != points_.end()) << "no point " << point_id;
  PointNode& point = *it->second;
  CHECK(!point.known) << "known point " << point_id << " cannot be removed";
  if (point.in_problem) {
    std::vector<ceres::ResidualBlockId> ids;
    problem_.GetResidualBlocksForParameterBlock(point.p, &ids);
    for (const ceres::ResidualBlockId r : ids) {
      kinds_.erase(r);
      problem_.RemoveResidualBlock(r);
    }
    problem_.RemoveParameterBlock(point.p);
  }
  point.in_problem = false;
  point.prior_id = nullptr;
  point.pending.clear();
  point.removed = true;
}

Eigen::Vector3d SmootherGraph::alignment_rad() const {
  return Eigen::Map<const Eigen::Vector3d>(alignment_rad_);
}

std::optional<double> SmootherGraph::FocalScaleVariance() {
  const bool estimated =
      problem_.HasParameterBlock(&focal_scale_) && !problem_.IsParameterBlockConstant(&focal_scale_);
  if (!estimated) return std::nullopt;
  ceres::Covariance::Options o;
  // The window's Jacobian is sparse (each reprojection touches one keyframe and one point).
  o.algorithm_type = ceres::SPARSE_QR;
  o.apply_loss_function = true;  // as the solver weighs the residuals
  ceres::Covariance covariance(o);
  const std::vector<std::pair<const double*, const double*>> blocks{{&focal_scale_, &focal_scale_}};
  if (!covariance.Compute(blocks, &problem_)) {
    VLOG(1) << "smoother: no covariance of the focal scale (rank-deficient window)";
    return std::nullopt;
  }
  double variance = 0.0;
  if (!covariance.GetCovarianceBlock(&focal_scale_, &focal_scale_, &variance)) return std::nullopt;
  // With the calibration's prior in the problem the variance is positive; a zero one means
  // Ceres could not evaluate the Jacobian (it leaves the block empty), not certainty.
  if (!(variance > 0.0) || !std::isfinite(variance)) return std::nullopt;
  return variance;
}

ResidualCounts SmootherGraph::CountResiduals() const {
  ResidualCounts c;
  for (const auto& [id, kind] : kinds_) {
    switch (kind) {
      case ResidualKind::kReprojection: ++c.reprojection; break;
      case ResidualKind::kOrientation: ++c.orientation; break;
      case ResidualKind::kAccel: ++c.accel; break;
      case ResidualKind::kGyro: ++c.gyro; break;
      case ResidualKind::kPrior:
      case ResidualKind::kPointPrior: break;
    }
  }
  return c;
}

const char* SmootherGraph::ResidualKindName(ceres::ResidualBlockId id) const {
  switch (kinds_.at(id)) {
    case ResidualKind::kReprojection:
      return "reprojection";
    case ResidualKind::kOrientation:
      return "orientation";
    case ResidualKind::kAccel:
      return "accelerometer";
    case ResidualKind::kGyro:
      return "gyroscope";
    case ResidualKind::kPrior:
      return "linear prior";
    case ResidualKind::kPointPrior:
      return "point prior";
  }
  return "unknown";
}

ResidualStatistics SmootherGraph::Statistics() {
  ResidualStatistics s;
  for (const auto& [id, kind] : kinds_) {
    const int m = problem_.GetCostFunctionForResidualBlock(id)->num_residuals();
    std::vector<double> r(m);
    double cost = 0.0;
    if (!problem_.EvaluateResidualBlock(id, /*apply_loss_function=*/false, &cost, r.data(), nullptr)) {
      continue;
    }
    const double chi2 = 2.0 * cost;
    switch (kind) {
      case ResidualKind::kReprojection:
        s.reprojection_chi2 += chi2;
        s.reprojection_residuals += m;
        break;
      case ResidualKind::kOrientation:
        s.orientation_chi2 += chi2;
        s.orientation_residuals += m;
        break;
      case ResidualKind::kAccel:
        s.accel_chi2 += chi2;
        s.accel_residuals += m;
        break;
      case ResidualKind::kGyro:
        s.gyro_chi2 += chi2;
        s.gyro_residuals += m;
        break;
      case ResidualKind::kPrior:
      case ResidualKind::kPointPrior:
        break;
    }
  }
  return s;
}

}  // namespace mimic::backend::smoother
