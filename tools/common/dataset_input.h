#pragma once
// The dataset a tool replays: an ASL/EuRoC folder (DIR/mav0, core::LoadDataset), or a bare
// folder of numbered images with no other sensor (Davison's MonoSLAM sequence: DIR/frames/ or
// DIR itself), whose camera and frame rate then come from the config's `camera:` section.

#include <string>

#include "core/dataset.h"
#include "tools/common/app_config.h"

namespace mimic::tools {

// Throws core::Error naming the folder (or the config file and key) when neither layout is
// there, or when an image folder has no `camera:` section with a positive `rate_hz`.
core::Dataset LoadInputDataset(const std::string& dir, const AppConfig& config);

}  // namespace mimic::tools
