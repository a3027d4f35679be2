#include "frontend/frontend_options.h"

#include <string>

#include "frontend/nssd.h"
#include "frontend/patch_template.h"

namespace mimic::frontend {

using core::Range;

namespace {

// A patch needs a centre pixel and a ring around it to be a patch at all.
constexpr int kMinPatchSizePx = 3;
// A normal tilted 90° from the viewing ray is a plane seen edge on; 85° is the most a
// hypothesis may lean.
constexpr double kMaxNormalTiltDeg = 85.0;

DetectionOptions LoadDetection(const core::ConfigNode& node) {
  DetectionOptions o;
  o.patch_size_px = node.GetInt("patch_size_px", o.patch_size_px, Range::Between(kMinPatchSizePx, PatchTemplate::kMaxSizePx));
  if (o.patch_size_px % 2 == 0) node.Fail("patch_size_px", "must be odd (the patch has a centre pixel)");
  o.min_eigenvalue_grey2 =
      node.GetDouble("min_eigenvalue_grey2", o.min_eigenvalue_grey2, Range::AtLeast(0.0));
  o.search_box_width_px = node.GetInt("search_box_width_px", o.search_box_width_px, Range::AtLeast(o.patch_size_px));
  o.search_box_height_px = node.GetInt("search_box_height_px", o.search_box_height_px, Range::AtLeast(o.patch_size_px));
  // Gradients are central differences over the whole patch, so the patch and one more pixel
  // must lie inside the image.
  const int half_patch_px = o.patch_size_px / 2;
  o.image_margin_px = node.GetInt("image_margin_px", o.image_margin_px, Range::AtLeast(half_patch_px + 1));
  o.feature_separation_px =
      node.GetInt("feature_separation_px", o.feature_separation_px, Range::AtLeast(0));
  o.max_box_attempts = node.GetInt("max_box_attempts", o.max_box_attempts, Range::AtLeast(1));
  o.refine_corner = node.GetBool("refine_corner", o.refine_corner);
  o.random_seed = node.GetInt("random_seed", o.random_seed, Range::AtLeast(0));
  o.max_initializing_features =
      node.GetInt("max_initializing_features", o.max_initializing_features, Range::AtLeast(0));
  return o;
}

MatchingOptions LoadMatching(const core::ConfigNode& node) {
  MatchingOptions o;
  o.search_sigma = node.GetDouble("search_sigma", o.search_sigma, Range::Positive());
  o.max_normalized_ssd = node.GetDouble("max_normalized_ssd", o.max_normalized_ssd,
                                        Range::Between(0.0, kMaxNormalizedSsd));
  o.min_patch_stddev = node.GetDouble("min_patch_stddev", o.min_patch_stddev, Range::AtLeast(0.0));
  o.max_search_area_px2 = node.GetInt("max_search_area_px2", o.max_search_area_px2, Range::AtLeast(1));
  o.refine_subpixel = node.GetBool("refine_subpixel", o.refine_subpixel);
  o.warp_patches = node.GetBool("warp_patches", o.warp_patches);
  o.warp_region_size_px = node.GetInt("warp_region_size_px", o.warp_region_size_px, Range::AtLeast(kMinPatchSizePx));
  o.warp_normal_rings = node.GetInt("warp_normal_rings", o.warp_normal_rings, Range::AtLeast(0));
  o.warp_normal_azimuths = node.GetInt("warp_normal_azimuths", o.warp_normal_azimuths, Range::AtLeast(1));
  // Below 90°: every hypothesis must face the detecting camera.
  o.warp_normal_max_tilt_rad =
      core::kRadiansPerDegree * node.GetDouble("warp_normal_max_tilt_deg", MatchingOptions::kDefaultWarpNormalMaxTilt_deg,
                                               Range::Between(0.0, kMaxNormalTiltDeg));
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
  // Below 1 the heaviest particle always survives pruning (its weight is at least 1/N).
  o.prune_weight_ratio = node.GetDouble("prune_weight_ratio", o.prune_weight_ratio, Range::Between(0.0, 0.99));
  o.gate_sigma = node.GetDouble("gate_sigma", o.gate_sigma, Range::Positive());
  return o;
}

}  // namespace

FrontendOptions LoadFrontendOptions(const core::ConfigNode& node) {
  FrontendOptions o;
  if (node.Has("detection")) o.detection = LoadDetection(node.Section("detection"));
  if (node.Has("matching")) o.matching = LoadMatching(node.Section("matching"));
  if (node.Has("selection")) o.selection = LoadSelection(node.Section("selection"));
  if (node.Has("depth_init")) o.depth_init = LoadDepthInit(node.Section("depth_init"));
  // Warping is off by default, so with it on the config has a matching section.
  if (o.matching.warp_patches) {
    const MatchingOptions& m = o.matching;
    const core::ConfigNode matching = node.Section("matching");
    if (m.warp_region_size_px % 2 == 0) {
      matching.Fail("warp_region_size_px", "must be odd (the region is centred on the corner's pixel)");
    }
    if (m.warp_normal_rings > 0 && !(m.warp_normal_max_tilt_rad > 0.0)) {
      matching.Fail("warp_normal_max_tilt_deg",
                    "must be positive when warp_normal_rings > 0 (the rings would repeat the detection ray)");
    }
    if (m.warp_region_size_px < o.detection.patch_size_px) {
      matching.Fail("warp_region_size_px", "must be at least detection.patch_size_px (" +
                                               std::to_string(o.detection.patch_size_px) + ")");
    }
  }
  return o;
}

}  // namespace mimic::frontend
