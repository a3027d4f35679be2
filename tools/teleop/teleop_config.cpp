#include "tools/teleop/teleop_config.h"

#include <filesystem>

#include "core/error.h"

namespace mimic::tools::teleop {

namespace {

namespace fs = std::filesystem;

// The operator view's video inside --view_out (the PNG snapshots go beside it).
constexpr char kViewVideoFile[] = "operator.avi";

// The view's options: the config's `view:` section, its sink and outputs overridden by --view
// or --headless --view_out. nullopt when there is no view.
std::optional<OperatorViewOptions> ViewOptionsFor(const TeleopOptions& flags,
                                                  OperatorViewOptions view) {
  if (flags.view) {
    view.sink = ViewSink::kWindow;
  } else if (flags.headless) {
    view.sink = ViewSink::kHeadless;
    view.video_file = (fs::path(flags.view_out) / kViewVideoFile).string();
    view.snapshot_dir = flags.view_out;
  }
  if (view.sink == ViewSink::kNone) return std::nullopt;
  return view;
}

// The flag (or config section) an error of the view is about.
std::string ViewFlag(const TeleopOptions& flags, const std::string& config_file) {
  if (flags.view) return "--view";
  if (flags.headless) return "--view_out " + flags.view_out;
  return config_file + " view";
}

// The link options of the config with --robot's address; a core::Error naming --robot when
// they do not hold together.
robot::LinkOptions LinkOptionsFor(const std::string& address, robot::LinkOptions link) {
  link.address = address;
  const std::string problem = robot::ValidateLinkOptions(link);
  if (!problem.empty()) throw core::Error("--robot " + address + ": " + problem);
  return link;
}

}  // namespace

ToolSections TeleopSections(TeleopLoopOptions* loop, OperatorViewOptions* view, WebOptions* web) {
  ToolSections own;
  own.names = {"teleop", "view", "web"};
  own.read = [loop, view, web](const core::ConfigNode& root) {
    if (root.Has("teleop")) *loop = LoadTeleopLoopOptions(root.Section("teleop"));
    if (root.Has("view")) *view = LoadOperatorViewOptions(root.Section("view"));
    if (root.Has("web")) *web = LoadWebOptions(root.Section("web"));
  };
  return own;
}

TeleopConfig ResolveTeleopConfig(const TeleopOptions& flags) {
  TeleopConfig c;
  c.flags = flags;
  OperatorViewOptions view;
  WebOptions web;
  c.app = LoadAppConfig(flags.config_file, TeleopSections(&c.loop, &view, &web));

  backend::SensorSwitches& sensors = c.app.filter.sensors;
  sensors.use_orientation = sensors.use_orientation && flags.use_inertial;
  sensors.use_accelerometer = sensors.use_accelerometer && flags.use_inertial;
  sensors.use_gyroscope = sensors.use_gyroscope && flags.use_inertial;
  sensors.use_vision = sensors.use_vision && flags.use_vision;
  // The smoother weighs and switches its residuals as the filter it checks does.
  c.app.smoother = backend::smoother::WithFilterNoise(c.app.smoother, c.app.filter);
  c.need_orientation = sensors.use_orientation || sensors.use_accelerometer || sensors.use_gyroscope;

  c.loop.progress_every_frames = flags.loop.progress_every_frames;
  if (!sensors.use_vision) c.loop.lost_after_unmatched_frames = 0;
  c.view = ViewOptionsFor(flags, view);
  c.view_drawing = view;
  if (!flags.web_address.empty()) {
    ParseWebAddress(flags.web_address, "--web", &web);
    web.token = flags.web_token;
    c.web = web;
  }
  c.view_flag = ViewFlag(flags, c.app.file);
  if (!flags.robot_address.empty()) c.link = LinkOptionsFor(flags.robot_address, c.app.robot.link);
  return c;
}

}  // namespace mimic::tools::teleop
