#pragma once
// The operator page's tests (test_web_operator.cpp, test_web_browser.cpp): a WebFeed and a
// WebServer on loopback in front of a RobotCommander with a recording link, fed synthetic
// camera frames whose every value the test chose.

#include <atomic>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <thread>
#include <vector>

#include "robot/clock.h"
#include "robot/recording_robot_link.h"
#include "robot/robot_commander.h"
#include "tools/teleop/web_feed.h"
#include "tools/teleop/web_server.h"
// Last: it brings <resolv.h>, whose macro _res breaks Eigen's headers read after it.
#include <httplib.h>

namespace mimic::test {

constexpr int kWebImageWidth = 320;
constexpr int kWebImageHeight = 240;
constexpr double kWebFrameRate_hz = 30.0;

// Every frame encoded (no rate limit in the way of a test) and the status at 20 Hz.
inline tools::WebOptions LoopbackWebOptions(const std::string& token = "") {
  tools::WebOptions o;
  o.host = "127.0.0.1";
  o.port = 0;
  o.token = token;
  o.stream_max_fps = 1000.0;
  o.status_period_s = 0.05;
  return o;
}

// Frame `index` of a user walking toward the screen at 0.5 m/s, with `health`.
inline tools::teleop::WebFrame SyntheticWebFrame(int index, robot::EstimateHealth health) {
  tools::teleop::WebFrame f;
  f.view.image = cv::Mat(kWebImageHeight, kWebImageWidth, CV_8UC1, cv::Scalar(90 + index % 100));
  f.view.result.t_ns = core::SecondsToNanoseconds(index / kWebFrameRate_hz);
  f.view.result.bootstrapped = true;
  f.view.result.p_WI_m = Eigen::Vector3d(0.0, 0.0, 0.5 * index / kWebFrameRate_hz);
  f.view.result.features_in_map = 17;
  f.view.result.features_measured = 9;
  f.view.result.times.update_ms = 0.25;
  f.view.health = health;
  f.frame_index = index;
  f.arrival_ns = robot::SteadyNow_ns();
  f.handed_ns = f.arrival_ns;
  return f;
}

// The page's server and its robot side.
struct WebRig {
  explicit WebRig(const tools::WebOptions& options)
      : link(robot::PolicyCommandLimits(policy)),
        commander(policy, &link, /*log=*/nullptr),
        feed(options, tools::OperatorViewOptions(), cv::Size(kWebImageWidth, kWebImageHeight)),
        server(options, options.token, &feed, &commander, "--web") {}

  // Submits make(i) for i = 0, 1, ... from a thread of its own, at about the camera's rate,
  // until StopFeeding (at most `max_frames`).
  void FeedContinuously(std::function<tools::teleop::WebFrame(int)> make, int max_frames) {
    feeder = std::thread([this, make, max_frames] {
      for (int i = 0; i < max_frames && !stop_feeding.load(); ++i) {
        feed.Submit(make(i));
        // Pacing, not a measurement.
        std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / kWebFrameRate_hz));
      }
    });
  }
  void FeedContinuously(robot::EstimateHealth health, int max_frames) {
    FeedContinuously([health](int i) { return SyntheticWebFrame(i, health); }, max_frames);
  }
  void StopFeeding() {
    stop_feeding.store(true);
    if (feeder.joinable()) feeder.join();
  }
  ~WebRig() { StopFeeding(); }

  httplib::Client Client() const {
    httplib::Client client("127.0.0.1", server.port());
    client.set_read_timeout(10, 0);
    client.set_connection_timeout(5, 0);
    return client;
  }

  const robot::PolicyOptions policy;
  robot::RecordingRobotLink link;
  robot::RobotCommander commander;
  tools::teleop::WebFeed feed;
  tools::teleop::WebServer server;
  std::atomic<bool> stop_feeding{false};
  std::thread feeder;
};

}  // namespace mimic::test
