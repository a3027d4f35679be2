#include "tools/eval/relative_error.h"

#include <Eigen/Geometry>

#include "core/error.h"
#include "tools/eval/absolute_error.h"

namespace mimic::tools::eval {

namespace {

Eigen::Isometry3d IsometryOf(const core::StampedPose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = pose.q_RB.toRotationMatrix();
  T.translation() = pose.p_RB;
  return T;
}

std::vector<IndexPair> ConsecutivePairs(const std::vector<std::size_t>& marks) {
  std::vector<IndexPair> pairs;
  for (std::size_t k = 1; k < marks.size(); ++k) pairs.push_back({marks[k - 1], marks[k]});
  return pairs;
}

}  // namespace

std::vector<IndexPair> PairsByPathDistance(const core::Trajectory& poses, double delta_m) {
  if (!(delta_m > 0.0)) throw core::Error("RPE path delta must be positive, got " + std::to_string(delta_m));
  std::vector<std::size_t> marks;
  double path_m = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    path_m += (poses[i].p_RB - poses[i - 1].p_RB).norm();
    if (path_m >= delta_m) {
      marks.push_back(i);
      path_m = 0.0;
    }
  }
  return ConsecutivePairs(marks);
}

std::vector<IndexPair> PairsByTimeDelta(const core::Trajectory& poses, core::Timestamp_ns delta_ns) {
  if (delta_ns <= 0) throw core::Error("RPE time delta must be positive, got " + std::to_string(delta_ns) + " ns");
  std::vector<std::size_t> marks;
  if (poses.empty()) return {};
  marks.push_back(0);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (poses[i].t_ns - poses[marks.back()].t_ns >= delta_ns) marks.push_back(i);
  }
  return ConsecutivePairs(marks);
}

RelativeError ComputeRelativeError(const core::Trajectory& reference,
                                   const core::Trajectory& estimate,
                                   const std::vector<IndexPair>& pairs, DeltaUnit unit,
                                   double delta) {
  if (reference.size() != estimate.size()) {
    throw core::Error("relative error: " + std::to_string(reference.size()) +
                      " reference poses but " + std::to_string(estimate.size()) + " estimated");
  }
  RelativeError result;
  result.unit = unit;
  result.delta = delta;
  result.pairs = pairs;
  for (const IndexPair& pair : pairs) {
    const Eigen::Isometry3d A_ref = IsometryOf(reference.at(pair.first)).inverse() *
                                    IsometryOf(reference.at(pair.second));
    const Eigen::Isometry3d A_est = IsometryOf(estimate.at(pair.first)).inverse() *
                                    IsometryOf(estimate.at(pair.second));
    const Eigen::Isometry3d E = A_ref.inverse() * A_est;
    result.translation_m.push_back(E.translation().norm());
    result.rotation_deg.push_back(RotationAngleBetween_deg(
        Eigen::Quaterniond::Identity(), Eigen::Quaterniond(E.linear())));
  }
  result.translation = Summarize(result.translation_m);
  result.rotation = Summarize(result.rotation_deg);
  return result;
}

std::string DeltaUnitName(DeltaUnit unit) { return unit == DeltaUnit::kMeters ? "m" : "s"; }

}  // namespace mimic::tools::eval
