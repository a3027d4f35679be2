#include "backend/smoother/background_smoother.h"

#include <chrono>
#include <glog/logging.h>
#include <utility>

namespace mimic::backend::smoother {

BackgroundSmoother::BackgroundSmoother(const SmootherOptions& options,
                                       const core::CameraModel& camera)
    : options_(options),
      smoother_(options, camera),
      monitor_(options.consistency, options.start_prior.sigma_focal_scale),
      worker_([this] { Work(); }) {}

BackgroundSmoother::~BackgroundSmoother() { Finish(); }

bool BackgroundSmoother::HasRoom(int pending) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(queue_.size()) + pending < options_.queue_capacity && !finishing_;
}

void BackgroundSmoother::Submit(std::vector<KeyframeInput> keyframes) {
  if (keyframes.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (KeyframeInput& k : keyframes) {
      if (static_cast<int>(queue_.size()) >= options_.queue_capacity || finishing_) {
        ++stats_.rejected_keyframes;
        continue;
      }
      queue_.push_back(std::move(k));
      ++stats_.keyframes;
    }
  }
  wake_.notify_one();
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
