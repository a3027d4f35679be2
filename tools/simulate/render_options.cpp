#include "tools/simulate/render_options.h"

namespace mimic::tools::simulate {

namespace {
constexpr int kMaxSubframes = 1024;
constexpr double kMaxExposure_s = 1.0;
constexpr double kMaxNoise_grey = 255.0;
}  // namespace

RenderOptions LoadRenderOptions(const core::ConfigNode& node) {
  using core::Range;
  RenderOptions r;
  r.samples_per_pixel = node.GetInt("samples_per_pixel", r.samples_per_pixel);
  if (r.samples_per_pixel != 1 && r.samples_per_pixel != 4 && r.samples_per_pixel != 16) {
    node.Fail("samples_per_pixel", "must be 1, 4 or 16");
  }
  r.exposure_s = node.GetDouble("exposure_s", r.exposure_s, Range::Between(0.0, kMaxExposure_s));
  r.blur_max_step_px = node.GetDouble("blur_max_step_px", r.blur_max_step_px, Range::Positive());
  r.blur_max_subframes = node.GetInt("blur_max_subframes", r.blur_max_subframes,
                                     Range::Between(1, kMaxSubframes));
  r.noise_sigma_grey = node.GetDouble("noise_sigma_grey", r.noise_sigma_grey,
                                      Range::Between(0.0, kMaxNoise_grey));
  return r;
}

}  // namespace mimic::tools::simulate
