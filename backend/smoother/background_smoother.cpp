#include "backend/smoother/background_smoother.h"

#include <chrono>
#include <glog/logging.h>
#include <utility>
#include <variant>

namespace mimic::backend::smoother {

BackgroundSmoother::BackgroundSmoother(const SmootherOptions& options,
                                       const core::CameraModel& camera,
                                       const Eigen::Quaterniond& q_IS)
    : options_(options),
      feed_(options.keyframes, q_IS, options.noise.use_orientation, options.noise.use_accelerometer,
            options.noise.use_gyroscope, options.queue_capacity),
      smoother_(options, camera),
      monitor_(options.consistency, options.start_prior.sigma_focal_scale),
      worker_([this] { Work(); }) {}

BackgroundSmoother::~BackgroundSmoother() { Finish(); }

void BackgroundSmoother::OnSample(const core::SensorSample& sample) {
  if (const auto* q = std::get_if<core::OrientationSample>(&sample)) feed_.AddOrientation(*q);
  if (const auto* imu = std::get_if<core::InertialSample>(&sample)) feed_.AddInertial(*imu);
}

void BackgroundSmoother::OnFrame(const FrameResult& result, const Estimator& estimator) {
  if (!result.bootstrapped || !result.health.ok()) return;
  if (!feed_.aligned()) {
    if (const auto q_WO = estimator.settled_q_WO()) {
      feed_.SetAlignment(AlignmentForSmoother(options_, *q_WO));
    }
  }
  FeedFrame f;
  f.frame = estimator.frames_processed() - 1;
  f.t_ns = result.t_ns;
  f.filter.p_WI_m = result.p_WI_m;
  f.filter.q_WI = result.q_WI;
  f.filter.v_W_mps = result.v_W_mps;
  f.filter.b_W_mps2 = result.b_W_mps2;
  f.filter.P_p_W_m2 = result.P_p_W_m2;
  f.filter.P_theta_W_rad2 = result.P_theta_W_rad2;
  f.filter.P_p_theta_W = result.P_p_theta_W;
  f.innovations = result.innovations;
  for (const FeatureReport& r : result.features) {
    if (r.status == FeatureTrackStatus::kMeasured && r.matched()) {
      f.observations.push_back({r.id, r.matched_uv_px});
    }
  }
  bool room = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    room = static_cast<int>(queue_.size()) + feed_.pending_keyframes() < options_.queue_capacity &&
           !finishing_;
    if (!room) ++stats_.deferred_frames;
  }
  // The map is copied for keyframes only (one frame in several), not on every frame.
  if (room && feed_.WouldTakeKeyframe(f)) {
    for (const MapPointReport& p : estimator.MapPoints()) {
      f.points.push_back({p.id, p.p_W_m, p.P_p_W_m2, p.known});
    }
  }
  std::vector<KeyframeInput> keyframes = feed_.AddFrame(f, room);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.dropped_keyframes = feed_.dropped_keyframes();
    for (KeyframeInput& k : keyframes) queue_.push_back(std::move(k));
    stats_.keyframes += static_cast<int>(keyframes.size());
  }
  if (!keyframes.empty()) wake_.notify_one();
}

void BackgroundSmoother::Work() {
  for (;;) {
    KeyframeInput input;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return finishing_ || !queue_.empty(); });
      if (queue_.empty()) return;  // finishing, nothing left
      input = std::move(queue_.front());
      queue_.pop_front();
    }
    const auto start = std::chrono::steady_clock::now();
    std::optional<SettledKeyframe> settled = smoother_.Add(input);
    std::optional<ConsistencyReport> report;
    if (settled) {
      report = monitor_.Add(*settled);
      if (report->level != level()) {
        LOG(WARNING) << "consistency monitor: " << ToString(report->level) << " at frame "
                     << report->frame << (report->reason.empty() ? "" : " (") << report->reason
                     << (report->reason.empty() ? "" : ")");
      }
      level_.store(report->level, std::memory_order_relaxed);
    }
    const double busy_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::lock_guard<std::mutex> lock(mutex_);
    SmootherUpdate u;
    u.frame = input.frame;
    u.t_ns = input.t_ns;
    u.solve = smoother_.last_solve();
    u.queued = static_cast<int>(queue_.size());
    updates_.push_back(u);
    ++stats_.updates;
    stats_.worker_busy_s += busy_s;
    if (report) reports_.push_back(std::move(*report));
  }
}

void BackgroundSmoother::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finishing_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

std::vector<ConsistencyReport> BackgroundSmoother::Reports() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reports_;
}

std::vector<SmootherUpdate> BackgroundSmoother::Updates() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return updates_;
}

BackgroundSmootherStats BackgroundSmoother::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace mimic::backend::smoother
