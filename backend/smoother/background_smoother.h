#pragma once
// The smoother in a thread of its own beside the filter (docs/design.md: the real-time path never
// waits on the smoother). It never sees the filter: the filter side (tools/teleop/smoother_tap.h,
// which runs a SmootherFeed there) hands it keyframe snapshots, KeyframeInput messages holding
// the stamps, the filter's pose and covariance, the map, the matched features, the inertial
// samples and the orientation measurement in W, through a bounded queue of queue_capacity
// messages. The worker adds each to the window, solves, and passes each settled keyframe to
// the consistency monitor; the latest verdict is read lock-free. When the worker falls behind
// (the queue full), the filter side takes no new keyframe until it catches up (HasRoom): its
// feed keeps accumulating the sensors, so no measurement is lost, keyframes just come
// further apart.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "backend/smoother/consistency_monitor.h"
#include "backend/smoother/keyframe_input.h"
#include "backend/smoother/sliding_window_smoother.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"

namespace mimic::backend::smoother {

// One window solve: which keyframe, how long, and the monitor's verdict when one settled.
struct SmootherUpdate {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  SolveStats solve;
  int queued = 0;  // keyframes still waiting when it finished
};

struct BackgroundSmootherStats {
  int keyframes = 0;           // queued for the worker
  int rejected_keyframes = 0;  // submitted beyond the queue's capacity, dropped
  int updates = 0;             // window solves done
  double worker_busy_s = 0.0;
};

class BackgroundSmoother {
 public:
  // `camera` must outlive this. Starts the worker.
  BackgroundSmoother(const SmootherOptions& options, const core::CameraModel& camera);
  ~BackgroundSmoother();  // Finish()
  BackgroundSmoother(const BackgroundSmoother&) = delete;
  BackgroundSmoother& operator=(const BackgroundSmoother&) = delete;

  // True when `pending` more keyframes fit in the queue besides those waiting (never once
  // finishing): the filter side takes a keyframe only then.
  bool HasRoom(int pending) const;
  // Queues the keyframes for the worker, oldest first; those beyond the queue's capacity (a
  // caller that did not ask HasRoom) are dropped and counted.
  void Submit(std::vector<KeyframeInput> keyframes);

  ConsistencyLevel level() const { return level_.load(std::memory_order_relaxed); }
  // Solves what is queued, then stops the worker. Idempotent.
  void Finish();

  std::vector<ConsistencyReport> Reports() const;
  std::vector<SmootherUpdate> Updates() const;
  BackgroundSmootherStats stats() const;

 private:
  void Work();

  SmootherOptions options_;
  SlidingWindowSmoother smoother_;  // worker only
  ConsistencyMonitor monitor_;      // worker only
  std::atomic<ConsistencyLevel> level_{ConsistencyLevel::kConsistent};

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<KeyframeInput> queue_;
  bool finishing_ = false;
  std::vector<ConsistencyReport> reports_;
  std::vector<SmootherUpdate> updates_;
  BackgroundSmootherStats stats_;
  std::thread worker_;
};

}  // namespace mimic::backend::smoother
