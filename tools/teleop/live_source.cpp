#include "tools/teleop/live_source.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/error.h"
#include "robot/clock.h"

namespace mimic::tools {

namespace {

constexpr core::Timestamp_ns kNever = std::numeric_limits<core::Timestamp_ns>::min();
constexpr core::Timestamp_ns kForever = std::numeric_limits<core::Timestamp_ns>::max();

std::chrono::nanoseconds Nanoseconds(double seconds) {
  return std::chrono::nanoseconds(core::SecondsToNanoseconds(seconds));
}

[[noreturn]] void FailOption(const std::string& name, const std::string& message) {
  throw core::Error("live." + name + ": " + message);
}

}  // namespace

LiveTimestamps ParseLiveTimestamps(const std::string& text, const std::string& what) {
  if (text == "arrival") return LiveTimestamps::kArrival;
  if (text == "sender") return LiveTimestamps::kSender;
  throw core::Error(what + ": '" + text + "' is not a timestamp mode (arrival | sender)");
}

const char* ToString(LiveTimestamps mode) {
  return mode == LiveTimestamps::kArrival ? "arrival" : "sender";
}

int TieRank(const core::SensorSample& sample) {
  if (std::holds_alternative<core::InertialSample>(sample)) return 0;
  if (std::holds_alternative<core::OrientationSample>(sample)) return 1;
  return 2;
}

void Validate(const LiveMergeOptions& o) {
  if (o.queue_capacity < 1) FailOption("queue_capacity", "must be at least 1");
  if (!(std::isfinite(o.max_hold_s) && o.max_hold_s >= 0.0)) FailOption("max_hold_s", "must be >= 0");
  if (!(std::isfinite(o.startup_wait_s) && o.startup_wait_s >= 0.0)) {
    FailOption("startup_wait_s", "must be >= 0");
  }
  if (!(std::isfinite(o.poll_period_s) && o.poll_period_s > 0.0)) FailOption("poll_period_s", "must be > 0");
  if (!(std::isfinite(o.max_sender_clock_offset_s) && o.max_sender_clock_offset_s > 0.0)) {
    FailOption("max_sender_clock_offset_s", "must be > 0");
  }
}

bool Starved(const LiveSourceStats& stats) { return stats.late + stats.off_clock > stats.delivered; }

// ---------------------------------------------------------------------------------------------
// SampleSink

core::Timestamp_ns SampleSink::MarkArrival() {
  std::lock_guard<std::mutex> lock(owner_->mutex_);
  LiveSensorSource::Lane& lane = *owner_->lanes_[index_];
  lane.marked = true;
  lane.mark_ns = robot::SteadyNow_ns();
  return lane.mark_ns;
}

void SampleSink::Commit() {
  {
    std::lock_guard<std::mutex> lock(owner_->mutex_);
    owner_->lanes_[index_]->marked = false;
  }
  owner_->data_ready_.notify_all();
}

bool SampleSink::stopping() const { return owner_->stopping_.load(); }

void SampleSink::CountMalformed() {
  std::lock_guard<std::mutex> lock(owner_->mutex_);
  ++owner_->lanes_[index_]->stats.malformed;
}

bool SampleSink::Push(core::SensorSample sample) {
  {
    std::unique_lock<std::mutex> lock(owner_->mutex_);
    LiveSensorSource::Lane& lane = *owner_->lanes_[index_];
    const std::size_t capacity = static_cast<std::size_t>(owner_->options_.queue_capacity);
    if (lane.queue.size() >= capacity) {
      if (lane.producer->block_when_full()) {
        owner_->room_ready_.wait(lock, [&] { return owner_->stopping_.load() || lane.queue.size() < capacity; });
      } else {
        lane.queue.pop_front();
        ++lane.stats.dropped_full;
      }
    }
    if (owner_->stopping_.load()) return false;
    LiveSensorSource::Item item;
    item.t_ns = core::TimestampOf(sample);
    item.queued_ns = robot::SteadyNow_ns();
    if (lane.producer->timestamps() == LiveTimestamps::kSender && !lane.producer->block_when_full()) {
      if (lane.has_clock) {
        // In doubles: a hostile stamp may be anywhere in the int64 range.
        const double expected_ns = static_cast<double>(lane.clock_t_ns) +
                                   static_cast<double>(item.queued_ns - lane.clock_steady_ns);
        if (std::abs(static_cast<double>(item.t_ns) - expected_ns) >
            owner_->options_.max_sender_clock_offset_s * 1e9) {
          ++lane.stats.off_clock;
          LOG_EVERY_N(WARNING, 100) << lane.producer->name() << ": sample stamped " << item.t_ns
                                    << " ns is more than " << owner_->options_.max_sender_clock_offset_s
                                    << " s off the stream's clock; dropped";
          return true;
        }
      }
      lane.has_clock = true;
      lane.clock_t_ns = item.t_ns;
      lane.clock_steady_ns = item.queued_ns;
    }
    item.rank = TieRank(sample);
    item.sample = std::move(sample);
    if (item.rank < 2 && !owner_->inertial_seen_) {
      owner_->inertial_seen_ = true;
      owner_->start_camera_.notify_all();
    }
    lane.last_pushed_ns = lane.has_last ? std::max(lane.last_pushed_ns, item.t_ns) : item.t_ns;
    lane.last_push_steady_ns = item.queued_ns;
    lane.has_last = true;
    ++lane.stats.received;
    lane.queue.push_back(std::move(item));
  }
  owner_->data_ready_.notify_all();
  return true;
}

void SampleSink::PushError(const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(owner_->mutex_);
    LiveSensorSource::Lane& lane = *owner_->lanes_[index_];
    LiveSensorSource::Item item;
    item.error = message;
    item.queued_ns = robot::SteadyNow_ns();
    ++lane.stats.errors;
    lane.queue.push_back(std::move(item));
  }
  owner_->data_ready_.notify_all();
}

// ---------------------------------------------------------------------------------------------
// LiveSensorSource

LiveSensorSource::LiveSensorSource(std::vector<std::unique_ptr<LiveProducer>> producers,
                                   const LiveMergeOptions& options)
    : options_(options) {
  Validate(options_);
  if (producers.empty()) throw core::Error("live sources: none given");
  for (std::unique_ptr<LiveProducer>& p : producers) {
    if (!p) throw core::Error("live sources: a null producer");
    auto lane = std::make_unique<Lane>();
    lane->stats.name = p->name();
    lane->producer = std::move(p);
    lanes_.push_back(std::move(lane));
  }
  started_ns_ = robot::SteadyNow_ns();
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    lanes_[i]->thread = std::thread([this, i] { RunLane(static_cast<int>(i)); });
  }
}

LiveSensorSource::~LiveSensorSource() { Stop(); }

void LiveSensorSource::RunLane(int index) {
  Lane& lane = *lanes_[index];
  if (lane.producer->is_camera() && options_.start_camera_with_inertial) {
    std::unique_lock<std::mutex> lock(mutex_);
    start_camera_.wait(lock, [this] { return stopping_.load() || inertial_seen_; });
  }
  SampleSink sink(this, index);
  if (!stopping_.load()) {
    try {
      lane.producer->Run(&sink);
    } catch (const std::exception& e) {
      sink.PushError(lane.producer->name() + ": " + e.what());
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lane.ended = true;
    lane.marked = false;
    lane.stats.ended = true;
  }
  LOG(INFO) << lane.producer->name() << ": stream ended";
  data_ready_.notify_all();
}

void LiveSensorSource::Stop() {
  stopping_.store(true);
  {
    std::lock_guard<std::mutex> lock(mutex_);  // no waiter can miss the flag
  }
  data_ready_.notify_all();
  room_ready_.notify_all();
  start_camera_.notify_all();
  std::lock_guard<std::mutex> join_lock(join_mutex_);
  for (auto& lane : lanes_) {
    if (lane->thread.joinable()) lane->thread.join();
  }
}

core::Timestamp_ns LiveSensorSource::LowWatermark(const Lane& lane, core::Timestamp_ns now_ns) const {
  if (lane.ended) return kForever;
  if (lane.producer->timestamps() == LiveTimestamps::kArrival) {
    return (lane.marked ? lane.mark_ns : now_ns) - lane.producer->latency_ns();
  }
  return lane.has_last ? lane.last_pushed_ns : kNever;
}

int LiveSensorSource::ReleasableLane(core::Timestamp_ns now_ns, bool* any_pending) const {
  *any_pending = false;
  int best = -1;
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    const Lane& lane = *lanes_[i];
    if (lane.queue.empty()) continue;
    const Item& head = lane.queue.front();
    if (!head.error.empty()) return static_cast<int>(i);  // errors go at once
    if (best < 0) {
      best = static_cast<int>(i);
      continue;
    }
    const Item& b = lanes_[best]->queue.front();
    if (head.t_ns < b.t_ns || (head.t_ns == b.t_ns && head.rank < b.rank)) best = static_cast<int>(i);
  }
  if (best < 0) return -1;
  *any_pending = true;
  const Item& candidate = lanes_[best]->queue.front();
  for (std::size_t j = 0; j < lanes_.size(); ++j) {
    const Lane& lane = *lanes_[j];
    if (static_cast<int>(j) == best || !lane.queue.empty()) continue;  // heads are all later
    const core::Timestamp_ns watermark = LowWatermark(lane, now_ns);
    const bool may_precede = watermark < candidate.t_ns || (watermark == candidate.t_ns && candidate.rank > 0);
    if (!may_precede) continue;
    const bool started = lane.has_last || now_ns - started_ns_ >= Nanoseconds(options_.startup_wait_s).count();
    // Held since it was queued, or since this lane last pushed, whichever is later: a lane
    // that keeps delivering is not silent, however far ahead the candidate's source has read
    // (a video file read faster than a real-time sender, both sender-stamped).
    const core::Timestamp_ns held_ns = now_ns - std::max(candidate.queued_ns, lane.has_last ? lane.last_push_steady_ns : 0);
    if (started && held_ns >= Nanoseconds(options_.max_hold_s).count()) continue;  // waited long enough
    return -1;
  }
  return best;
}

bool LiveSensorSource::AllEnded() const {
  for (const auto& lane : lanes_) {
    if (!lane->ended || !lane->queue.empty()) return false;
  }
  return true;
}

bool LiveSensorSource::Next(core::SensorSample* out) {
  for (;;) {
    const Poll poll = NextFor(out, std::numeric_limits<double>::infinity());
    if (poll == Poll::kSample) return true;
    if (poll == Poll::kEnd) return false;
  }
}

LiveSensorSource::Poll LiveSensorSource::NextFor(core::SensorSample* out, double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const bool bounded = std::isfinite(timeout_s);
  const Clock::time_point deadline = bounded ? Clock::now() + Nanoseconds(std::max(0.0, timeout_s)) : Clock::time_point::max();
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (stopping_.load()) return Poll::kEnd;
    bool any_pending = false;
    const int lane_index = ReleasableLane(robot::SteadyNow_ns(), &any_pending);
    if (lane_index >= 0) {
      Lane& lane = *lanes_[lane_index];
      Item item = std::move(lane.queue.front());
      lane.queue.pop_front();
      room_ready_.notify_all();
      if (!item.error.empty()) {
        lock.unlock();
        throw core::Error(item.error);
      }
      if (has_delivered_ && item.t_ns < last_delivered_ns_) {
        ++lane.stats.late;
        LOG_EVERY_N(WARNING, 100) << lane.producer->name() << ": sample at " << item.t_ns
                                  << " ns arrived after one at " << last_delivered_ns_ << " ns; dropped (late)";
        continue;
      }
      has_delivered_ = true;
      last_delivered_ns_ = item.t_ns;
      ++lane.stats.delivered;
      *out = std::move(item.sample);
      return Poll::kSample;
    }
    if (AllEnded()) return Poll::kEnd;
    if (bounded && Clock::now() >= deadline) return Poll::kTimeout;
    // A held sample is released by the clock (arrival watermarks, hold times): look again
    // soon. Otherwise only a push (or an end) can change anything.
    Clock::time_point wake = deadline;
    if (any_pending) wake = std::min(wake, Clock::now() + Nanoseconds(options_.poll_period_s));
    if (wake == Clock::time_point::max()) {
      data_ready_.wait(lock);
    } else {
      data_ready_.wait_until(lock, wake);
    }
  }
}

void LiveSensorSource::ReceivedAhead(core::Timestamp_ns from_ns, core::Timestamp_ns to_ns,
                                     std::vector<core::SensorSample>* out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& lane : lanes_) {
    for (const Item& item : lane->queue) {
      if (!item.error.empty() || std::holds_alternative<core::CameraFrame>(item.sample)) continue;
      if (item.t_ns > to_ns) break;  // a source's queue is in its time order
      if (item.t_ns >= from_ns) out->push_back(item.sample);
    }
  }
  // In the order the merge will deliver them (by stamp, ties as TieRank).
  std::stable_sort(out->begin(), out->end(), [](const core::SensorSample& a, const core::SensorSample& b) {
    const core::Timestamp_ns ta = core::TimestampOf(a), tb = core::TimestampOf(b);
    return ta < tb || (ta == tb && TieRank(a) < TieRank(b));
  });
}

std::vector<LiveSourceStats> LiveSensorSource::Stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<LiveSourceStats> stats;
  for (const auto& lane : lanes_) stats.push_back(lane->stats);
  return stats;
}

}  // namespace mimic::tools
