#pragma once
// Options of the image side: detection, patches, active search, feature selection and depth
// initialization. Defaults are the paper's (Sec. III) and MonoSLAM's (SceneLib) values; the
// config file's `frontend:` section overrides them (configs/paper.yaml documents each key).
// docs/frontend.md defines every quantity these thresholds apply to.

#include "core/config.h"
#include "core/rotation.h"

namespace mimic::frontend {

struct DetectionOptions {
  int patch_size_px = 11;               // side of the square patch saved at detection (odd)
  // Shi-Tomasi quality: the smaller eigenvalue of the structure tensor averaged over the
  // patch, with central-difference gradients in grey levels per pixel, so (grey/px)^2.
  // SceneLib accepts a patch when the *summed* tensor over 11x11 px exceeds 20000, i.e.
  // 20000 / 121 = 165 for the mean.
  double min_eigenvalue_grey2 = 165.0;
  int search_box_width_px = 80;         // region searched for a new corner (SceneLib: 80x60)
  int search_box_height_px = 60;
  int image_margin_px = 10;             // corners this close to the border are not taken
  int feature_separation_px = 10;       // no predicted feature this close to the box (SceneLib)
  int max_box_attempts = 5;             // random boxes tried per call (SceneLib: 5)
  bool refine_corner = true;            // centre the patch on the sub-pixel corner (Foerstner)
  int random_seed = 0;                  // seed of the box placement, so runs are repeatable
  int max_initializing_features = 2;    // partially initialized features tracked at once
};

struct MatchingOptions {
  double search_sigma = 3.0;            // search inside this many sigma of the innovation
  // Accept the best candidate when its normalized SSD (mean squared difference of the two
  // zero-mean, unit-variance patches; 0 = identical, 2 = uncorrelated, 4 = inverted; equals
  // 2 (1 - ncc)) is at or below this. SceneLib's CORRTHRESH2 = 0.4, i.e. ncc >= 0.8.
  double max_normalized_ssd = 0.4;
  double min_patch_stddev = 10.0;       // grey levels; flatter (textureless) candidates skipped
  int max_search_area_px2 = 10000;      // ellipses larger than this are not searched
  bool refine_subpixel = true;          // parabola fit of the NSSD around the best pixel
  // Patch warping (frontend/patch_warp.h): match each mapped feature's patch in the shape the
  // predicted change of view gives it. Off by default: the paper matches the patch as saved.
  bool warp_patches = false;
  // Side of the detection image square kept around each new corner for warping (px, at least
  // patch_size_px). A view that shrinks the feature by more than (region − 1) / (patch − 1)
  // (3.2 at 33 / 11) needs pixels beyond it; such a frame matches the unwarped patch.
  int warp_region_size_px = 33;
  // The normal hypotheses of each warped patch (frontend/patch_normal.h): MonoSLAM's "faces
  // the detecting camera", plus warp_normal_rings cones around it up to warp_normal_max_tilt
  // (rad here; degrees in the config), each with warp_normal_azimuths directions. Rings 0:
  // MonoSLAM's assumption alone.
  int warp_normal_rings = 3;
  int warp_normal_azimuths = 8;
  // The config's default in its own unit (degrees): converting the radians back would give
  // 59.999999999999993, not paper.yaml's 60.0.
  static constexpr double kDefaultWarpNormalMaxTilt_deg = 60.0;
  double warp_normal_max_tilt_rad = kDefaultWarpNormalMaxTilt_deg * core::kRadiansPerDegree;
};

struct SelectionOptions {
  int max_measured_per_frame = 10;      // MonoSLAM measures about 10 features per frame
  int min_visible_features = 12;        // add features while fewer than this are visible
};

struct DepthInitOptions {
  int num_particles = 100;              // depth hypotheses along the ray (paper: 100)
  double min_depth_m = 0.5;             // uniform prior over [min, max] (paper: 0.5-5.0 m)
  double max_depth_m = 5.0;
  double max_std_over_mean = 0.3;       // promote when std/mean of depth falls below this
  int max_frames = 30;                  // abandon a feature not promoted within these frames
  // After each update, particles whose weight is below prune_weight_ratio / N (N particles
  // left) are dropped (SceneLib's prune_probability_threshold = 0.05).
  double prune_weight_ratio = 0.05;
  // A match farther than this many sigma (Mahalanobis, under each particle's S) from every
  // particle's prediction is inconsistent with the ray and is not applied.
  double gate_sigma = 3.0;
};

struct FrontendOptions {
  DetectionOptions detection;
  MatchingOptions matching;
  SelectionOptions selection;
  DepthInitOptions depth_init;
};

// Fills and validates the options from the `frontend:` section; throws core::Error naming the
// file and key on a wrong type, an out-of-range value or inconsistent values.
FrontendOptions LoadFrontendOptions(const core::ConfigNode& node);

}  // namespace mimic::frontend
