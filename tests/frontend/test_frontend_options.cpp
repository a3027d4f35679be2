// The frontend's options: the code's defaults are configs/paper.yaml's values, and wrong or
// inconsistent values are rejected by key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/config.h"
#include "core/error.h"
#include "frontend/frontend_options.h"
#include "tests/test_data.h"

namespace mimic::frontend {
namespace {

using ::testing::HasSubstr;

FrontendOptions LoadFile(const std::string& path) {
  const core::ConfigFile file = core::ConfigFile::Open(path);
  return LoadFrontendOptions(file.Root().Section("frontend"));
}

std::string ErrorLoading(const std::string& frontend_yaml) {
  test::ScopedTempDir dir("frontend_options");
  const std::string path = dir.Join("f.yaml");
  std::ofstream(path) << "%YAML:1.0\nfrontend:\n" << frontend_yaml;
  try {
    LoadFile(path);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(FrontendOptions, PaperFileHoldsTheDefaults) {
  const FrontendOptions paper = LoadFile("configs/paper.yaml");  // tests run from the root
  const FrontendOptions d;
  EXPECT_EQ(paper.detection.patch_size_px, d.detection.patch_size_px);
  EXPECT_EQ(paper.detection.min_eigenvalue_grey2, d.detection.min_eigenvalue_grey2);
  EXPECT_EQ(paper.detection.search_box_width_px, d.detection.search_box_width_px);
  EXPECT_EQ(paper.detection.search_box_height_px, d.detection.search_box_height_px);
  EXPECT_EQ(paper.detection.image_margin_px, d.detection.image_margin_px);
  EXPECT_EQ(paper.detection.feature_separation_px, d.detection.feature_separation_px);
  EXPECT_EQ(paper.detection.max_box_attempts, d.detection.max_box_attempts);
  EXPECT_EQ(paper.detection.refine_corner, d.detection.refine_corner);
  EXPECT_EQ(paper.detection.random_seed, d.detection.random_seed);
  EXPECT_EQ(paper.detection.max_initializing_features, d.detection.max_initializing_features);
  EXPECT_EQ(paper.matching.search_sigma, d.matching.search_sigma);
  EXPECT_EQ(paper.matching.max_normalized_ssd, d.matching.max_normalized_ssd);
  EXPECT_EQ(paper.matching.min_patch_stddev, d.matching.min_patch_stddev);
  EXPECT_EQ(paper.matching.max_search_area_px2, d.matching.max_search_area_px2);
  EXPECT_EQ(paper.matching.refine_subpixel, d.matching.refine_subpixel);
  EXPECT_EQ(paper.matching.warp_patches, d.matching.warp_patches);
  EXPECT_EQ(paper.matching.warp_region_size_px, d.matching.warp_region_size_px);
  EXPECT_EQ(paper.matching.warp_normal_rings, d.matching.warp_normal_rings);
  EXPECT_EQ(paper.matching.warp_normal_azimuths, d.matching.warp_normal_azimuths);
  EXPECT_DOUBLE_EQ(paper.matching.warp_normal_max_tilt_rad, d.matching.warp_normal_max_tilt_rad);
  // The paper matches the saved patch; configs/sensor_spec.yaml warps it.
  EXPECT_FALSE(d.matching.warp_patches);
  EXPECT_TRUE(LoadFile("configs/sensor_spec.yaml").matching.warp_patches);
  EXPECT_EQ(paper.selection.max_measured_per_frame, d.selection.max_measured_per_frame);
  EXPECT_EQ(paper.selection.min_visible_features, d.selection.min_visible_features);
  EXPECT_EQ(paper.depth_init.num_particles, d.depth_init.num_particles);
  EXPECT_EQ(paper.depth_init.min_depth_m, d.depth_init.min_depth_m);
  EXPECT_EQ(paper.depth_init.max_depth_m, d.depth_init.max_depth_m);
  EXPECT_EQ(paper.depth_init.max_std_over_mean, d.depth_init.max_std_over_mean);
  EXPECT_EQ(paper.depth_init.max_frames, d.depth_init.max_frames);
  EXPECT_EQ(paper.depth_init.prune_weight_ratio, d.depth_init.prune_weight_ratio);
  EXPECT_EQ(paper.depth_init.gate_sigma, d.depth_init.gate_sigma);
  // The paper's and MonoSLAM's numbers.
  EXPECT_EQ(d.detection.patch_size_px, 11);
  EXPECT_EQ(d.depth_init.num_particles, 100);
  EXPECT_EQ(d.selection.max_measured_per_frame, 10);
  EXPECT_EQ(d.selection.min_visible_features, 12);
  EXPECT_DOUBLE_EQ(d.matching.max_normalized_ssd, 0.4);
}

TEST(FrontendOptions, RejectsBadValuesByKey) {
  EXPECT_THAT(ErrorLoading("  detection:\n    patch_size_px: 10\n"), HasSubstr("frontend.detection.patch_size_px"));
  // The margin must leave room for the patch and its gradients.
  EXPECT_THAT(ErrorLoading("  detection:\n    image_margin_px: 5\n"), HasSubstr("frontend.detection.image_margin_px"));
  EXPECT_EQ(ErrorLoading("  detection:\n    image_margin_px: 6\n"), "");
  EXPECT_THAT(ErrorLoading("  detection:\n    search_box_width_px: 8\n"),
              HasSubstr("frontend.detection.search_box_width_px"));
  EXPECT_THAT(ErrorLoading("  matching:\n    max_normalized_ssd: 4.5\n"),
              HasSubstr("frontend.matching.max_normalized_ssd"));
  EXPECT_THAT(ErrorLoading("  matching:\n    refine_subpixel: 3\n"), HasSubstr("frontend.matching.refine_subpixel"));
  EXPECT_THAT(ErrorLoading("  depth_init:\n    prune_weight_ratio: 1.0\n"),
              HasSubstr("frontend.depth_init.prune_weight_ratio"));
  EXPECT_THAT(ErrorLoading("  depth_init:\n    min_depth_m: 6.0\n"), HasSubstr("frontend.depth_init.max_depth_m"));
  EXPECT_THAT(ErrorLoading("  selection:\n    max_measured_per_frame: 0\n"),
              HasSubstr("frontend.selection.max_measured_per_frame"));
  // A warp region smaller than the patch cannot hold even the unwarped template.
  EXPECT_THAT(ErrorLoading("  matching:\n    warp_patches: true\n    warp_region_size_px: 9\n"),
              HasSubstr("frontend.matching.warp_region_size_px"));
  EXPECT_EQ(ErrorLoading("  matching:\n    warp_region_size_px: 9\n"), "");  // unused without warping
  EXPECT_THAT(ErrorLoading("  matching:\n    warp_normal_max_tilt_deg: 90\n"),
              HasSubstr("frontend.matching.warp_normal_max_tilt_deg"));
  EXPECT_THAT(ErrorLoading("  matching:\n    warp_patches: true\n    warp_region_size_px: 32\n"),
              HasSubstr("frontend.matching.warp_region_size_px"));
  EXPECT_THAT(ErrorLoading("  matching:\n    warp_patches: true\n    warp_normal_max_tilt_deg: 0\n"),
              HasSubstr("frontend.matching.warp_normal_max_tilt_deg"));
  EXPECT_THAT(ErrorLoading("  matching:\n    warp_normal_azimuths: 0\n"),
              HasSubstr("frontend.matching.warp_normal_azimuths"));
}

}  // namespace
}  // namespace mimic::frontend
