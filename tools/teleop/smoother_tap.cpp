#include "tools/teleop/smoother_tap.h"

#include <variant>
#include <vector>

namespace mimic::tools::teleop {

namespace smoother = backend::smoother;

SmootherTap::SmootherTap(const smoother::SmootherOptions& options, const core::CameraModel& camera,
                         const Eigen::Quaterniond& q_IS)
    : options_(options),
      camera_(camera),
      q_IS_(q_IS),
      feed_(NewFeed()),
      smoother_(std::make_unique<smoother::BackgroundSmoother>(options, camera)) {}

smoother::SmootherFeed SmootherTap::NewFeed() const {
  return smoother::SmootherFeed(options_.keyframes, q_IS_, options_.noise.use_orientation,
                                options_.noise.use_accelerometer, options_.noise.use_gyroscope,
                                options_.queue_capacity);
}

void SmootherTap::Restart() {
  smoother_->Finish();
  finished_.push_back(std::move(smoother_));
  dropped_keyframes_before_ += feed_.dropped_keyframes();
  feed_ = NewFeed();
  smoother_ = std::make_unique<smoother::BackgroundSmoother>(options_, camera_);
}

std::vector<smoother::ConsistencyReport> SmootherTap::Reports() const {
  std::vector<smoother::ConsistencyReport> all;
  for (const auto& f : finished_) {
    for (auto& r : f->Reports()) all.push_back(std::move(r));
  }
  for (auto& r : smoother_->Reports()) all.push_back(std::move(r));
  return all;
}

std::vector<smoother::SmootherUpdate> SmootherTap::Updates() const {
  std::vector<smoother::SmootherUpdate> all;
  for (const auto& f : finished_) {
    for (const auto& u : f->Updates()) all.push_back(u);
  }
  for (const auto& u : smoother_->Updates()) all.push_back(u);
  return all;
}

smoother::BackgroundSmootherStats SmootherTap::SmootherStats() const {
  smoother::BackgroundSmootherStats s = smoother_->stats();
  for (const auto& f : finished_) {
    const smoother::BackgroundSmootherStats e = f->stats();
    s.keyframes += e.keyframes;
    s.rejected_keyframes += e.rejected_keyframes;
    s.updates += e.updates;
    s.worker_busy_s += e.worker_busy_s;
  }
  return s;
}

void SmootherTap::OnSample(const core::SensorSample& sample) {
  if (const auto* q = std::get_if<core::OrientationSample>(&sample)) feed_.AddOrientation(*q);
  if (const auto* imu = std::get_if<core::InertialSample>(&sample)) feed_.AddInertial(*imu);
}

smoother::FeedFrame FeedFrameOf(const backend::FrameResult& result, std::int64_t frame) {
  smoother::FeedFrame f;
  f.frame = frame;
  f.t_ns = result.t_ns;
  f.filter.p_WI_m = result.p_WI_m;
  f.filter.q_WI = result.q_WI;
  f.filter.v_W_mps = result.v_W_mps;
  f.filter.b_W_mps2 = result.b_W_mps2;
  f.filter.P_p_W_m2 = result.P_p_W_m2;
  f.filter.P_theta_W_rad2 = result.P_theta_W_rad2;
  f.filter.P_p_theta_W = result.P_p_theta_W;
  f.innovations = result.innovations;
  for (const backend::FeatureReport& r : result.features) {
    if (r.status == backend::FeatureTrackStatus::kMeasured && r.matched()) {
      f.observations.push_back({r.id, r.matched_uv_px});
    }
  }
  return f;
}

void SmootherTap::OnFrame(const backend::FrameResult& result, const backend::Estimator& estimator) {
  if (result.bootstrap_withdrawn) {
    Restart();
    return;
  }
  if (!result.bootstrapped) {
    // No state, nothing to smooth: the feed keeps no samples until the start.
    feed_ = NewFeed();
    return;
  }
  if (!result.health.ok()) return;
  if (!feed_.aligned()) {
    if (const auto q_WO = estimator.settled_q_WO()) {
      feed_.SetAlignment(smoother::AlignmentForSmoother(options_, *q_WO));
    }
  }
  smoother::FeedFrame f = FeedFrameOf(result, estimator.frames_processed() - 1);
  const bool room = smoother_->HasRoom(feed_.pending_keyframes());
  if (!room) ++deferred_frames_;
  // The map is copied for keyframes only (one frame in several), not on every frame.
  if (room && feed_.WouldTakeKeyframe(f)) {
    for (const backend::MapPointReport& p : estimator.MapPoints()) {
      f.points.push_back({p.id, p.p_W_m, p.P_p_W_m2, p.known});
    }
  }
  smoother_->Submit(feed_.AddFrame(f, room));
}

SmootherTapStats SmootherTap::stats() const {
  SmootherTapStats s;
  s.deferred_frames = deferred_frames_;
  s.dropped_keyframes = dropped_keyframes_before_ + feed_.dropped_keyframes();
  s.restarts = static_cast<int>(finished_.size());
  return s;
}

}  // namespace mimic::tools::teleop
