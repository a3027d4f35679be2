#include "backend/smoother/smoother_feed.h"

#include <glog/logging.h>

#include <algorithm>
#include <unordered_map>

#include "backend/orientation_measurement.h"
#include "core/time.h"

namespace mimic::backend::smoother {
namespace {
// Frame stamps are rounded to the nanosecond (and jitter on live cameras), so n frame periods
// may fall just short of n periods: the intervals are compared with this slack.
constexpr double kIntervalSlack_s = 1e-3;

// The samples of `buffer` at or before t_ns, in order; the buffer keeps the last of them (the
// next integral interpolates from it) and everything later.
template <typename Sample>
std::vector<Sample> TakeUpTo(std::vector<Sample>* buffer, core::Timestamp_ns t_ns) {
  const auto first_later = std::upper_bound(
      buffer->begin(), buffer->end(), t_ns,
      [](core::Timestamp_ns t, const Sample& s) { return t < s.t_ns; });
  std::vector<Sample> out(buffer->begin(), first_later);
  buffer->erase(buffer->begin(), first_later == buffer->begin() ? first_later : first_later - 1);
  return out;
}

// When the keyframes before the alignment are dropped, only the latest sample is kept (the
// next keyframe's integral starts from it).
template <typename Sample>
void KeepLatest(std::vector<Sample>* buffer) {
  if (buffer->size() > 1) buffer->erase(buffer->begin(), buffer->end() - 1);
}
}  // namespace

SmootherFeed::SmootherFeed(const KeyframeSelectionOptions& selection,
                           const Eigen::Quaterniond& q_IS, bool use_orientation,
                           bool use_accelerometer, bool use_gyroscope, int max_pending_keyframes)
    : selection_(selection),
      q_IS_(q_IS.normalized()),
      use_orientation_(use_orientation),
      use_accelerometer_(use_accelerometer),
      use_gyroscope_(use_gyroscope),
      max_pending_keyframes_(max_pending_keyframes) {
  CHECK_GE(max_pending_keyframes, 0);
  // R^WO turns only the orientation readings and the forces into W: without either sensor
  // there is nothing to wait for (the gyroscope's rates go into I with q_IS alone).
  if (!use_orientation_ && !use_accelerometer_) q_WO_ = Eigen::Quaterniond::Identity();
}

bool SmootherFeed::WouldTakeKeyframe(const FeedFrame& frame) const {
  return (q_WO_ || !gave_up_waiting_) && IsKeyframe(frame);
}

void SmootherFeed::AddOrientation(const core::OrientationSample& sample) { q_OS_.AddReading(sample); }

void SmootherFeed::AddInertial(const core::InertialSample& sample) {
  if (use_gyroscope_) rates_.push_back({sample.t_ns, q_IS_ * sample.w_S_radps});
  if (!q_OS_.has_reading()) return;
  q_OS_.AddRate(sample.t_ns, sample.w_S_radps);
  if (!use_accelerometer_) return;
  forces_.push_back({sample.t_ns, q_OS_.q_OS() * sample.f_S_mps2});
}

void SmootherFeed::SetAlignment(const Eigen::Quaterniond& q_WO) { q_WO_ = q_WO.normalized(); }

double MedianParallax_px(const std::vector<FeatureObservation>& a,
                         const std::vector<FeatureObservation>& b) {
  std::unordered_map<int, Eigen::Vector2d> in_a;
  for (const FeatureObservation& o : a) in_a[o.feature_id] = o.uv_px;
  std::vector<double> d;
  for (const FeatureObservation& o : b) {
    const auto it = in_a.find(o.feature_id);
    if (it != in_a.end()) d.push_back((o.uv_px - it->second).norm());
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

bool SmootherFeed::IsKeyframe(const FeedFrame& frame) const {
  if (!last_keyframe_t_ns_) return true;
  const double dt_s = core::NanosecondsToSeconds(frame.t_ns - *last_keyframe_t_ns_);
  if (dt_s <= 0.0 || dt_s + kIntervalSlack_s < selection_.min_interval_s) return false;
  if (dt_s + kIntervalSlack_s >= selection_.max_interval_s) return true;
  return MedianParallax_px(last_keyframe_observations_, frame.observations) >=
         selection_.min_parallax_px;
}

SmootherFeed::PendingKeyframe SmootherFeed::TakeKeyframe(const FeedFrame& frame) {
  PendingKeyframe p;
  KeyframeInput& k = p.input;
  k.frame = frame.frame;
  k.t_ns = frame.t_ns;
  k.filter = frame.filter;
  k.points = frame.points;
  k.observations = frame.observations;
  if (use_orientation_ && q_OS_.has_reading()) p.q_OS = q_OS_.At(frame.t_ns);
  if (use_accelerometer_) p.forces_O = TakeUpTo(&forces_, frame.t_ns);
  if (use_gyroscope_) k.gyro = TakeUpTo(&rates_, frame.t_ns);
  k.innovations = innovations_;
  innovations_ = InnovationTally{};
  last_keyframe_t_ns_ = frame.t_ns;
  last_keyframe_observations_ = frame.observations;
  return p;
}

KeyframeInput SmootherFeed::InWorld(PendingKeyframe pending) const {
  KeyframeInput k = std::move(pending.input);
  if (pending.q_OS) k.z_q_WI = OrientationFromSensor(*q_WO_, *pending.q_OS, q_IS_);
  for (const ForceSample& f : pending.forces_O) k.accel.push_back({f.t_ns, *q_WO_ * f.f_O_mps2});
  return k;
}

void SmootherFeed::GiveUpWaiting() {
  dropped_keyframes_ += static_cast<int>(pending_.size());
  pending_.clear();
  last_keyframe_t_ns_.reset();
  gave_up_waiting_ = true;
}

std::vector<KeyframeInput> SmootherFeed::AddFrame(const FeedFrame& frame, bool allow_keyframe) {
  innovations_.Add(frame.innovations);
  std::vector<KeyframeInput> ready;
  if (!q_WO_) {
    if (!gave_up_waiting_ && IsKeyframe(frame)) {
      if (allow_keyframe && pending_keyframes() < max_pending_keyframes_) {
        pending_.push_back(TakeKeyframe(frame));
      } else {
        GiveUpWaiting();  // the alignment takes longer than the keyframes can wait
      }
    }
    if (gave_up_waiting_) {
      // As before a start at the alignment: the first keyframe after it integrates nothing.
      KeepLatest(&forces_);
      KeepLatest(&rates_);
      innovations_ = InnovationTally{};
    }
    return ready;
  }
  for (PendingKeyframe& p : pending_) ready.push_back(InWorld(std::move(p)));
  pending_.clear();
  if (allow_keyframe && IsKeyframe(frame)) ready.push_back(InWorld(TakeKeyframe(frame)));
  return ready;
}

}  // namespace mimic::backend::smoother
