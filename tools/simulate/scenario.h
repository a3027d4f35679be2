#pragma once
// A scenario file (configs/scenarios/*.yaml): everything one simulated dataset needs — the
// scene, the camera and how it renders, the user's motion, the inertial unit, the ground
// truth, the markers and any injected faults (calibration faults and fault scenes). Loaded and
// validated once; docs/simulator.md lists every key.

#include <cstdint>
#include <string>

#include "core/camera_calibration.h"
#include "tools/simulate/fault_options.h"
#include "tools/simulate/marker_options.h"
#include "tools/simulate/motion_options.h"
#include "tools/simulate/random_options.h"
#include "tools/simulate/render_options.h"
#include "tools/simulate/scene_options.h"
#include "tools/simulate/sensor_options.h"

namespace mimic::tools::simulate {

struct Scenario {
  std::string file;
  std::uint64_t seed = 1;    // the default seed; the tool's --seed replaces it
  double duration_s = 0.0;   // streams run from t = 0 to duration_s
  double gravity_mps2 = 9.81;  // g^W = (0, -gravity, 0)
  // The interface camera in EuRoC's cam0/sensor.yaml keys; its frame is I (T_BS identity).
  core::CameraCalibration camera;
  RenderOptions render;
  SceneOptions scene;
  MotionOptions motion;
  InertialUnitOptions inertial_unit;
  GroundTruthOptions ground_truth;
  MarkerOptions markers;
  // Calibration faults the dataset does not record, and fault scenes (none by default).
  FaultOptions faults;
  // True when the file held a `random:` section and everything else was drawn from it
  // (random_scenario.h).
  bool drawn = false;
};

// Reads and validates the scenario; throws core::Error naming the file and the key on an
// unknown key, a wrong type, a value out of range, or a scenario that contradicts itself (the
// user leaving the room, a marker event where the interface is not over its marker, a fault
// outside the run or an occluder walking into a wall, a box or the user).
//
// A file with a `random:` section holds only `seed`, `random` and optionally `camera`: the
// rest is drawn from the section's ranges with `draw_seed` (-1: the file's `seed`), and
// `drawn` is set. The drawn scenario is checked as a file is once it is written out and read
// back (mimic_simulate does so before rendering).
Scenario LoadScenario(const std::string& path, std::int64_t draw_seed = -1);

}  // namespace mimic::tools::simulate
