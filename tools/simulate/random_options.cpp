#include "tools/simulate/random_options.h"

#include <cmath>

#include "tools/simulate/config_util.h"
#include "tools/simulate/scene_options.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

constexpr int kIntervalSize = 2;
constexpr int kMaxCount = 100;
constexpr int kMaxAttempts = 100000;
constexpr double kMaxRoom_m = 30.0;
constexpr double kMaxBox_m = 5.0;
constexpr double kMaxHold_s = 60.0;
// Between the screen (with its bezel) and the ceiling or floor, at least this much wall.
constexpr double kMinWallAroundScreen_m = 0.05;

// `key: [min, max]` inside `limits` (both ends), min <= max; `scale` converts the file's unit
// (degrees) to the struct's (radians).
Interval GetInterval(const ConfigNode& node, const std::string& key, const Interval& default_value,
                     Range limits, double scale = 1.0) {
  if (!node.Has(key)) return default_value;
  const Eigen::VectorXd v = node.RequireVector(key, kIntervalSize, limits);
  if (!(v[0] <= v[1])) node.Fail(key, "expected [min, max] with min <= max");
  return {v[0] * scale, v[1] * scale};
}

Interval GetDegreesInterval(const ConfigNode& node, const std::string& key, const Interval& default_rad,
                            Range limits_deg) {
  if (!node.Has(key)) return default_rad;
  return GetInterval(node, key, {default_rad.min / kRadiansPerDegree, default_rad.max / kRadiansPerDegree},
                     limits_deg, kRadiansPerDegree);
}

// An interval of whole numbers.
Interval GetCountInterval(const ConfigNode& node, const std::string& key, const Interval& default_value) {
  const Interval i = GetInterval(node, key, default_value, Range::Between(0, kMaxCount));
  if (i.min != std::floor(i.min) || i.max != std::floor(i.max)) node.Fail(key, "expected whole numbers");
  return i;
}

RandomRoomRanges LoadRoom(const ConfigNode& node) {
  RandomRoomRanges r;
  r.width_m = GetInterval(node, "width_m", r.width_m, Range::Between(2.0, kMaxRoom_m));
  r.length_m = GetInterval(node, "length_m", r.length_m, Range::Between(2.0, kMaxRoom_m));
  r.height_m = GetInterval(node, "height_m", r.height_m, Range::Between(1.5, kMaxRoom_m));
  r.start_height_m = GetInterval(node, "start_height_m", r.start_height_m, Range::Between(0.5, kMaxRoom_m));
  r.left_fraction = GetInterval(node, "left_fraction", r.left_fraction, Range::Between(0.0, 1.0));
  // The screen (at the start's height, centred on x = 0) must fit on the front wall in every
  // room the ranges allow.
  const ScreenOptions screen;
  const double half_w = 0.5 * screen.width_m + screen.bezel_m + kMinWallAroundScreen_m;
  const double half_h = 0.5 * screen.height_m + screen.bezel_m + kMinWallAroundScreen_m;
  if (r.start_height_m.min < half_h || r.height_m.min - r.start_height_m.max < half_h) {
    node.Fail("start_height_m", "the screen (" + std::to_string(half_h) +
                                    " m above and below the start's height) must fit between floor and ceiling");
  }
  if (r.left_fraction.min * r.width_m.min < half_w || (1.0 - r.left_fraction.max) * r.width_m.min < half_w) {
    node.Fail("left_fraction", "the screen (" + std::to_string(half_w) +
                                   " m either side of x = 0) must fit on the front wall");
  }
  return r;
}

RandomTextureRanges LoadTexture(const ConfigNode& node) {
  RandomTextureRanges t;
  const Range limits = Range::Between(0.0, 10.0);
  t.rectangles_scale = GetInterval(node, "rectangles_scale", t.rectangles_scale, limits);
  t.discs_scale = GetInterval(node, "discs_scale", t.discs_scale, limits);
  t.checkers_scale = GetInterval(node, "checkers_scale", t.checkers_scale, limits);
  return t;
}

RandomLightingRanges LoadLighting(const ConfigNode& node) {
  RandomLightingRanges l;
  l.ambient = GetInterval(node, "ambient", l.ambient, Range::Between(0.0, 2.0));
  l.diffuse = GetInterval(node, "diffuse", l.diffuse, Range::Between(0.0, 2.0));
  l.azimuth_rad = GetDegreesInterval(node, "azimuth_deg", l.azimuth_rad, Range::Between(-360.0, 360.0));
  l.elevation_rad = GetDegreesInterval(node, "elevation_deg", l.elevation_rad, Range::Between(0.0, 90.0));
  return l;
}

RandomRenderRanges LoadRender(const ConfigNode& node) {
  RandomRenderRanges r;
  r.noise_sigma_grey = GetInterval(node, "noise_sigma_grey", r.noise_sigma_grey, Range::Between(0.0, 50.0));
  r.exposure_s = GetInterval(node, "exposure_s", r.exposure_s, Range::Between(0.0, 0.1));
  return r;
}

RandomSensorRanges LoadSensors(const ConfigNode& node) {
  RandomSensorRanges s;
  s.gyro_bias_radps = GetInterval(node, "gyro_bias_radps", s.gyro_bias_radps, Range::Between(-0.1, 0.1));
  s.accel_bias_mps2 = GetInterval(node, "accel_bias_mps2", s.accel_bias_mps2, Range::Between(-1.0, 1.0));
  s.yaw_offset_O_rad = GetDegreesInterval(node, "yaw_offset_O_deg", s.yaw_offset_O_rad, Range::Between(-180.0, 180.0));
  return s;
}

RandomBoxRanges LoadBoxes(const ConfigNode& node) {
  RandomBoxRanges b;
  const Range size = Range::Between(0.01, kMaxBox_m);
  b.furniture_count = GetCountInterval(node, "furniture_count", b.furniture_count);
  b.furniture_width_m = GetInterval(node, "furniture_width_m", b.furniture_width_m, size);
  b.furniture_depth_m = GetInterval(node, "furniture_depth_m", b.furniture_depth_m, size);
  b.furniture_height_m = GetInterval(node, "furniture_height_m", b.furniture_height_m, size);
  b.clutter_count = GetCountInterval(node, "clutter_count", b.clutter_count);
  b.clutter_size_m = GetInterval(node, "clutter_size_m", b.clutter_size_m, size);
  b.clutter_height_m = GetInterval(node, "clutter_height_m", b.clutter_height_m, size);
  b.clutter_yaw_rad = GetDegreesInterval(node, "clutter_yaw_deg", b.clutter_yaw_rad, Range::Between(-180.0, 180.0));
  b.grey = GetInterval(node, "grey", b.grey, Range::Between(0.0, 255.0));
  b.start_keepout_m = node.GetDouble("start_keepout_m", b.start_keepout_m, Range::AtLeast(0.0));
  b.screen_view_margin_m = node.GetDouble("screen_view_margin_m", b.screen_view_margin_m, Range::AtLeast(0.0));
  b.max_place_attempts = node.GetInt("max_place_attempts", b.max_place_attempts, Range::Between(1, kMaxAttempts));
  return b;
}

RandomWalkRanges LoadWalk(const ConfigNode& node) {
  RandomWalkRanges w;
  const Range hold = Range::Between(0.0, kMaxHold_s);
  w.duration_s = GetInterval(node, "duration_s", w.duration_s, Range::Between(1.0, 3600.0));
  w.bootstrap_hold_s = GetInterval(node, "bootstrap_hold_s", w.bootstrap_hold_s, hold);
  w.head_turn_rad = GetDegreesInterval(node, "head_turn_deg", w.head_turn_rad, Range::Between(-180.0, 180.0));
  w.pitch_rad = GetDegreesInterval(node, "pitch_deg", w.pitch_rad, Range::Between(-80.0, 80.0));
  w.walk_speed_mps = GetInterval(node, "walk_speed_mps", w.walk_speed_mps, Range::Between(0.05, 3.0));
  w.turn_rate_radps = GetDegreesInterval(node, "turn_rate_degps", w.turn_rate_radps, Range::Between(1.0, 720.0));
  w.pause_s = GetInterval(node, "pause_s", w.pause_s, hold);
  w.max_distance_m = node.GetDouble("max_distance_m", w.max_distance_m, Range::Positive());
  // The interface is worn up to ~0.2 m off the body axis and sways with the gait: the axis
  // needs at least this much room to keep the interface off the walls.
  w.wall_clearance_m = node.GetDouble("wall_clearance_m", w.wall_clearance_m, Range::Between(0.3, kMaxRoom_m));
  w.away_s = GetInterval(node, "away_s", w.away_s, hold);
  w.away_count = GetCountInterval(node, "away_count", w.away_count);
  w.away_spread_rad = GetDegreesInterval(node, "away_spread_deg", w.away_spread_rad, Range::Between(-90.0, 90.0));
  w.marker_count = GetCountInterval(node, "marker_count", w.marker_count);
  w.marker_hold_s = GetInterval(node, "marker_hold_s", w.marker_hold_s, Range::Between(0.5, kMaxHold_s));
  const Range weight = Range::AtLeast(0.0);
  w.look_weight = node.GetDouble("look_weight", w.look_weight, weight);
  w.walk_weight = node.GetDouble("walk_weight", w.walk_weight, weight);
  w.away_weight = node.GetDouble("away_weight", w.away_weight, weight);
  w.marker_weight = node.GetDouble("marker_weight", w.marker_weight, weight);
  if (!(w.look_weight + w.walk_weight > 0.0)) node.Fail("look_weight", "look_weight + walk_weight must be positive");
  w.min_move_s = node.GetDouble("min_move_s", w.min_move_s, Range::Between(0.1, kMaxHold_s));
  w.max_target_attempts = node.GetInt("max_target_attempts", w.max_target_attempts, Range::Between(1, kMaxAttempts));
  return w;
}

}  // namespace

core::CameraCalibration RandomOptions::PaperCamera() {
  core::CameraCalibration c;
  c.width_px = 320;
  c.height_px = 240;
  c.fu_px = 195.0;
  c.fv_px = 195.0;
  c.cu_px = 162.0;
  c.cv_px = 125.0;
  c.distortion = core::DistortionModel::kRadialTangential;
  c.radtan = Eigen::Vector4d(-0.1, 0.015, 0.0, 0.0);
  c.rate_hz = 30.0;
  return c;
}

RandomOptions LoadRandomOptions(const ConfigNode& node) {
  RandomOptions r;
  if (node.Has("room")) r.room = LoadRoom(node.Section("room"));
  if (node.Has("texture")) r.texture = LoadTexture(node.Section("texture"));
  if (node.Has("lighting")) r.lighting = LoadLighting(node.Section("lighting"));
  if (node.Has("render")) r.render = LoadRender(node.Section("render"));
  if (node.Has("sensors")) r.sensors = LoadSensors(node.Section("sensors"));
  if (node.Has("boxes")) r.boxes = LoadBoxes(node.Section("boxes"));
  if (node.Has("walk")) r.walk = LoadWalk(node.Section("walk"));
  return r;
}

}  // namespace mimic::tools::simulate
