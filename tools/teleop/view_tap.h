#pragma once
// The operator's view as a stage of the pipeline: hands each frame (image, result, map,
// health, the robot's position) to an AsyncOperatorView, which renders on its own thread. A
// view that fails is switched off and reported, never allowed to stop the robot's
// teleoperation; closing its window (q / Esc) is a stop request.

#include <memory>
#include <string>

#include "robot/policy_options.h"
#include "tools/teleop/operator_view.h"
#include "tools/teleop/teleop_loop.h"

namespace mimic::tools::teleop {

// What the operator view draws of one loop frame (the window's, the files' and the page's):
// the image (shared, not copied), the result, the map, the policy's verdict, and the robot's
// reported position in W (`robot` places its frame WE).
OperatorViewFrame ViewFrameOf(const FrameView& frame, const robot::PolicyOptions& robot);

class ViewTap {
 public:
  // Opens the view (it creates its files). Throws core::Error naming `flag` when it cannot.
  ViewTap(const OperatorViewOptions& options, cv::Size image_size, const robot::PolicyOptions& robot,
          const std::string& flag);

  // One frame, after its commands have left; sets frame->stop_requested when the window closed.
  void OnFrame(FrameView* frame);
  // Flushes and closes the view (an error then is reported like one during the run).
  void Close();

  const std::string& sink() const { return sink_; }  // "window" or "headless"
  const std::string& error() const { return error_; }  // empty while the view works
  OperatorViewStats stats() const { return view_->stats(); }

 private:
  robot::PolicyOptions robot_;  // where the robot's frame WE sits in W
  std::string sink_;
  std::string error_;
  std::unique_ptr<AsyncOperatorView> view_;
};

}  // namespace mimic::tools::teleop
