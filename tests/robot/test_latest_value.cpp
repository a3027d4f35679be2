// The wait-free latest-value mailbox between the estimator and the link's I/O thread, and the
// latency statistics the link reports.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "robot/latency_recorder.h"
#include "robot/latest_value.h"

namespace mimic::robot {
namespace {

TEST(LatestValue, ReadsTheNewestValueOnce) {
  LatestValue<int> box;
  int v = 0;
  EXPECT_FALSE(box.Read(&v));
  EXPECT_FALSE(box.Write(1));
  EXPECT_TRUE(box.Write(2));  // replaced 1, which was never read
  EXPECT_TRUE(box.Read(&v));
  EXPECT_EQ(v, 2);
  EXPECT_FALSE(box.Read(&v));  // nothing new
  EXPECT_FALSE(box.Write(3));
  EXPECT_TRUE(box.Read(&v));
  EXPECT_EQ(v, 3);
}

TEST(LatestValue, AConcurrentReaderSeesWholeValuesInOrder) {
  // Each value is written whole (a pair that must agree); the reader must never see a torn one,
  // nor an older one after a newer.
  struct Pair {
    long a = 0;
    long b = 0;
  };
  LatestValue<Pair> box;
  constexpr long kWrites = 200000;
  std::atomic<bool> done{false};
  long last_seen = 0;
  long torn = 0;
  long backwards = 0;
  long reads = 0;
  std::thread reader([&] {
    while (true) {
      const bool finished = done.load();  // before the Read: a failed Read then means the end
      Pair p;
      if (box.Read(&p)) {
        ++reads;
        if (p.a != -p.b) ++torn;
        if (p.a < last_seen) ++backwards;
        last_seen = p.a;
      } else if (finished) {
        break;
      }
    }
  });
  for (long i = 1; i <= kWrites; ++i) box.Write(Pair{i, -i});
  done.store(true);
  reader.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_GT(reads, 0);
  EXPECT_EQ(last_seen, kWrites);  // the last value always arrives
}

TEST(LatencyRecorder, SummarizesTheWindowAndKeepsTheMaximum) {
  LatencyRecorder r(4);
  EXPECT_EQ(r.Summary().count, 0);
  for (int ms : {1, 2, 3, 4, 100, 5, 6, 7}) r.Add(ms * 1000000LL);
  const LatencySummary s = r.Summary();
  EXPECT_EQ(s.count, 8);
  // The window holds the last four: 100, 5, 6, 7.
  EXPECT_DOUBLE_EQ(s.mean_ms, 29.5);
  EXPECT_DOUBLE_EQ(s.p50_ms, 6.0);
  EXPECT_DOUBLE_EQ(s.p99_ms, 100.0);
  EXPECT_DOUBLE_EQ(s.max_ms, 100.0);
  LatencyRecorder old(4);
  for (int ms : {100, 1, 2, 3, 4}) old.Add(ms * 1000000LL);
  EXPECT_DOUBLE_EQ(old.Summary().p99_ms, 4.0);    // the window forgot it ...
  EXPECT_DOUBLE_EQ(old.Summary().max_ms, 100.0);  // ... the maximum does not
}

}  // namespace
}  // namespace mimic::robot
