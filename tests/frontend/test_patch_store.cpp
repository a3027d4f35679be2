// The patch store: one prepared patch per feature id.

#include <gtest/gtest.h>

#include "frontend/patch_store.h"

namespace mimic::frontend {
namespace {

cv::Mat Patch(uchar base) {
  cv::Mat p(11, 11, CV_8UC1);
  for (int r = 0; r < 11; ++r) {
    for (int c = 0; c < 11; ++c) p.at<uchar>(r, c) = static_cast<uchar>(base + 7 * r + 3 * c);
  }
  return p;
}

TEST(PatchStore, AddGetRemove) {
  PatchStore store;
  cv::Mat original = Patch(10);
  store.Add(7, original);
  store.Add(9, Patch(50));
  EXPECT_EQ(store.size(), 2u);
  EXPECT_TRUE(store.Contains(7));
  EXPECT_FALSE(store.Contains(8));
  original.setTo(0);  // the store keeps its own copy
  EXPECT_EQ(cv::norm(store.Get(7).patch(), Patch(10), cv::NORM_INF), 0.0);
  EXPECT_EQ(store.Get(9).size_px(), 11);
  store.Remove(7);
  store.Remove(123);  // unknown: nothing happens
  EXPECT_FALSE(store.Contains(7));
  EXPECT_EQ(store.size(), 1u);
}

TEST(PatchStoreDeathTest, RejectsDuplicatesAndUnknownIds) {
  PatchStore store;
  store.Add(1, Patch(0));
  EXPECT_DEATH(store.Add(1, Patch(0)), "already has a patch");
  EXPECT_DEATH(store.Get(2), "no patch for feature 2");
  EXPECT_DEATH(store.Add(3, cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), "odd");
}

}  // namespace
}  // namespace mimic::frontend
