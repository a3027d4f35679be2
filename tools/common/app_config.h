#pragma once
// The whole configuration of a mimic run, read once from one YAML file (configs/paper.yaml
// and its siblings). Each module's section is handed to that module's loader; keys that no
// loader reads are rejected, so a misspelt key is an error rather than a silent default.

#include <optional>
#include <string>

#include "backend/filter_options.h"
#include "backend/smoother/smoother_options.h"
#include "core/config.h"
#include "core/ahrs.h"
#include "core/camera_calibration.h"
#include "frontend/frontend_options.h"
#include "robot/policy_options.h"
#include "tools/common/teleop_options.h"
#include "tools/common/view_options.h"

namespace mimic::tools {

struct AppConfig {
  std::string file;
  // The camera; when absent the dataset's cam0/sensor.yaml is used.
  std::optional<core::CameraCalibration> camera;
  frontend::FrontendOptions frontend;
  backend::FilterOptions filter;
  robot::PolicyOptions robot;
  // The orientation sensor's stand-in, used where a dataset has no orient0/.
  core::AhrsOptions ahrs;
  // The operator's view (`view:`): what it draws and, unless mimic_teleop's --view or
  // --headless --view_out override them, where it goes (sink none by default).
  OperatorViewOptions view;
  // The teleoperation loop's tunables (the `teleop:` section).
  TeleopLoopOptions teleop;
  // The sliding-window smoother (`smoother:`); its residual noises come from `filter`.
  backend::smoother::SmootherOptions smoother;
  // mimic_refine's batch optimization over a whole run (`refine:`).
  backend::smoother::RefineOptions refine;
};

// Throws core::Error naming the file and key on any problem.
AppConfig LoadAppConfig(const std::string& path);
// The same from an opened file, whose ConfigFile::Keys() then tell what every loader read (the
// defaults check of tests/tools/test_app_config.cpp).
AppConfig LoadAppConfig(const core::ConfigFile& file);

}  // namespace mimic::tools
