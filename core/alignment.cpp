#include "core/alignment.h"

#include <Eigen/SVD>
#include <cmath>

#include "core/error.h"

namespace mimic::core {

namespace {

constexpr int kMinUmeyamaPoints = 3;
constexpr int kMinPositionYawPoints = 2;
// Singular values of the cross-covariance below this fraction of the largest count as zero:
// the points then lie on a line and the rotation about it is not determined. Relative, so the
// test does not depend on the trajectory's extent.
constexpr double kDegenerateSingularValueRatio = 1e-12;
// The horizontal spread (m^2, summed over points) below which the yaw is undetermined.
constexpr double kMinHorizontalSpread_m2 = 1e-18;

void RequireMatchedSizes(const std::vector<Eigen::Vector3d>& p_est,
                         const std::vector<Eigen::Vector3d>& p_ref, int min_points,
                         const char* what) {
  if (p_est.size() != p_ref.size()) {
    throw Error(std::string(what) + " alignment: " + std::to_string(p_est.size()) +
                " estimated positions but " + std::to_string(p_ref.size()) + " reference ones");
  }
  if (static_cast<int>(p_est.size()) < min_points) {
    throw Error(std::string(what) + " alignment needs at least " + std::to_string(min_points) +
                " matched positions, got " + std::to_string(p_est.size()));
  }
}

Eigen::Vector3d Mean(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

}  // namespace

AlignmentMethod ParseAlignmentMethod(const std::string& text) {
  if (text == "none") return AlignmentMethod::kNone;
  if (text == "se3") return AlignmentMethod::kSe3;
  if (text == "sim3") return AlignmentMethod::kSim3;
  if (text == "posyaw") return AlignmentMethod::kPositionYaw;
  throw Error("alignment '" + text + "' is not one of none, se3, sim3, posyaw");
}

std::string AlignmentMethodName(AlignmentMethod method) {
  switch (method) {
    case AlignmentMethod::kNone: return "none";
    case AlignmentMethod::kSe3: return "se3";
    case AlignmentMethod::kSim3: return "sim3";
    case AlignmentMethod::kPositionYaw: return "posyaw";
  }
  return "unknown";
}

Similarity3 UmeyamaAlignment(const std::vector<Eigen::Vector3d>& p_est,
                             const std::vector<Eigen::Vector3d>& p_ref, bool with_scale) {
  const char* what = with_scale ? "Sim(3) Umeyama" : "SE(3) Umeyama";
  RequireMatchedSizes(p_est, p_ref, kMinUmeyamaPoints, what);
  const double n = static_cast<double>(p_est.size());
  const Eigen::Vector3d mean_est = Mean(p_est);
  const Eigen::Vector3d mean_ref = Mean(p_ref);

  // Umeyama's eq. 36 (variance of the source) and 38 (cross-covariance ref x est).
  double variance_est = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p_est.size(); ++i) {
    const Eigen::Vector3d d_est = p_est[i] - mean_est;
    variance_est += d_est.squaredNorm();
    covariance += (p_ref[i] - mean_ref) * d_est.transpose();
  }
  variance_est /= n;
  covariance /= n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  if (!(d(1) > kDegenerateSingularValueRatio * d(0))) {
    throw Error(std::string(what) + " alignment: the " + std::to_string(p_est.size()) +
                " positions are (nearly) collinear, so the rotation is not determined");
  }
  // Eq. 43: a reflection would fit better than any rotation; flip the weakest axis instead.
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2, 2) = -1.0;

  Similarity3 S_RE;
  S_RE.R_RE = svd.matrixU() * s * svd.matrixV().transpose();  // eq. 40
  S_RE.scale = with_scale ? (d.asDiagonal() * s).trace() / variance_est : 1.0;  // eq. 42
  S_RE.t_RE = mean_ref - S_RE.scale * S_RE.R_RE * mean_est;  // eq. 41
  return S_RE;
}

Similarity3 PositionYawAlignment(const std::vector<Eigen::Vector3d>& p_est,
                                 const std::vector<Eigen::Vector3d>& p_ref,
                                 const Eigen::Vector3d& up) {
  RequireMatchedSizes(p_est, p_ref, kMinPositionYawPoints, "position+yaw");
  const Eigen::Vector3d u = up.normalized();
  const Eigen::Vector3d mean_est = Mean(p_est);
  const Eigen::Vector3d mean_ref = Mean(p_ref);
  // With the centred points split into their up and horizontal parts, the cost over the yaw
  // angle a is  const - 2 (cos a * sum h_ref.h_est + sin a * sum u.(h_est x h_ref)),
  // minimized in closed form by a = atan2(sum of the cross terms, sum of the dot terms).
  double dot_sum = 0.0;
  double cross_sum = 0.0;
  double spread_m2 = 0.0;
  for (std::size_t i = 0; i < p_est.size(); ++i) {
    Eigen::Vector3d h_est = p_est[i] - mean_est;
    Eigen::Vector3d h_ref = p_ref[i] - mean_ref;
    h_est -= u.dot(h_est) * u;
    h_ref -= u.dot(h_ref) * u;
    dot_sum += h_ref.dot(h_est);
    cross_sum += u.dot(h_est.cross(h_ref));
    spread_m2 += h_est.squaredNorm();
  }
  if (!(spread_m2 > kMinHorizontalSpread_m2)) {
    throw Error("position+yaw alignment: the estimated positions have no horizontal spread, "
                "so the yaw is not determined");
  }
  Similarity3 S_RE;
  S_RE.R_RE = Eigen::AngleAxisd(std::atan2(cross_sum, dot_sum), u).toRotationMatrix();
  S_RE.t_RE = mean_ref - S_RE.R_RE * mean_est;
  return S_RE;
}

Similarity3 ComputeAlignment(AlignmentMethod method, const std::vector<Eigen::Vector3d>& p_est,
                             const std::vector<Eigen::Vector3d>& p_ref,
                             const Eigen::Vector3d& up) {
  switch (method) {
    case AlignmentMethod::kNone: return Similarity3{};
    case AlignmentMethod::kSe3: return UmeyamaAlignment(p_est, p_ref, /*with_scale=*/false);
    case AlignmentMethod::kSim3: return UmeyamaAlignment(p_est, p_ref, /*with_scale=*/true);
    case AlignmentMethod::kPositionYaw: return PositionYawAlignment(p_est, p_ref, up);
  }
  return Similarity3{};
}

Trajectory ApplyAlignment(const Similarity3& S_RE, const Trajectory& trajectory_E) {
  const Eigen::Quaterniond q_RE(S_RE.R_RE);
  Trajectory trajectory_R;
  trajectory_R.reserve(trajectory_E.size());
  for (const StampedPose& pose_E : trajectory_E) {
    StampedPose pose_R;
    pose_R.t_ns = pose_E.t_ns;
    pose_R.p_RB = S_RE.Apply(pose_E.p_RB);
    pose_R.q_RB = (q_RE * pose_E.q_RB).normalized();
    trajectory_R.push_back(pose_R);
  }
  return trajectory_R;
}

std::vector<Eigen::Vector3d> PositionsOf(const Trajectory& trajectory) {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(trajectory.size());
  for (const StampedPose& pose : trajectory) positions.push_back(pose.p_RB);
  return positions;
}

}  // namespace mimic::core
