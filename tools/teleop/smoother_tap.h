#pragma once
// The filter side of the background smoother (docs/smoother.md): the one place where the
// estimator's results become the smoother's messages. It sees every sample and every camera
// frame's result on the filter's thread, keeps a SmootherFeed (the sensors between keyframes,
// the keyframe choice, the wait for R^WO), copies the estimator's map only for the frames
// that become keyframes (one in several), and submits the keyframe snapshots to the
// BackgroundSmoother's bounded queue. The smoother itself never holds a reference to the
// filter.
//
// A start that is withdrawn (docs/filter.md, "A verified start") forgets the filter's state,
// map and R^WO: the tap then finishes that smoother (its reports and solves stay in the run's
// record) and starts a new one with a new feed, so no window spans two starts. While the
// estimator has no state, the feed keeps no samples (the next start begins afresh).

#include <memory>
#include <vector>

#include "backend/estimator.h"
#include "backend/frame_result.h"
#include "backend/smoother/background_smoother.h"
#include "backend/smoother/smoother_feed.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"
#include "core/samples.h"

namespace mimic::tools::teleop {

struct SmootherTapStats {
  int deferred_frames = 0;    // frames that could not become keyframes (the queue full)
  int dropped_keyframes = 0;  // taken before the alignment, dropped when it took too long
  int restarts = 0;           // smoothers finished and started anew (a withdrawn start)
};

class SmootherTap {
 public:
  // Starts the smoother's worker. `camera` must outlive this. q_IS: the orientation sensor's
  // mounting (the feed turns its readings and forces into I and W).
  SmootherTap(const backend::smoother::SmootherOptions& options, const core::CameraModel& camera,
              const Eigen::Quaterniond& q_IS);

  void OnSample(const core::SensorSample& sample);
  // After the estimator has processed the frame (and the frame's commands have left).
  void OnFrame(const backend::FrameResult& result, const backend::Estimator& estimator);

  backend::smoother::ConsistencyLevel level() const { return smoother_->level(); }
  // Solves what is queued, then stops the worker. Idempotent.
  void Finish() { smoother_->Finish(); }
  // Over the whole run (every smoother the tap started), in order.
  std::vector<backend::smoother::ConsistencyReport> Reports() const;
  std::vector<backend::smoother::SmootherUpdate> Updates() const;
  backend::smoother::BackgroundSmootherStats SmootherStats() const;
  SmootherTapStats stats() const;

 private:
  backend::smoother::SmootherFeed NewFeed() const;
  // Finishes the smoother, keeps its record, and starts a new smoother and feed.
  void Restart();

  backend::smoother::SmootherOptions options_;
  const core::CameraModel& camera_;
  Eigen::Quaterniond q_IS_;
  backend::smoother::SmootherFeed feed_;
  int deferred_frames_ = 0;
  int dropped_keyframes_before_ = 0;  // by the feeds before this one
  std::unique_ptr<backend::smoother::BackgroundSmoother> smoother_;
  // The smoothers finished at a restart, oldest first (their workers stopped): the run's
  // record is theirs followed by the current one's.
  std::vector<std::unique_ptr<backend::smoother::BackgroundSmoother>> finished_;
};

// The frame as the feed sees it (without the map, which only keyframes copy).
backend::smoother::FeedFrame FeedFrameOf(const backend::FrameResult& result, std::int64_t frame);

}  // namespace mimic::tools::teleop
