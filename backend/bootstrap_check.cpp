#include "backend/bootstrap_check.h"

#include <cmath>
#include <sstream>

namespace mimic::backend {

namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

AssumedStartCheck NotVerified(AssumedStartCheck check, const std::string& why) {
  check.verified = false;
  check.missing = why;
  return check;
}

}  // namespace

AssumedStartCheck CheckAssumedStart(const core::CameraModel& camera,
                                    const std::vector<std::string>& names,
                                    const std::vector<Eigen::Vector3d>& p_W_m,
                                    const std::vector<Eigen::Vector2d>& corner_uv_px,
                                    const Eigen::Vector3d& p_WI_assumed_m,
                                    const Eigen::Quaterniond& q_WI_assumed,
                                    const KnownFeatureBootstrapOptions& options) {
  AssumedStartCheck check;
  std::vector<Eigen::Vector3d> found_p_W_m;
  std::vector<Eigen::Vector2d> found_uv_px;
  std::string not_found;
  for (size_t i = 0; i < p_W_m.size(); ++i) {
    if (corner_uv_px[i].allFinite()) {
      found_p_W_m.push_back(p_W_m[i]);
      found_uv_px.push_back(corner_uv_px[i]);
    } else {
      not_found += (not_found.empty() ? "" : ", ") + names[i];
    }
  }
  check.found = static_cast<int>(found_uv_px.size());
  if (check.found < options.min_verified_features) {
    std::ostringstream why;
    why << check.found << " of " << p_W_m.size() << " known features found as corners ("
        << options.min_verified_features << " needed; not found: " << not_found << ")";
    return NotVerified(check, why.str());
  }
  // The corners' own pose: four screen corners found each within the search radius of its
  // projection may still be four unrelated corners that no rigid screen explains.
  check.pnp = SolveKnownFeaturePose(camera, found_p_W_m, found_uv_px, options);
  if (!check.pnp->ok) {
    return NotVerified(check, "the found corners give no pose: " + check.pnp->failure);
  }
  check.position_disagreement_m = (check.pnp->p_WI_m - p_WI_assumed_m).norm();
  check.orientation_disagreement_rad = check.pnp->q_WI.angularDistance(q_WI_assumed.normalized());
  if (check.position_disagreement_m > options.max_position_disagreement_m ||
      check.orientation_disagreement_rad > options.max_orientation_disagreement_rad) {
    std::ostringstream why;
    why << "the found corners put the start " << check.position_disagreement_m << " m and "
        << check.orientation_disagreement_rad * kDegreesPerRadian
        << " deg from the assumed pose (at most " << options.max_position_disagreement_m
        << " m and " << options.max_orientation_disagreement_rad * kDegreesPerRadian << " deg)";
    return NotVerified(check, why.str());
  }
  check.verified = true;
  return check;
}

BootstrapProbation::BootstrapProbation(const KnownFeatureBootstrapOptions& options)
    : duration_ns_(core::SecondsToNanoseconds(options.probation_s)),
      min_known_matched_(options.probation_min_known_matched) {}

void BootstrapProbation::Start(core::Timestamp_ns t_ns) {
  start_ns_ = t_ns;
  started_ = true;
  passed_ = false;
  withdrawal_reason_.clear();
}

BootstrapProbation::Verdict BootstrapProbation::Judge(core::Timestamp_ns t_ns, int known_matched) {
  if (passed_) return Verdict::kPassed;
  if (!started_) Start(t_ns);
  if (known_matched < min_known_matched_) {
    std::ostringstream why;
    why << known_matched << " known features matched (" << min_known_matched_ << " needed) "
        << core::NanosecondsToSeconds(t_ns - start_ns_) << " s after the bootstrap";
    withdrawal_reason_ = why.str();
    started_ = false;
    return Verdict::kWithdrawn;
  }
  // The probation covers [start, start + duration]: a frame at its end is still judged.
  if (t_ns - start_ns_ >= duration_ns_) {
    passed_ = true;
    return Verdict::kPassed;
  }
  return Verdict::kHolding;
}

}  // namespace mimic::backend
