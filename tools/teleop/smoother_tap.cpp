#include "tools/teleop/smoother_tap.h"

#include <variant>
#include <vector>

namespace mimic::tools::teleop {

namespace smoother = backend::smoother;

SmootherTap::SmootherTap(const smoother::SmootherOptions& options, const core::CameraModel& camera,
                         const Eigen::Quaterniond& q_IS)
    : options_(options),
      feed_(options.keyframes, q_IS, options.noise.use_orientation, options.noise.use_accelerometer,
            options.noise.use_gyroscope, options.queue_capacity),
      smoother_(std::make_unique<smoother::BackgroundSmoother>(options, camera)) {}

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
  if (!result.bootstrapped || !result.health.ok()) return;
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
  s.dropped_keyframes = feed_.dropped_keyframes();
  return s;
}

}  // namespace mimic::tools::teleop
