#include "tools/teleop/view_tap.h"

#include <glog/logging.h>

#include "core/error.h"
#include "robot/command_policy.h"

namespace mimic::tools::teleop {

OperatorViewFrame ViewFrameOf(const FrameView& frame, const robot::PolicyOptions& robot) {
  OperatorViewFrame shown;
  shown.image = frame.frame->image;  // shared, not copied: the loop never writes into it
  shown.result = *frame.result;
  shown.map_points = frame.estimator->MapPoints();
  shown.health = frame.health;  // the policy's verdict, the consistency monitor's included
  if (frame.robot_state) {
    const robot::RobotStateMessage& r = frame.robot_state->reported;
    shown.p_W_robot_m = robot::RobotPositionInW(Eigen::Vector2d(r.x_m, r.y_m), robot);
  }
  return shown;
}

ViewTap::ViewTap(const OperatorViewOptions& options, cv::Size image_size,
                 const robot::PolicyOptions& robot, const std::string& flag)
    : robot_(robot), sink_(options.sink == ViewSink::kWindow ? "window" : "headless") {
  try {
    view_ = std::make_unique<AsyncOperatorView>(options, image_size);
  } catch (const core::Error& e) {
    throw core::Error(flag + ": " + e.what());
  }
  LOG(INFO) << "operator view: "
            << (options.sink == ViewSink::kWindow
                    ? "window '" + options.window_name + "'"
                    : options.video_file + " + snapshots in " + options.snapshot_dir);
}

void ViewTap::OnFrame(FrameView* frame) {
  if (!error_.empty()) return;
  try {
    view_->Submit(ViewFrameOf(*frame, robot_));
    if (view_->quit_requested()) {
      LOG(INFO) << "operator view closed (q / Esc): stopping";
      frame->stop_requested = true;
    }
  } catch (const core::Error& e) {
    // The view must not stop the robot's teleoperation: it is switched off and reported.
    error_ = e.what();
    LOG(ERROR) << "operator view: " << error_ << "; no view for the rest of the run";
  }
}

void ViewTap::Close() {
  try {
    view_->Close();
  } catch (const core::Error& e) {
    if (error_.empty()) error_ = e.what();
    LOG(ERROR) << "operator view: " << e.what();
  }
  const OperatorViewStats s = view_->stats();
  LOG(INFO) << "operator view: " << s.frames << " frames shown, " << s.dropped << " dropped (busy), "
            << s.snapshots << " snapshots";
}

}  // namespace mimic::tools::teleop
