#include "tools/common/app_config.h"

#include <algorithm>

namespace mimic::tools {

const std::vector<std::string>& ToolOwnedSections() {
  static const std::vector<std::string> sections = {"teleop", "view", "web"};
  return sections;
}

AppConfig LoadAppConfig(const std::string& path, const ToolSections& tool) {
  return LoadAppConfig(core::ConfigFile::Open(path), tool);
}

AppConfig LoadAppConfig(const core::ConfigFile& file, const ToolSections& tool) {
  const core::ConfigNode root = file.Root();
  AppConfig config;
  config.file = file.file();
  if (root.Has("camera")) config.camera = core::LoadCameraCalibration(root.Section("camera"));
  if (root.Has("frontend")) config.frontend = frontend::LoadFrontendOptions(root.Section("frontend"));
  if (root.Has("filter")) config.filter = backend::LoadFilterOptions(root.Section("filter"));
  if (root.Has("robot")) config.robot = robot::LoadPolicyOptions(root.Section("robot"));
  if (root.Has("sensor_ranges")) {
    config.sensor_ranges = core::LoadSensorRanges(root.Section("sensor_ranges"));
  }
  if (root.Has("ahrs")) config.ahrs = core::LoadAhrsOptions(root.Section("ahrs"));
  // After `filter:`, whose noises the smoother's residuals take over.
  config.smoother =
      root.Has("smoother")
          ? backend::smoother::LoadSmootherOptions(root.Section("smoother"), config.filter)
          : backend::smoother::WithFilterNoise(backend::smoother::SmootherOptions{}, config.filter);
  if (root.Has("refine")) config.refine = backend::smoother::LoadRefineOptions(root.Section("refine"));
  for (const std::string& section : ToolOwnedSections()) {
    if (std::find(tool.names.begin(), tool.names.end(), section) == tool.names.end()) {
      root.PassOver(section);
    }
  }
  if (tool.read) tool.read(root);
  file.CheckAllKeysUsed();
  return config;
}

}  // namespace mimic::tools
