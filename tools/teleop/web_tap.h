#pragma once
// The operator page as a stage of the pipeline (mimic_teleop --web HOST:PORT; docs/operator-page.md):
// hands each camera frame to a WebFeed (its own thread draws and encodes) and serves the page
// with a WebServer (its own threads), whose emergency stop goes to the RobotCommander. On the
// loop's thread this only copies the frame's report and queues it: the page never slows the
// estimator, and a page that fails is logged, never allowed to stop the teleoperation.

#include <memory>
#include <string>

#include "robot/policy_options.h"
#include "robot/robot_commander.h"
#include "robot/robot_link.h"
#include "tools/teleop/teleop_loop.h"
#include "tools/teleop/web_feed.h"
#include "tools/teleop/web_options.h"
#include "tools/teleop/web_server.h"

namespace mimic::tools::teleop {

class WebTap {
 public:
  // Starts the feed and binds the server (options.host:port). `draw`: the view's drawing
  // options (the `view:` section). `commander` and `link` must outlive the tap. Throws
  // core::Error naming `flag` when the address cannot be bound.
  WebTap(const WebOptions& options, const OperatorViewOptions& draw, cv::Size image_size,
         const robot::PolicyOptions& robot, robot::RobotCommander* commander,
         const robot::RobotLink* link, const std::string& flag);
  ~WebTap();

  // The loop's thread, after the frame's commands left.
  void OnFrame(const FrameView& frame);
  // Ends the streams and the server. Idempotent.
  void Close();

  int port() const { return server_->port(); }
  const std::string& token() const { return token_; }
  // The page's address, with the token when one is needed.
  std::string url() const;
  WebFeedStats stats() const { return feed_->stats(); }
  const WebServer& server() const { return *server_; }

 private:
  const WebOptions options_;
  const robot::PolicyOptions robot_;  // where the robot's frame WE sits in W
  const robot::RobotLink* link_;
  const std::string token_;
  std::unique_ptr<WebFeed> feed_;
  std::unique_ptr<WebServer> server_;
  bool closed_ = false;
};

}  // namespace mimic::tools::teleop
