#include "tools/simulate/random_scenario.h"

#include "core/error.h"
#include "tools/simulate/random.h"
#include "tools/simulate/random_walk.h"

namespace mimic::tools::simulate {

namespace {


Eigen::Vector3d DrawVector(Rng& rng, const Interval& i) {
  const double x = DrawIn(rng, i);
  const double y = DrawIn(rng, i);
  return {x, y, DrawIn(rng, i)};
}


}  // namespace

Scenario DrawScenario(const RandomOptions& options, std::uint64_t seed, const std::string& source) {
  Scenario s;
  s.file = source;
  s.seed = seed;
  s.camera = options.camera;
  s.scene = DrawScene(options, seed);

  Rng render_rng(PartSeed(seed, RandomScenarioPart::kRender));
  s.render.noise_sigma_grey = DrawIn(render_rng, options.render.noise_sigma_grey);
  s.render.exposure_s = DrawIn(render_rng, options.render.exposure_s);

  Rng sensor_rng(PartSeed(seed, RandomScenarioPart::kSensors));
  s.inertial_unit.imu.initial_gyro_bias_S_radps = DrawVector(sensor_rng, options.sensors.gyro_bias_radps);
  s.inertial_unit.imu.initial_accel_bias_S_mps2 = DrawVector(sensor_rng, options.sensors.accel_bias_mps2);
  s.inertial_unit.orientation.yaw_offset_O_rad = DrawIn(sensor_rng, options.sensors.yaw_offset_O_rad);

  RandomWalk walk = DrawWalk(options.walk, s.scene, s.camera.rate_hz, PartSeed(seed, RandomScenarioPart::kWalk));
  if (walk.motion.waypoints.empty()) throw core::Error(source + ": random: the walk has no waypoint");
  s.duration_s = walk.duration_s;
  s.motion = std::move(walk.motion);
  s.markers = std::move(walk.markers);
  return s;
}

}  // namespace mimic::tools::simulate
