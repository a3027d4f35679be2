#pragma once
// A latest-value mailbox between exactly one writer thread and one reader thread, wait-free on
// both sides (a triple buffer): the writer never waits for the reader, the reader never waits
// for the writer, and a value written before the reader took the previous one replaces it.
// This is how the estimator hands commands to the robot link's I/O thread: only the newest
// target of each kind matters, and the estimator must never wait on a lock the I/O thread holds
// (which could be descheduled while holding it).

#include <atomic>
#include <cstdint>

namespace mimic::robot {

template <typename T>
class LatestValue {
 public:
  // Writer thread only. True when an unread value was replaced.
  bool Write(const T& value) {
    buffers_[back_] = value;
    const std::uint8_t old_middle = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old_middle & kIndexMask;
    return (old_middle & kFresh) != 0;
  }

  // Reader thread only. True (and *value set) when a value was written since the last Read.
  bool Read(T* value) {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask;
    *value = buffers_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;  // the middle buffer holds an unread value

  // Three buffers: the writer's (back), the reader's (front), and the one between (middle),
  // which the two swap with theirs. Each buffer is touched by one thread at a time.
  T buffers_[3] = {};
  std::uint8_t back_ = 0;                // the writer's own
  std::atomic<std::uint8_t> middle_{1};  // shared: index, and kFresh
  std::uint8_t front_ = 2;               // the reader's own
};

}  // namespace mimic::robot
