#include "tools/teleop/web_tap.h"

#include <glog/logging.h>

#include "robot/clock.h"
#include "robot/command_policy.h"
#include "tools/teleop/view_tap.h"

namespace mimic::tools::teleop {

WebTap::WebTap(const WebOptions& options, const OperatorViewOptions& draw, cv::Size image_size,
               const robot::PolicyOptions& robot, robot::RobotCommander* commander,
               const robot::RobotLink* link, const std::string& flag)
    : options_(options), robot_(robot), link_(link), token_(ResolveWebToken(options)) {
  OperatorViewOptions drawing = draw;
  drawing.sink = ViewSink::kNone;  // the page's own drawing: no window, no files
  feed_ = std::make_unique<WebFeed>(options_, drawing, image_size);
  server_ = std::make_unique<WebServer>(options_, token_, feed_.get(), commander, flag);
  LOG(INFO) << "operator page: " << url()
            << (token_.empty() ? " (loopback, no token)"
                               : options_.token.empty() ? " (generated token: give it to the operators)"
                                                        : " (token from --web_token)");
}

WebTap::~WebTap() { Close(); }

std::string WebTap::url() const {
  const bool v6 = options_.host.find(':') != std::string::npos;
  const std::string host = v6 ? "[" + options_.host + "]" : options_.host;
  return "http://" + host + ":" + std::to_string(port()) + "/" + (token_.empty() ? "" : "?token=" + token_);
}

void WebTap::OnFrame(const FrameView& frame) {
  try {
    WebFrame web;
    web.view = ViewFrameOf(frame, robot_);
    web.frame_index = frame.frame_index;
    web.arrival_ns = frame.arrival_ns;
    web.handed_ns = robot::SteadyNow_ns();
    if (frame.decisions) {
      for (const robot::CommandDecision& d : *frame.decisions) {
        if (d.sent) web.sent.push_back(d);
      }
    }
    web.robot_state = frame.robot_state;
    web.robot_connected = link_->connected();
    feed_->Submit(std::move(web));
  } catch (const std::exception& e) {
    LOG_EVERY_N(ERROR, 100) << "operator page: frame " << frame.frame_index << " not shown: " << e.what();
  }
}

void WebTap::Close() {
  if (closed_) return;
  closed_ = true;
  feed_->Close();
  server_->Stop();
  const WebFeedStats s = feed_->stats();
  LOG(INFO) << "operator page: " << s.frames << " frames, " << s.encoded << " sent as JPEG ("
            << s.skipped_rate << " above stream_max_fps), " << s.dropped_queue << " dropped (busy), "
            << s.skipped_clients << " skipped by slow clients; " << server_->requests_refused()
            << " requests refused (token)";
}

}  // namespace mimic::tools::teleop
