#pragma once
// The operator page's side of the pipeline (docs/operator-page.md): the loop hands each camera frame
// over (Submit, which only queues: at most web.frame_queue_capacity frames wait, a newer one
// drops the oldest, counted); the feed's own thread draws the operator view (the paper's Fig. 5,
// OperatorViewRenderer), encodes it as JPEG at most web.stream_max_fps times a second, and
// publishes the latest JPEG and the latest status (health, pose, timing, the robot, the recent
// commands) for any number of HTTP clients to read. A client slower than the encoder skips
// frames, which it counts (CountSkipped): nobody waits for a client.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robot/command_policy.h"
#include "robot/robot_link.h"
#include "tools/teleop/operator_view.h"
#include "tools/teleop/web_options.h"

namespace mimic::tools::teleop {

// One camera frame as the page shows it.
struct WebFrame {
  OperatorViewFrame view;  // the image (shared, not copied), the result, the map, the health
  int frame_index = 0;
  core::Timestamp_ns arrival_ns = 0;  // steady clock: the frame came out of the source
  core::Timestamp_ns handed_ns = 0;   // steady clock: the loop handed it to the page
  std::vector<robot::CommandDecision> sent;  // this frame's decisions that went to the robot
  std::optional<robot::RobotState> robot_state;
  bool robot_connected = false;
};

struct WebFeedStats {
  std::int64_t frames = 0;             // handed over by the loop
  std::int64_t dropped_queue = 0;      // dropped before drawing: the encoder was busy
  std::int64_t drawn = 0;
  std::int64_t encoded = 0;            // JPEGs published
  std::int64_t skipped_rate = 0;       // drawn, not encoded: within 1/stream_max_fps of the last
  std::int64_t skipped_clients = 0;    // JPEGs a client never got: it was slower than the encoder
  double encode_ms_max = 0.0;          // drawing + encoding one frame
  double encode_ms_mean = 0.0;
};

// A published JPEG, numbered from 1 in order.
struct WebJpeg {
  std::uint64_t seq = 0;
  std::shared_ptr<const std::string> bytes;
};

class WebFeed {
 public:
  // Starts the encoder thread. Throws core::Error (Validate) on bad options.
  WebFeed(const WebOptions& options, const OperatorViewOptions& draw, cv::Size image_size);
  ~WebFeed();  // Close()
  WebFeed(const WebFeed&) = delete;
  WebFeed& operator=(const WebFeed&) = delete;

  // The loop's thread: queues the frame and returns; never waits for drawing or encoding.
  void Submit(WebFrame frame);
  // Stops the thread (frames still queued are dropped: the run is over) and wakes every waiting
  // client. Idempotent.
  void Close();

  // A client's thread: waits at most timeout_s for a JPEG newer than after_seq. False when
  // there is none yet, or the feed closed.
  bool WaitJpeg(std::uint64_t after_seq, double timeout_s, WebJpeg* jpeg) const;
  // The latest status (null before the first frame).
  nlohmann::json Status() const;
  void CountSkipped(std::int64_t jpegs);
  bool closed() const;
  WebFeedStats stats() const;

 private:
  void Run();
  // The encoder thread's work on one frame; returns the JPEG when one is due.
  std::optional<std::string> Draw(const WebFrame& frame, bool encode);
  nlohmann::json StatusOf(const WebFrame& frame, core::Timestamp_ns drawn_ns);

  const WebOptions options_;
  OperatorViewRenderer renderer_;  // the encoder thread's own
  const core::Timestamp_ns min_encode_interval_ns_;
  std::optional<core::Timestamp_ns> last_encoded_ns_;       // the encoder thread's own
  std::deque<robot::CommandDecision> recent_;               // the encoder thread's own
  double encode_ms_total_ = 0.0;                            // the encoder thread's own

  mutable std::mutex mutex_;
  mutable std::condition_variable frame_ready_;  // the loop -> the encoder
  mutable std::condition_variable jpeg_ready_;   // the encoder -> the clients
  std::deque<WebFrame> queue_;
  bool closing_ = false;
  WebJpeg jpeg_;
  nlohmann::json status_;
  WebFeedStats stats_;
  std::thread thread_;  // last: starts once everything above is constructed
};

}  // namespace mimic::tools::teleop
