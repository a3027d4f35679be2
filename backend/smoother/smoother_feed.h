#pragma once
// Turns the filter side's stream (sensor samples in time order, and per camera frame what the
// filter estimated and matched) into the smoother's keyframes: it keeps R^OS between readings
// (OrientationTracker, as the filter does), the specific forces turned into the sensor
// reference O, and picks keyframes by parallax and time (KeyframeSelectionOptions).
// Keyframes are taken from the bootstrap on. Those before R^WO is settled (SetAlignment; until
// then the filter itself does not apply the orientation sensor) wait with their sensor samples
// in the sensor reference O and are handed out, turned into W, once it is: the smoother's
// first keyframe is the bootstrap frame, where the start pose, the known features and the
// calibration meet, and the frames after it are where the filter moves to fit the images.
// Without the orientation sensor and the accelerometer nothing needs R^WO, and nothing waits.
// At most max_pending_keyframes wait. When one more is due, or the caller has no room for
// them, the feed gives up waiting: it drops them (dropped_keyframes() counts them) and takes
// no keyframe until the alignment, keeping only the latest samples, as if it had started then.
// Used by the teleoperation loop (beside the estimator) and by mimic_refine (replaying a run).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "backend/orientation_tracker.h"
#include "backend/smoother/keyframe_input.h"
#include "backend/smoother/smoother_options.h"
#include "core/samples.h"

namespace mimic::backend::smoother {

// One camera frame as the filter saw it (KeyframeInput without the sensors).
struct FeedFrame {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  FilterEstimate filter;
  std::vector<PointEstimate> points;
  std::vector<FeatureObservation> observations;  // the features matched in this frame
  InnovationTally innovations;                    // since the previous frame
};

class SmootherFeed {
 public:
  // max_pending_keyframes >= 0 (0: no keyframe before the alignment).
  SmootherFeed(const KeyframeSelectionOptions& selection, const Eigen::Quaterniond& q_IS,
               bool use_orientation, bool use_accelerometer, bool use_gyroscope,
               int max_pending_keyframes);

  void AddOrientation(const core::OrientationSample& sample);
  void AddInertial(const core::InertialSample& sample);
  // R̂^WO, fixed from now on (the estimator's settled_q_WO).
  void SetAlignment(const Eigen::Quaterniond& q_WO);
  bool aligned() const { return q_WO_.has_value(); }
  // True when AddFrame(frame) would make it a keyframe (it reads only the time and the
  // observations): the caller fills the frame's points, a copy of the map, only then.
  bool WouldTakeKeyframe(const FeedFrame& frame) const;
  // Keyframes taken before the alignment and not yet handed out.
  int pending_keyframes() const { return static_cast<int>(pending_.size()); }
  // Keyframes taken before the alignment and dropped when the feed gave up waiting for it.
  int dropped_keyframes() const { return dropped_keyframes_; }
  // The keyframes ready for the smoother, oldest first: once aligned, the pending ones and
  // this frame when it is a keyframe. With allow_keyframe false (the smoother is behind) the
  // frame only adds its innovations and the sensors keep accumulating for the next one;
  // before the alignment the feed gives up waiting instead (see above).
  std::vector<KeyframeInput> AddFrame(const FeedFrame& frame, bool allow_keyframe = true);

 private:
  struct ForceSample {
    core::Timestamp_ns t_ns = 0;
    Eigen::Vector3d f_O_mps2 = Eigen::Vector3d::Zero();  // R^OS f^S
  };
  // A keyframe before the alignment: its orientation reading and forces stay in O.
  struct PendingKeyframe {
    KeyframeInput input;  // without z_q_WI and accel
    std::optional<Eigen::Quaterniond> q_OS;
    std::vector<ForceSample> forces_O;
  };
  bool IsKeyframe(const FeedFrame& frame) const;
  // The frame's keyframe with the sensors up to its time (and the innovations since the last).
  PendingKeyframe TakeKeyframe(const FeedFrame& frame);
  KeyframeInput InWorld(PendingKeyframe pending) const;
  void GiveUpWaiting();

  KeyframeSelectionOptions selection_;
  Eigen::Quaterniond q_IS_;
  bool use_orientation_;
  bool use_accelerometer_;
  bool use_gyroscope_;
  int max_pending_keyframes_;
  std::optional<Eigen::Quaterniond> q_WO_;
  OrientationTracker q_OS_;
  std::vector<ForceSample> forces_;
  std::vector<RateSample> rates_;
  // The last keyframe's time and matches (what the selection compares a frame with).
  std::optional<core::Timestamp_ns> last_keyframe_t_ns_;
  std::vector<FeatureObservation> last_keyframe_observations_;
  InnovationTally innovations_;  // since the last keyframe
  std::vector<PendingKeyframe> pending_;
  bool gave_up_waiting_ = false;  // until the alignment: no keyframe, latest samples only
  int dropped_keyframes_ = 0;
};

// The median image displacement of the features matched in both (0 when none is).
double MedianParallax_px(const std::vector<FeatureObservation>& a,
                         const std::vector<FeatureObservation>& b);

}  // namespace mimic::backend::smoother
