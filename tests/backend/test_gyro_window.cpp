// The gyro's recent rates (backend/gyro_window.h): the mean over an interval, the nearest
// sample where none lies in it, and the span it keeps.

#include <gtest/gtest.h>

#include "backend/gyro_window.h"

namespace mimic::backend {
namespace {

constexpr core::Timestamp_ns kMs = 1000000;

TEST(GyroWindow, MeansTheSamplesInTheInterval) {
  GyroWindow window(0.1);
  EXPECT_FALSE(window.MeanRate(0, 10 * kMs).has_value());
  for (int k = 0; k <= 10; ++k) window.Add(k * 5 * kMs, Eigen::Vector3d(k, -k, 2.0 * k));
  int n = 0;
  // Samples at 20, 25, 30 ms: rates 4, 5, 6.
  const auto mean = window.MeanRate(20 * kMs, 30 * kMs, &n);
  ASSERT_TRUE(mean.has_value());
  EXPECT_EQ(n, 3);
  EXPECT_NEAR((*mean - Eigen::Vector3d(5.0, -5.0, 10.0)).norm(), 0.0, 1e-12);
  // None inside (21-24 ms): the nearest, 25 ms (rate 5), counted once.
  const auto nearest = window.MeanRate(24 * kMs, 24 * kMs + 500000, &n);
  ASSERT_TRUE(nearest.has_value());
  EXPECT_EQ(n, 1);
  EXPECT_NEAR((*nearest - Eigen::Vector3d(5.0, -5.0, 10.0)).norm(), 0.0, 1e-12);
}

TEST(GyroWindow, KeepsOnlyItsSpanAndIgnoresOutOfOrderSamples) {
  GyroWindow window(0.02);  // 20 ms
  for (int k = 0; k <= 10; ++k) window.Add(k * 5 * kMs, Eigen::Vector3d::Constant(k));
  int n = 0;
  // Kept: 30-50 ms (rates 6-10); everything older is gone.
  const auto all = window.MeanRate(0, 50 * kMs, &n);
  ASSERT_TRUE(all.has_value());
  EXPECT_EQ(n, 5);
  EXPECT_NEAR((*all)(0), 8.0, 1e-12);
  window.Add(40 * kMs, Eigen::Vector3d::Constant(100.0));  // older than the newest: dropped
  EXPECT_NEAR((*window.MeanRate(0, 50 * kMs))(0), 8.0, 1e-12);
}

}  // namespace
}  // namespace mimic::backend
