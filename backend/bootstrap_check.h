#pragma once
// The checks that make a bootstrap count (docs/filter.md, "Bootstrap", "A verified start"):
// before it, that the known features are really in view where the assumed start pose puts
// them; after it, that they keep matching for the first seconds. A start in the wrong room, or
// with the screen out of view, then never tracks random texture as if it were the screen.
//
// Pure functions and a small state machine: no files, no images (the estimator finds the
// corners with CutKnownFeature and counts the matches).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "backend/known_feature_bootstrap.h"
#include "core/camera.h"
#include "core/time.h"

namespace mimic::backend {

// The verdict on an assumed start pose from the corners found by the known features'
// projections.
struct AssumedStartCheck {
  bool verified = false;
  int found = 0;        // known features whose corner was found
  std::string missing;  // why not verified (empty when verified), for the operator and the log
  // The pose the found corners imply (PnP), when there were enough of them to solve it.
  std::optional<KnownFeaturePose> pnp;
  double position_disagreement_m = 0.0;     // |p_pnp − p_assumed|
  double orientation_disagreement_rad = 0.0;  // angle of q_pnp q_assumed⁻¹
};

// The assumed start (p_WI_assumed_m, q_WI_assumed) is verified when at least
// options.min_verified_features of the known features have their corner found
// (corner_uv_px[i] finite; NaN where CutKnownFeature found none), the pose those corners imply
// (SolveKnownFeaturePose: its reprojection error within options.max_reprojection_error_px)
// lies within options.max_position_disagreement_m and max_orientation_disagreement_rad of the
// assumed one. `names` only word `missing`. All three vectors are aligned.
AssumedStartCheck CheckAssumedStart(const core::CameraModel& camera,
                                    const std::vector<std::string>& names,
                                    const std::vector<Eigen::Vector3d>& p_W_m,
                                    const std::vector<Eigen::Vector2d>& corner_uv_px,
                                    const Eigen::Vector3d& p_WI_assumed_m,
                                    const Eigen::Quaterniond& q_WI_assumed,
                                    const KnownFeatureBootstrapOptions& options);

// The first options.probation_s after a bootstrap: every camera frame must match at least
// options.probation_min_known_matched known features, or the bootstrap is withdrawn (the
// estimator forgets its state and waits for the known features again). A spurious start (a
// patch of texture that happened to pass the check, a wrong match) loses its features within
// that time; a true one keeps them.
class BootstrapProbation {
 public:
  enum class Verdict {
    kHolding,    // inside the probation, so far every frame matched enough
    kPassed,     // the probation is over (this frame or earlier): the bootstrap is verified
    kWithdrawn,  // this frame matched too few: the bootstrap must be withdrawn
  };

  explicit BootstrapProbation(const KnownFeatureBootstrapOptions& options);

  // Starts a probation at the bootstrap frame's time.
  void Start(core::Timestamp_ns t_ns);
  // Judges one camera frame (the bootstrap frame included) by its matched known features.
  // After kWithdrawn, Start again; after kPassed every later frame is kPassed.
  Verdict Judge(core::Timestamp_ns t_ns, int known_matched);
  bool passed() const { return passed_; }
  // Why the last kWithdrawn, for the operator and the log.
  const std::string& withdrawal_reason() const { return withdrawal_reason_; }

 private:
  core::Timestamp_ns duration_ns_;
  int min_known_matched_;
  core::Timestamp_ns start_ns_ = 0;
  bool started_ = false;
  bool passed_ = false;
  std::string withdrawal_reason_;
};

}  // namespace mimic::backend
