#pragma once
// The estimator facade: the reference EKF (paper Sec. III) fed one sensor sample at a time,
// in time order. Each sample is applied at its own timestamp: predict to its time, then update
// with what it holds.
//   orientation  z = q^WO ⊗ q^OS ⊗ q^IS* (flipped to the state's hemisphere), h = q^WI
//   inertial     z = R^WO R^OS f^S + g^W (R^OS from the latest orientation sample), h = a + b
//   camera       the per-frame loop of SceneLib's GoOneStep (ProcessFrame below)
//
// Bootstrap (first camera frame; docs/filter.md "Bootstrap"): where known features have patch
// files (Davison's sequence), their patches are searched for in the frame and the start pose
// and its covariance are measured by PnP (backend/known_feature_bootstrap.h,
// FilterOptions::bootstrap). Otherwise (no patch files: the simulated datasets), or when the
// PnP fails (with a warning; or after bootstrap.max_wait_frames frames of waiting when
// bootstrap.wait_for_pnp), the pose is the one the options assume (initial_p_WI_m /
// initial_q_WI, the paper's start at the origin facing the screen). The known features enter
// as points (AddKnownPoint); those without a patch file have their patch cut from the first
// frame where they project from the start pose, or at the image's corner there when it lies
// clearly elsewhere (CutKnownFeature). R^WO = R^WI R^IS (R^OS)^-1 is fixed from the
// start pose and the latest orientation sample. Samples before the bootstrap only keep the
// latest orientation reading.
//
// A verified start (bootstrap.verify; docs/filter.md "A verified start", backend/bootstrap_check.h):
// no state is made until the PnP succeeds or, without patch files, the known features' corners
// are found where the assumed pose puts them and their PnP pose agrees with it; each frame
// until then is a waiting result (bootstrap_missing says what lacks; the fall-backs to the
// assumed pose above apply only without verification). For bootstrap.probation_s after it the
// known features must keep matching, else the bootstrap is withdrawn (state, map and R^WO
// forgotten) and the estimator waits again.
//
// Not thread-safe; one instance per run.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "backend/bootstrap_check.h"
#include "backend/ekf_state.h"
#include "backend/gyro_window.h"
#include "backend/filter_options.h"
#include "backend/frame_result.h"
#include "backend/interface_state.h"
#include "backend/measurement_stack.h"
#include "backend/one_point_ransac.h"
#include "backend/orientation_tracker.h"
#include "core/camera.h"
#include "core/rotation_mean.h"
#include "core/samples.h"
#include "frontend/corner_detector.h"
#include "frontend/depth_particles.h"
#include "frontend/frontend_options.h"
#include "frontend/match_stats.h"
#include "frontend/patch_store.h"

namespace mimic::backend {

// One point feature of the map at the moment of the report (for map.csv).
struct MapPointReport {
  int id = 0;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_p_W_m2 = Eigen::Matrix3d::Zero();
  bool known = false;
  int first_frame = 0;
  // Where the feature was detected in first_frame's image (the corner's pixel); NaN for a
  // known feature (placed, not detected).
  Eigen::Vector2d first_uv_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  int promoted_frame = 0;
  Eigen::Vector3d p_W_at_promotion_m = Eigen::Vector3d::Zero();
  std::string tag;  // the known feature's name; empty otherwise
};

// A pose predicted ahead of the state (Estimator::PredictPose).
struct PredictedPose {
  core::Timestamp_ns t_ns = 0;
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
  int samples_applied = 0;  // of `ahead`, those whose update was applied
};

class Estimator {
 public:
  // `camera` must outlive the estimator. q_IS: the mounting of the orientation sensor S in I.
  Estimator(const FilterOptions& filter, const frontend::FrontendOptions& frontend,
            const core::CameraModel& camera, const Eigen::Quaterniond& q_IS);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  // Applies one sample; returns the frame's result for a camera frame, nullopt otherwise.
  // Samples older than the state are dropped with a warning (the stream is time-ordered).
  std::optional<FrameResult> AddSample(const core::SensorSample& sample);

  void AddOrientation(const core::OrientationSample& sample);
  void AddInertial(const core::InertialSample& sample);
  FrameResult ProcessFrame(const core::CameraFrame& frame);

  bool bootstrapped() const { return state_ != nullptr; }
  // True when the start pose was measured by PnP on the known features' patches; false when
  // it was the assumed one (filter.initial_*), or before the bootstrap.
  bool start_pose_from_pnp() const { return start_pose_from_pnp_; }
  // The filter state; null before the bootstrap.
  const EkfState* state() const { return state_.get(); }
  // The point features in the state now (rays in depth initialization are not listed).
  std::vector<MapPointReport> MapPoints() const;
  int frames_processed() const { return frame_index_; }
  // R̂^WO once the alignment window is over (it is fixed from then on; the state's
  // SensorAlignment corrects it), nullopt before: what the smoother turns readings into W with.
  std::optional<Eigen::Quaterniond> settled_q_WO() const;
  // Updates the filter rejected (a non-positive-definite S, non-finite input), all sensors.
  int rejected_updates() const { return rejected_updates_; }
  // The interface's pose predicted to t_ns (>= the state's time) from the state now, through
  // `ahead`: orientation and inertial samples stamped after the state (others, and those past
  // t_ns, are ignored), applied as AddOrientation / AddInertial would, on a copy of the
  // interface block (backend/estimator_prediction.cpp). The state itself is not changed.
  // nullopt before the bootstrap or when a step fails. mimic_teleop commands with it
  // (docs/teleop.md, "Command at send time").
  std::optional<PredictedPose> PredictPose(const std::vector<core::SensorSample>& ahead,
                                           core::Timestamp_ns t_ns) const;
  // Where the start stands (docs/filter.md, "A verified start"), and how often a bootstrap was
  // withdrawn in its probation.
  BootstrapStage bootstrap_stage() const { return stage_; }
  int bootstrap_withdrawals() const { return withdrawals_; }

 private:
  struct MapEntry;
  struct FrameWork;

  // False while the start waits (no state yet): the PnP failed and the options say to wait,
  // or the start could not be verified (bootstrap.verify).
  bool Bootstrap(const core::CameraFrame& frame);
  // Where the known features without a patch file are cut in `image`, seen from the start
  // pose x0 (aligned with filter_.known_features; none for those with a patch file, those that
  // do not project into the frame, and without vision).
  std::vector<std::optional<KnownFeatureCut>> CutKnownFeatures(const cv::Mat& image,
                                                               const InterfaceState& x0) const;
  // The check of the assumed start x0 by the cuts' corners (CheckAssumedStart); false (after
  // WaitFor) when it fails.
  bool AssumedStartVerified(const std::vector<std::optional<KnownFeatureCut>>& cuts,
                            const InterfaceState& x0);
  // The result of a frame without a state (the assumed pose, and what the start lacks).
  FrameResult WaitingResult(core::Timestamp_ns t_ns) const;
  // Records (and logs, when it changed) why the start waits.
  void WaitFor(const std::string& missing);
  // Judges a probation frame; false when it withdrew the bootstrap (no state any more).
  bool JudgeProbation(const FrameResult& result);
  // The known features' patch files, read once (an empty Mat where there is none or it is
  // unusable), aligned with filter_.known_features.
  void LoadKnownPatches();
  bool PredictTo(core::Timestamp_ns t_ns);
  // Applies the update and adds its NIS to `tally` (when accepted), with the innovation's size
  // less `unconstrained_rows` as its degrees of freedom. False when the update was rejected
  // (an empty stack is a no-op, true).
  bool ApplyUpdate(const MeasurementStack& stack, const char* what, NisSum* tally,
                   int unconstrained_rows = 0, const std::vector<const Variable*>& consider = {});
  // The variables this frame's image updates must leave unchanged (Schmidt's consider
  // parameters, ekf_update.h): the time offset while the camera is not seen to move, i.e.
  // while the state's (v, ω) do not differ from rest (TimeOffsetOptions::min_motion_chi2).
  std::vector<const Variable*> ImageConsiderVariables() const;
  // The per-frame steps (GoOneStep).
  void SelectFeatures(FrameWork* work) const;
  void Measure(const cv::Mat& image, FrameWork* work);
  void UpdateWithImage(FrameWork* work);
  // One image update with matches[k] for k in `which`; marks them measured when it applied.
  void ApplyImageUpdate(const std::vector<ImageMatch>& matches,
                        const std::vector<int>& which, std::vector<bool>* measured);
  // The image prediction of a point or inverse-depth feature in the current state, seen from
  // `exposure` (Exposure()).
  std::optional<ImagePrediction> PredictEntry(const MapEntry& entry, const ExposurePose& exposure) const;
  // The pose this frame was exposed from: the state's, or with filter.time_offset.estimate
  // extrapolated to the frame's stamp + t_d (backend/exposure_pose.h). Recomputed after each
  // update, since it depends on the state.
  ExposurePose Exposure() const;
  void ManageMap(const cv::Mat& image, FrameWork* work);
  void DeleteFailingFeatures();
  // Inverse-depth features whose linearity index is below map.max_linearity_index become
  // points (backend/inverse_depth.h).
  void ConvertLinearFeatures();
  void UpdateInitializingFeatures(FrameWork* work);
  void DetectNewFeature(const cv::Mat& image, const FrameWork& work);
  // The feature's 3-D point in the current estimate: the point, or an inverse-depth feature's
  // x0 + m/ρ while ρ > 0; nullopt otherwise (a ray, or ρ ≤ 0).
  std::optional<Eigen::Vector3d> PointEstimate(const MapEntry& entry) const;
  // The camera's pose at this frame's exposure in the current state estimate (the camera frame
  // is I).
  frontend::CameraPose CameraPoseEstimate() const;
  // The point feature's patch warped to the view T_WI where it is predicted at uv_px
  // (frontend/patch_warp.h); nullopt when warping is off, the feature has no reference, or the
  // warp does not exist for this view (the saved patch is matched then).
  std::optional<frontend::PatchTemplate> WarpedPatch(const MapEntry& entry, const frontend::CameraPose& T_WI,
                                                     const Eigen::Vector2d& uv_px) const;
  // Scores the point feature's normal hypotheses at its match in the view T_WI
  // (frontend/patch_normal.h).
  void ScoreWarpNormals(const MapEntry& entry, const frontend::CameraPose& T_WI, const cv::Mat& image,
                        const Eigen::Vector2d& uv_px);
  void FillPose(FrameResult* result) const;
  void Align(const core::OrientationSample& sample);
  // Once the window's mean R^WO is fixed: its correction δθ enters the state
  // (FilterOptions::initial_sigma_alignment_rad; nothing when 0).
  void StartAlignmentEstimate();

  FilterOptions filter_;
  frontend::FrontendOptions frontend_;
  const core::CameraModel& camera_;
  Eigen::Quaterniond q_IS_;

  std::unique_ptr<EkfState> state_;
  core::Timestamp_ns t_state_ns_ = 0;
  Eigen::Quaterniond q_WO_ = Eigen::Quaterniond::Identity();
  std::optional<core::OrientationSample> latest_orientation_;
  // R^OS at the latest inertial sample (the latest reading carried forward by the gyro).
  OrientationTracker q_OS_now_;
  // The gyro's recent rates in I, for the exposure pose (filter.time_offset.rotation_from_gyro).
  std::optional<GyroWindow> gyro_window_;
  // The alignment R^WO (Align): set at all once aligned_; still averaging until
  // alignment_end_ns_ (the mean of the readings' alignments, core/rotation_mean.h).
  bool aligned_ = false;
  core::Timestamp_ns alignment_end_ns_ = 0;
  core::RotationMean alignment_mean_;
  // The correction δθ of R^WO = R(δθ) R̂^WO (q_WO_ is R̂^WO); null until the window ends.
  std::shared_ptr<SensorAlignment> alignment_;
  // The camera-inertial time offset t_d; null unless filter.time_offset.estimate.
  std::shared_ptr<TimeOffset> time_offset_;

  std::vector<std::unique_ptr<MapEntry>> map_;
  std::optional<std::vector<cv::Mat>> known_patches_;  // LoadKnownPatches
  int bootstrap_attempts_ = 0;  // frames on which the PnP bootstrap was tried
  bool start_pose_from_pnp_ = false;
  BootstrapStage stage_ = BootstrapStage::kWaiting;
  BootstrapProbation probation_;
  std::string bootstrap_missing_;  // why the start waits (WaitFor)
  int withdrawals_ = 0;
  frontend::PatchStore patches_;
  frontend::FeatureDetector detector_;
  int next_feature_id_ = 0;
  int frame_index_ = 0;
  int rejected_updates_ = 0;
  InnovationTally innovations_;  // since the last frame's result
};

}  // namespace mimic::backend
