#pragma once
// Live sensor input for mimic_teleop: producers (a camera, an inertial line stream) each read
// on their own thread into a bounded queue, and LiveSensorSource merges the queues into the
// one time-ordered core::SensorSource the estimator consumes (docs/live-sources.md).
//
// Timestamps. A producer either stamps each sample at its arrival (the steady clock,
// robot::SteadyNow_ns, minus the source's configured latency) or keeps the timestamps the
// sender (or the video's timestamp file) gives. Either way the merge delivers in timestamp
// order, never an older sample after a newer one: a sample is released once no source can
// still produce an older one. That is known from the clock for arrival stamps (a source with
// latency L can no longer produce a stamp older than now − L), and from the last sample
// received for sender stamps (each source is in time order); a sample held for a source that
// has been silent longer than max_hold_s (startup_wait_s before its first sample) — silent
// since the sample was queued or since that source last pushed, whichever is later — is
// released anyway, and a sample
// that then turns up older than one already delivered is dropped and counted as late.
// At equal timestamps the order is SensorStream's: inertial, orientation, camera.
//
// core/ knows nothing of threads, sockets or devices: all of this lives in tools/common.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/samples.h"
#include "core/sensor_stream.h"
#include "core/time.h"

namespace mimic::tools {

enum class LiveTimestamps {
  kArrival,  // stamped at arrival (steady clock) minus the source's latency_s
  kSender,   // the sender's own timestamps (or the video's timestamps file), kept
};
// "arrival" / "sender"; throws core::Error naming `what` on anything else.
LiveTimestamps ParseLiveTimestamps(const std::string& text, const std::string& what);
const char* ToString(LiveTimestamps mode);

class LiveSensorSource;

// A producer's handle on its queue, used from the producer's thread only.
class SampleSink {
 public:
  // The steady clock now. Until Commit, the merge treats this as the arrival of a sample not
  // yet pushed, so it holds back everything the sample might precede. Call it right after the
  // blocking read returned, before decoding or parsing.
  core::Timestamp_ns MarkArrival();
  // Queues a sample. When the queue is full it waits for room (block_when_full) or drops the
  // oldest queued sample (counted). Returns false when the source is being stopped.
  bool Push(core::SensorSample sample);
  // Queues an error: LiveSensorSource::Next throws it as core::Error, in its place in the queue.
  void PushError(const std::string& message);
  // Clears the mark.
  void Commit();
  // True once Stop was called: a producer's Read should return soon (within ~0.1 s).
  bool stopping() const;
  // Counts a malformed input (a bad line); shown in the source's stats.
  void CountMalformed();

 private:
  friend class LiveSensorSource;
  SampleSink(LiveSensorSource* owner, int index) : owner_(owner), index_(index) {}
  LiveSensorSource* owner_;
  int index_;
};

// One live input, read on its own thread.
class LiveProducer {
 public:
  virtual ~LiveProducer() = default;
  // For logs and errors, e.g. "camera /dev/video0", "imu udp://127.0.0.1:7430".
  virtual std::string name() const = 0;
  virtual LiveTimestamps timestamps() const = 0;
  // Subtracted from the arrival time (kArrival); the merge needs it for its release rule.
  virtual core::Timestamp_ns latency_ns() const = 0;
  // Camera producers may be held until the first inertial sample (LiveMergeOptions).
  virtual bool is_camera() const = 0;
  // A file read faster than real time waits for queue room instead of dropping samples.
  virtual bool block_when_full() const = 0;
  // Runs on the producer's thread: reads, stamps and pushes until the stream ends or
  // sink->stopping(); returns then. Errors go through sink->PushError (the run decides).
  virtual void Run(SampleSink* sink) = 0;
};

struct LiveMergeOptions {
  int queue_capacity = 256;     // samples waiting per source (frames are ~77 kB at 320x240)
  double max_hold_s = 0.5;      // longest a sample waits for a silent source [s]
  double startup_wait_s = 10.0;  // ... before that source's first sample [s]
  // Camera producers start reading when the first inertial or orientation sample arrives
  // (for a video file stamped at arrival, so both streams start together).
  bool start_camera_with_inertial = false;
  double poll_period_s = 0.001;  // how often Next re-checks a held sample [s]
  // A real-time sender's stamps (kSender, a producer that does not read a file) follow the
  // stream's clock: the last accepted stamp plus the steady time since. A stamp further from it
  // than this is dropped and counted (off_clock): one stamp of 9e18 used to make every later
  // genuine sample late [s].
  double max_sender_clock_offset_s = 1.0;
};
// Throws core::Error naming the option ("live.NAME: ...").
void Validate(const LiveMergeOptions& options);

struct LiveSourceStats {
  std::string name;
  std::int64_t received = 0;   // samples pushed
  std::int64_t delivered = 0;  // handed to the consumer
  std::int64_t dropped_full = 0;  // dropped because the queue was full
  std::int64_t late = 0;       // dropped: older than a sample already delivered
  std::int64_t off_clock = 0;  // dropped: a sender stamp far from the stream's clock
  std::int64_t malformed = 0;  // inputs rejected by the producer (bad lines)
  std::int64_t errors = 0;     // errors pushed
  bool ended = false;
};

// A stream starved: more of its samples were dropped as late or off its clock than delivered
// (a live run with one is not healthy, whatever its frames say).
bool Starved(const LiveSourceStats& stats);

class LiveSensorSource : public core::SensorSource {
 public:
  enum class Poll { kSample, kTimeout, kEnd };

  // Starts one thread per producer. Throws core::Error on bad options or no producers.
  LiveSensorSource(std::vector<std::unique_ptr<LiveProducer>> producers, const LiveMergeOptions& options = {});
  ~LiveSensorSource() override;  // Stop()
  LiveSensorSource(const LiveSensorSource&) = delete;
  LiveSensorSource& operator=(const LiveSensorSource&) = delete;

  // Blocks until the next sample in time order (true) or until every producer has ended and
  // its queue is empty, or Stop was called (false). Throws core::Error for a producer's error.
  bool Next(core::SensorSample* out) override;
  // The same, waiting at most timeout_s.
  Poll NextFor(core::SensorSample* out, double timeout_s);
  // Thread-safe (e.g. from a signal-watching thread); Next returns false soon after.
  void Stop();

  std::vector<LiveSourceStats> Stats() const;

  // The orientation and inertial samples received (queued) but not yet delivered, stamped from
  // `from_ns` to `to_ns`, in each source's order (copies): for the command prediction
  // (docs/teleop.md, "Command at send time"), which may look past what the merge can release.
  void ReceivedAhead(core::Timestamp_ns from_ns, core::Timestamp_ns to_ns,
                     std::vector<core::SensorSample>* out) const;

 private:
  friend class SampleSink;
  struct Item {
    core::SensorSample sample;
    core::Timestamp_ns t_ns = 0;
    int rank = 0;  // the tie order at equal timestamps
    std::string error;
    core::Timestamp_ns queued_ns = 0;  // steady clock when pushed
  };
  struct Lane {
    std::unique_ptr<LiveProducer> producer;
    std::deque<Item> queue;
    bool ended = false;
    bool marked = false;  // MarkArrival without Commit
    core::Timestamp_ns mark_ns = 0;
    bool has_last = false;
    core::Timestamp_ns last_pushed_ns = 0;  // the newest sample timestamp pushed
    core::Timestamp_ns last_push_steady_ns = 0;  // steady clock at the last push
    bool has_clock = false;  // a sender stamp accepted (the stream's clock, kSender)
    core::Timestamp_ns clock_t_ns = 0;       // that stamp
    core::Timestamp_ns clock_steady_ns = 0;  // steady clock when it came
    LiveSourceStats stats;
    std::thread thread;
  };

  void RunLane(int index);
  // With the lock held: the lane whose head may go next, or -1 (and *wait_hint how long to
  // wait before looking again; 0 when only a push can change the answer).
  int ReleasableLane(core::Timestamp_ns now_ns, bool* any_pending) const;
  // The oldest stamp lane `i` might still deliver (lock held).
  core::Timestamp_ns LowWatermark(const Lane& lane, core::Timestamp_ns now_ns) const;
  bool AllEnded() const;

  LiveMergeOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable data_ready_;   // producers -> consumer
  std::condition_variable room_ready_;   // consumer -> blocked producers
  std::condition_variable start_camera_;
  std::vector<std::unique_ptr<Lane>> lanes_;
  bool inertial_seen_ = false;
  std::atomic<bool> stopping_{false};
  std::mutex join_mutex_;  // Stop may be called from two threads
  bool has_delivered_ = false;
  core::Timestamp_ns last_delivered_ns_ = 0;
  int last_delivered_rank_ = 0;
  core::Timestamp_ns started_ns_ = 0;
};

// The rank of a sample at equal timestamps: inertial 0, orientation 1, camera 2.
int TieRank(const core::SensorSample& sample);

}  // namespace mimic::tools
