#include "frontend/frontend_options.h"

namespace mimic::frontend {

using core::Range;

namespace {

DetectionOptions LoadDetection(const core::ConfigNode& node) {
  DetectionOptions o;
  o.patch_size_px = node.GetInt("patch_size_px", o.patch_size_px, Range::Between(3, 63));
  if (o.patch_size_px % 2 == 0) node.Fail("patch_size_px", "must be odd (the patch has a centre pixel)");
  o.min_eigenvalue = node.GetDouble("min_eigenvalue", o.min_eigenvalue, Range::Between(0.0, 1.0));
  o.search_box_width_px = node.GetInt("search_box_width_px", o.search_box_width_px, Range::AtLeast(o.patch_size_px));
  o.search_box_height_px = node.GetInt("search_box_height_px", o.search_box_height_px, Range::AtLeast(o.patch_size_px));
  o.image_margin_px = node.GetInt("image_margin_px", o.image_margin_px, Range::AtLeast(0));
  o.max_initializing_features =
      node.GetInt("max_initializing_features", o.max_initializing_features, Range::AtLeast(0));
  return o;
}

MatchingOptions LoadMatching(const core::ConfigNode& node) {
  MatchingOptions o;
  o.search_sigma = node.GetDouble("search_sigma", o.search_sigma, Range::Positive());
  o.max_normalized_ssd = node.GetDouble("max_normalized_ssd", o.max_normalized_ssd, Range::Positive());
  o.min_patch_stddev = node.GetDouble("min_patch_stddev", o.min_patch_stddev, Range::AtLeast(0.0));
  o.max_search_area_px2 = node.GetInt("max_search_area_px2", o.max_search_area_px2, Range::AtLeast(1));
  return o;
}

SelectionOptions LoadSelection(const core::ConfigNode& node) {
  SelectionOptions o;
  o.max_measured_per_frame = node.GetInt("max_measured_per_frame", o.max_measured_per_frame, Range::AtLeast(1));
  o.min_visible_features = node.GetInt("min_visible_features", o.min_visible_features, Range::AtLeast(0));
  return o;
}

DepthInitOptions LoadDepthInit(const core::ConfigNode& node) {
  DepthInitOptions o;
  o.num_particles = node.GetInt("num_particles", o.num_particles, Range::AtLeast(2));
  o.min_depth_m = node.GetDouble("min_depth_m", o.min_depth_m, Range::Positive());
  o.max_depth_m = node.GetDouble("max_depth_m", o.max_depth_m, Range::Positive());
  if (o.max_depth_m <= o.min_depth_m) node.Fail("max_depth_m", "must exceed min_depth_m");
  o.max_std_over_mean = node.GetDouble("max_std_over_mean", o.max_std_over_mean, Range::Positive());
  o.max_frames = node.GetInt("max_frames", o.max_frames, Range::AtLeast(1));
  return o;
}

}  // namespace

FrontendOptions LoadFrontendOptions(const core::ConfigNode& node) {
  FrontendOptions o;
  if (node.Has("detection")) o.detection = LoadDetection(node.Section("detection"));
  if (node.Has("matching")) o.matching = LoadMatching(node.Section("matching"));
  if (node.Has("selection")) o.selection = LoadSelection(node.Section("selection"));
  if (node.Has("depth_init")) o.depth_init = LoadDepthInit(node.Section("depth_init"));
  return o;
}

}  // namespace mimic::frontend
