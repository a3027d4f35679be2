#pragma once
// mimic_teleop's configuration, resolved once (docs/teleop.md, "The pipeline"): the config
// file's sections (AppConfig and the tool's own `teleop:` and `view:`), with the command line
// applied to the whole of it in one step. Every sensor switch reaches the filter and the
// smoother together (the smoother's noises and switches are derived from the resolved filter),
// and after this the configuration is read-only: the pipeline's parts take their options from
// it and nothing patches them later.

#include <optional>
#include <string>

#include "robot/link_options.h"
#include "tools/common/app_config.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/teleop_options.h"
#include "tools/teleop/view_options.h"
#include "tools/teleop/web_options.h"

namespace mimic::tools::teleop {

struct TeleopConfig {
  TeleopOptions flags;  // the command line: the input, the robot, pacing, the view's sink
  // filter.sensors with --no-inertial / --no-vision applied; smoother derived from that filter.
  AppConfig app;
  // `teleop:`, with --progress_every; the lost-tracking rule off when vision is off (an
  // inertial-only run never matches a feature). expected_frames is the input's, set at run.
  TeleopLoopOptions loop;
  std::optional<OperatorViewOptions> view;  // `view:` with --view / --headless; none: no view
  std::string view_flag;                    // what a view error names
  // The `view:` section as read, whatever the sink: the operator page draws with it.
  OperatorViewOptions view_drawing;
  // `web:` with --web's address and --web_token; none: no operator page.
  std::optional<WebOptions> web;
  std::optional<robot::LinkOptions> link;   // --robot's address on `robot.link`; none: no robot
  // Any of the inertial sensors on: the orientation stream (orient0, the AHRS or live) is read.
  bool need_orientation = false;
};

// mimic_teleop's own sections of the config (`teleop:`, `view:` and `web:`), read into *loop,
// *view and *web (all must outlive the returned reader's use).
ToolSections TeleopSections(TeleopLoopOptions* loop, OperatorViewOptions* view, WebOptions* web);

// Loads `flags.config_file` and applies the flags. Throws core::Error naming the file and key,
// or the flag, on bad input.
TeleopConfig ResolveTeleopConfig(const TeleopOptions& flags);

}  // namespace mimic::tools::teleop
