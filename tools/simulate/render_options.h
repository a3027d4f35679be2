#pragma once
// How camera frames are rendered: anti-aliasing, motion blur and sensor noise. Read from the
// scenario's `render:` section; docs/simulator.md lists every key.

#include "core/config.h"

namespace mimic::tools::simulate {

struct RenderOptions {
  // Rays per pixel: 1 (the pixel centre), 4 (rotated grid) or 16 (4x4 grid).
  int samples_per_pixel = 4;
  // The shutter is open over [t - exposure/2, t + exposure/2] around the frame's timestamp
  // t; 0 renders the instant t (no blur).
  double exposure_s = 0.02;
  // Motion blur averages sub-frames spread evenly over the exposure, as many as it takes for
  // the image to move at most this far between two of them (the motion is measured on a grid
  // of scene points), capped at blur_max_subframes.
  double blur_max_step_px = 1.0;
  int blur_max_subframes = 32;
  // Additive Gaussian sensor noise (grey levels) before 8-bit quantization.
  double noise_sigma_grey = 2.0;
};

RenderOptions LoadRenderOptions(const core::ConfigNode& node);

}  // namespace mimic::tools::simulate
