#include "tools/common/app_config.h"

namespace mimic::tools {

AppConfig LoadAppConfig(const std::string& path) { return LoadAppConfig(core::ConfigFile::Open(path)); }

AppConfig LoadAppConfig(const core::ConfigFile& file) {
  const core::ConfigNode root = file.Root();
  AppConfig config;
  config.file = file.file();
  if (root.Has("camera")) config.camera = core::LoadCameraCalibration(root.Section("camera"));
  if (root.Has("frontend")) config.frontend = frontend::LoadFrontendOptions(root.Section("frontend"));
  if (root.Has("filter")) config.filter = backend::LoadFilterOptions(root.Section("filter"));
  if (root.Has("robot")) config.robot = robot::LoadPolicyOptions(root.Section("robot"));
  if (root.Has("ahrs")) config.ahrs = core::LoadAhrsOptions(root.Section("ahrs"));
  if (root.Has("teleop")) config.teleop = LoadTeleopLoopOptions(root.Section("teleop"));
  if (root.Has("view")) config.view = LoadOperatorViewOptions(root.Section("view"));
  // After `filter:`, whose noises the smoother's residuals take over.
  config.smoother =
      root.Has("smoother")
          ? backend::smoother::LoadSmootherOptions(root.Section("smoother"), config.filter)
          : backend::smoother::WithFilterNoise(backend::smoother::SmootherOptions{}, config.filter);
  if (root.Has("refine")) config.refine = backend::smoother::LoadRefineOptions(root.Section("refine"));
  file.CheckAllKeysUsed();
  return config;
}

}  // namespace mimic::tools
