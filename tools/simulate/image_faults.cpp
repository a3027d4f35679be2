#include "tools/simulate/image_faults.h"

#include <algorithm>
#include <string>

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

// A gain of more than 16 saturates every pixel but the darkest: not an exposure step.
constexpr double kMaxGain = 16.0;
// The run's durations are at most an hour (scenario.cpp); a fault's times are checked
// against the run itself.
constexpr double kMaxTime_s = 3600.0;

// The level of (0, 1]: exclusive at 0, which Range cannot say.
double GetLevel(const ConfigNode& node, const char* key, double default_value) {
  const double level = node.GetDouble(key, default_value);
  if (!(level > 0.0 && level <= 1.0)) {
    node.Fail(key, "value " + std::to_string(level) + " must be in (0, 1]: a fraction of the radiance");
  }
  return level;
}

LightChangeOptions LoadLightChange(const ConfigNode& node) {
  LightChangeOptions l;
  l.start_s = node.GetDouble("start_s", l.start_s, Range::Between(0.0, kMaxTime_s));
  l.ramp_s = node.GetDouble("ramp_s", l.ramp_s, Range::Between(0.0, kMaxTime_s));
  l.hold_s = node.GetDouble("hold_s", l.hold_s, Range::Between(0.0, kMaxTime_s));
  l.level = GetLevel(node, "level", l.level);
  return l;
}

ExposureStepOptions LoadExposureStep(const ConfigNode& node) {
  ExposureStepOptions e;
  e.t_s = node.GetDouble("t_s", e.t_s, Range::Between(0.0, kMaxTime_s));
  e.gain = node.GetDouble("gain", e.gain, Range::Between(0.0, kMaxGain));
  if (!(e.gain > 0.0)) node.Fail("gain", "must be positive");
  return e;
}

LensCoverOptions LoadLensCover(const ConfigNode& node) {
  LensCoverOptions c;
  c.start_s = node.GetDouble("start_s", c.start_s, Range::Between(0.0, kMaxTime_s));
  c.duration_s = node.GetDouble("duration_s", c.duration_s, Range::Between(0.0, kMaxTime_s));
  c.transmission = node.GetDouble("transmission", c.transmission, Range::Between(0.0, 1.0));
  if (!(c.transmission < 1.0)) node.Fail("transmission", "must be below 1 (1 is an uncovered lens)");
  return c;
}

// The light level at t: 1, a linear ramp to `level`, the hold, a ramp back, 1.
double LightLevel(const LightChangeOptions& l, double t_s) {
  if (!l.enabled() || t_s < l.start_s || t_s >= l.end_s()) return 1.0;
  const double since_s = t_s - l.start_s;
  const double until_s = l.end_s() - t_s;
  const double ramp_fraction = l.ramp_s > 0.0 ? std::min(1.0, std::min(since_s, until_s) / l.ramp_s) : 1.0;
  return 1.0 + ramp_fraction * (l.level - 1.0);
}

}  // namespace

ImageFaultOptions LoadImageFaultOptions(const ConfigNode& faults) {
  ImageFaultOptions f;
  if (faults.Has("light_change")) f.light_change = LoadLightChange(faults.Section("light_change"));
  if (faults.Has("exposure_step")) f.exposure_step = LoadExposureStep(faults.Section("exposure_step"));
  if (faults.Has("lens_cover")) f.lens_cover = LoadLensCover(faults.Section("lens_cover"));
  return f;
}

double RadianceScale(const ImageFaultOptions& faults, double t_s) {
  const LensCoverOptions& c = faults.lens_cover;
  const bool covered = c.enabled() && t_s >= c.start_s && t_s < c.end_s();
  return LightLevel(faults.light_change, t_s) * (covered ? c.transmission : 1.0);
}

double CameraGain(const ImageFaultOptions& faults, double t_s) {
  const ExposureStepOptions& e = faults.exposure_step;
  return e.enabled() && t_s >= e.t_s ? e.gain : 1.0;
}

}  // namespace mimic::tools::simulate
