#pragma once
// Shared by the tests of mimic_simulate's fault scenes (test_simulate_fault_scenes.cpp,
// test_simulate_occluder.cpp, test_simulate_image_faults.cpp, test_simulate_dropouts.cpp):
// the scenario files, a cheap way to render them, and image statistics.

#include <opencv2/core.hpp>
#include <string>

#include "tools/simulate/scenario.h"

namespace mimic::test {

// Tests run from the project root (tests/CMakeLists.txt).
inline constexpr char kFaultsClean[] = "configs/scenarios/faults_clean.yaml";
inline constexpr char kFaultsOccluder[] = "configs/scenarios/faults_occluder.yaml";
inline constexpr char kFaultsLights[] = "configs/scenarios/faults_lights.yaml";
inline constexpr char kFaultsCover[] = "configs/scenarios/faults_cover.yaml";
inline constexpr char kFaultsDropouts[] = "configs/scenarios/faults_dropouts.yaml";

// The scenario at `path`, rendered cheaply: one ray per pixel and no motion blur (these tests
// compare images of the same scene with and without a fault, not image quality).
inline tools::simulate::Scenario CheapRun(const std::string& path) {
  tools::simulate::Scenario s = tools::simulate::LoadScenario(path);
  s.render.samples_per_pixel = 1;
  s.render.exposure_s = 0.0;
  return s;
}

// The same scenario without its fault scenes (the calibration faults stay).
inline tools::simulate::Scenario WithoutSceneFaults(tools::simulate::Scenario s) {
  s.faults.occluder = {};
  s.faults.image = {};
  s.faults.dropouts = {};
  return s;
}

// Mean grey level of an 8-bit image.
inline double MeanGrey(const cv::Mat& image) { return cv::mean(image)[0]; }

}  // namespace mimic::test
