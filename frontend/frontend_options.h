#pragma once
// Options of the image side: detection, patches, active search, feature selection and depth
// initialization. Defaults are the paper's (Sec. III) and MonoSLAM's (SceneLib) values; the
// config file's `frontend:` section overrides them (configs/paper.yaml documents each key).

#include "core/config.h"

namespace mimic::frontend {

struct DetectionOptions {
  int patch_size_px = 11;               // side of the square patch saved at detection (odd)
  double min_eigenvalue = 1e-3;         // Shi-Tomasi quality: min eigenvalue / best in region
  int search_box_width_px = 80;         // region searched for a new corner (SceneLib: 80x60)
  int search_box_height_px = 60;
  int image_margin_px = 10;             // corners this close to the border are not taken
  int max_initializing_features = 2;    // partially initialized features tracked at once
};

struct MatchingOptions {
  double search_sigma = 3.0;            // search inside this many sigma of the innovation
  double max_normalized_ssd = 0.4;      // accept a match below this normalized SSD per pixel
  double min_patch_stddev = 10.0;       // grey levels; flatter candidates are not matched
  int max_search_area_px2 = 10000;      // ellipses larger than this are not searched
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
