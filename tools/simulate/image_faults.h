#pragma once
// Faults of the light that reaches the images, the scenario's `faults.light_change`,
// `faults.exposure_step` and `faults.lens_cover` sections (docs/simulator.md):
//
// - light_change: the room's radiance (every surface, the occluder too) falls linearly from
//   1 to `level` over ramp_s from start_s, stays at `level` for hold_s, and rises back over
//   ramp_s: lights dimmed and brought back;
// - exposure_step: from t_s on, every frame is multiplied by `gain` (a camera's auto exposure
//   changing its gain in one step), before the sensor noise, which keeps its sigma;
// - lens_cover: from start_s for duration_s, only `transmission` of the radiance reaches the
//   sensor: a hand over the lens. The sensor noise stays on, so the frames are near black,
//   not zero.
//
// The light and the cover are evaluated at each sub-frame's instant, so they are integrated
// over the exposure as the motion is (renderer.h); the gain is the frame's, at its timestamp.
// The defaults change nothing.

#include "core/config.h"

namespace mimic::tools::simulate {

struct LightChangeOptions {
  double start_s = 0.0;  // the dimming begins [s]
  double ramp_s = 1.0;   // down, and again up [s]; 0: a step
  double hold_s = 3.0;   // at `level` [s]
  double level = 1.0;    // fraction of the radiance during the hold, in (0, 1]; 1: no change

  bool enabled() const { return level != 1.0; }
  double end_s() const { return start_s + 2.0 * ramp_s + hold_s; }
};

struct ExposureStepOptions {
  double t_s = 0.0;   // frames with their timestamp at or after this get the gain [s]
  double gain = 1.0;  // factor on the image; 1: no step

  bool enabled() const { return gain != 1.0; }
};

struct LensCoverOptions {
  double start_s = 0.0;
  double duration_s = 0.0;     // 0: the lens is never covered [s]
  double transmission = 0.02;  // fraction of the radiance that still reaches the sensor, [0, 1)

  bool enabled() const { return duration_s > 0.0; }
  double end_s() const { return start_s + duration_s; }
};

struct ImageFaultOptions {
  LightChangeOptions light_change;
  ExposureStepOptions exposure_step;
  LensCoverOptions lens_cover;

  bool Any() const { return light_change.enabled() || exposure_step.enabled() || lens_cover.enabled(); }
};

// Reads the three optional sections of `faults`; throws core::Error naming the file and key
// for an unknown key, a wrong type, a negative time or duration, a level outside (0, 1], a
// gain outside (0, 16] or a transmission outside [0, 1). That each lies inside the run is
// checked against the scenario (fault_checks.h).
ImageFaultOptions LoadImageFaultOptions(const core::ConfigNode& faults);

// The factor on the radiance reaching the sensor at t: the light level times the cover's
// transmission (1 without either).
double RadianceScale(const ImageFaultOptions& faults, double t_s);

// The gain of the frame stamped t.
double CameraGain(const ImageFaultOptions& faults, double t_s);

}  // namespace mimic::tools::simulate
