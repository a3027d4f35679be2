#pragma once
// The smoother in a thread of its own beside the filter (docs/design.md: the real-time path never
// waits on the smoother). The filter's thread hands over each sample and frame result; the
// feed there only copies a little (the frame's matches and the map, ~30 points), and a
// keyframe is queued for the worker, which adds it to the window, solves, and passes each
// settled keyframe to the consistency monitor. The latest verdict is read lock-free.
// When the worker falls behind (queue_capacity keyframes waiting), no new keyframe is taken
// until it catches up: the sensors keep accumulating, so no measurement is lost, keyframes
// just come further apart. The keyframes taken before the filter settles R^WO wait in the
// feed and count against queue_capacity; were the alignment to take longer than they can
// wait, they would be dropped with their samples (dropped_keyframes), and the smoother would
// start at the alignment.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "backend/estimator.h"
#include "backend/frame_result.h"
#include "backend/smoother/consistency_monitor.h"
#include "backend/smoother/sliding_window_smoother.h"
#include "backend/smoother/smoother_feed.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"
#include "core/samples.h"

namespace mimic::backend::smoother {

// One window solve: which keyframe, how long, and the monitor's verdict when one settled.
struct SmootherUpdate {
  std::int64_t frame = 0;
  core::Timestamp_ns t_ns = 0;
  SolveStats solve;
  int queued = 0;  // keyframes still waiting when it finished
};

struct BackgroundSmootherStats {
  int keyframes = 0;          // queued for the worker
  int deferred_frames = 0;    // frames that could not become keyframes (queue full)
  int dropped_keyframes = 0;  // taken before the alignment, dropped when it took too long
  int updates = 0;            // window solves done
  double worker_busy_s = 0.0;
};

class BackgroundSmoother {
 public:
  // `camera` must outlive this. Starts the worker.
  BackgroundSmoother(const SmootherOptions& options, const core::CameraModel& camera,
                     const Eigen::Quaterniond& q_IS);
  ~BackgroundSmoother();  // Finish()
  BackgroundSmoother(const BackgroundSmoother&) = delete;
  BackgroundSmoother& operator=(const BackgroundSmoother&) = delete;

  // The filter's thread: every sample, and every camera frame's result after the estimator
  // has processed it (the estimator gives the map and R̂^WO).
  void OnSample(const core::SensorSample& sample);
  void OnFrame(const FrameResult& result, const Estimator& estimator);

  ConsistencyLevel level() const { return level_.load(std::memory_order_relaxed); }
  // Solves what is queued, then stops the worker. Idempotent.
  void Finish();

  std::vector<ConsistencyReport> Reports() const;
  std::vector<SmootherUpdate> Updates() const;
  BackgroundSmootherStats stats() const;

 private:
  void Work();

  SmootherOptions options_;
  SmootherFeed feed_;          // filter thread only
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
