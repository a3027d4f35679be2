// The config layer (core/config.h over core/yaml_tree.h, where every YAML file of mimic goes
// through: configs, scenarios, sensor.yaml, markers.yaml) and the loaders that need no
// estimator: a camera, an inertial and an orientation sensor.yaml, a marker map, the robot's
// policy (paper.yaml's `robot:`) and mimic_robot_sim's config. Each getter of a section under
// test is reached; the remaining sections of a real config call the same getters.

#include "core/camera_calibration.h"
#include "core/config.h"
#include "core/markers.h"
#include "core/sensor_calibration.h"
#include "robot/policy_options.h"
#include "tests/fuzz/fuzz_input.h"
#include "tools/robot_sim/sim_options.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mimic;
  const std::string path = fuzz::WriteScratch("config.yaml", fuzz::AsText(data, size));
  fuzz::Expect([&] {
    const core::ConfigFile file = core::ConfigFile::Open(path);
    const core::ConfigNode root = file.Root();
    fuzz::Expect([&] { core::LoadCameraCalibration(root); });
    fuzz::Expect([&] { core::LoadInertialCalibration(root); });
    fuzz::Expect([&] { core::LoadOrientationCalibration(root); });
    fuzz::Expect([&] { robot::LoadPolicyOptions(root.Section("robot")); });
    fuzz::Expect([&] { file.CheckAllKeysUsed(); });
  });
  fuzz::Expect([&] { core::LoadMarkerMap(path); });
  fuzz::Expect([&] { tools::robot_sim::LoadRobotSimConfig(path); });
  return 0;
}
