#pragma once
// The configuration every estimator-running tool shares, read once from one YAML file
// (configs/paper.yaml and its siblings): each module's section is handed to that module's
// loader. A tool's own sections (mimic_teleop's `teleop:` and `view:`) are read by the tool
// itself through ToolSections; the other tools pass over them. Keys that no loader reads are
// rejected, so a misspelt key is an error rather than a silent default.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "backend/filter_options.h"
#include "backend/smoother/smoother_options.h"
#include "core/ahrs.h"
#include "core/camera_calibration.h"
#include "core/config.h"
#include "core/sensor_ranges.h"
#include "frontend/frontend_options.h"
#include "robot/policy_options.h"

namespace mimic::tools {

struct AppConfig {
  std::string file;
  // The camera; when absent the dataset's cam0/sensor.yaml is used.
  std::optional<core::CameraCalibration> camera;
  frontend::FrontendOptions frontend;
  backend::FilterOptions filter;
  robot::PolicyOptions robot;
  // The plausible inertial readings (`sensor_ranges:`): a dataset's and a live stream's.
  core::SensorRanges sensor_ranges;
  // The orientation sensor's stand-in, used where a dataset has no orient0/.
  core::AhrsOptions ahrs;
  // The sliding-window smoother (`smoother:`); its residual noises and sensor switches come
  // from `filter` (backend::smoother::WithFilterNoise): a tool that changes the filter's
  // sensors re-derives them in the same step.
  backend::smoother::SmootherOptions smoother;
  // mimic_refine's batch optimization over a whole run (`refine:`).
  backend::smoother::RefineOptions refine;
};

// The top-level sections that belong to one tool (mimic_teleop's `teleop:`, `view:` and `web:`): a tool
// that does not read them passes over them, and the tool they belong to validates them.
const std::vector<std::string>& ToolOwnedSections();

// A tool's own sections: their names (among ToolOwnedSections) and the reader, called with
// the root once the shared sections are read, before the check for unknown keys.
struct ToolSections {
  std::vector<std::string> names;
  std::function<void(const core::ConfigNode& root)> read;
};

// Throws core::Error naming the file and key on any problem.
AppConfig LoadAppConfig(const std::string& path, const ToolSections& tool = {});
// The same from an opened file, whose ConfigFile::Keys() then tell what every loader read (the
// defaults check of tests/tools/test_app_config.cpp).
AppConfig LoadAppConfig(const core::ConfigFile& file, const ToolSections& tool = {});

}  // namespace mimic::tools
