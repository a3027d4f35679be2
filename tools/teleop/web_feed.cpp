#include "tools/teleop/web_feed.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "robot/clock.h"

namespace mimic::tools::teleop {

namespace {

double MsBetween(core::Timestamp_ns from_ns, core::Timestamp_ns to_ns) {
  return 1e3 * core::NanosecondsToSeconds(to_ns - from_ns);
}

// How the page colours a verdict: what the robot does about it.
const char* HealthLevel(robot::EstimateHealth health) {
  if (!HealthStatusLine(health)) return "ok";
  return robot::HealthFault(health) ? "fault" : "warn";
}

nlohmann::json CommandJson(const robot::CommandDecision& d) {
  nlohmann::json c;
  c["t_s"] = core::NanosecondsToSeconds(d.t_ns);
  c["kind"] = robot::CommandKindName(d.command.kind);
  c["reason"] = robot::DecisionReasonName(d.reason);
  switch (d.command.kind) {
    case robot::CommandKind::kMove:
      c["x_m"] = d.command.x_m;
      c["y_m"] = d.command.y_m;
      c["max_speed_mps"] = d.command.max_speed_mps;
      break;
    case robot::CommandKind::kHead:
      c["pan_rad"] = d.command.pan_rad;
      c["tilt_rad"] = d.command.tilt_rad;
      break;
    case robot::CommandKind::kStop: break;
  }
  return c;
}

const WebOptions& Validated(const WebOptions& options) {
  Validate(options);
  return options;
}

}  // namespace

WebFeed::WebFeed(const WebOptions& options, const OperatorViewOptions& draw, cv::Size image_size)
    : options_(Validated(options)),
      renderer_(draw, image_size),
      min_encode_interval_ns_(core::SecondsToNanoseconds(1.0 / options.stream_max_fps)) {
  thread_ = std::thread([this] { Run(); });
}

WebFeed::~WebFeed() { Close(); }

void WebFeed::Submit(WebFrame frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closing_) return;
    ++stats_.frames;
    if (queue_.size() >= static_cast<std::size_t>(options_.frame_queue_capacity)) {
      queue_.pop_front();
      ++stats_.dropped_queue;
    }
    queue_.push_back(std::move(frame));
  }
  frame_ready_.notify_one();
}

void WebFeed::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    queue_.clear();
  }
  frame_ready_.notify_all();
  jpeg_ready_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool WebFeed::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closing_;
}

void WebFeed::Run() {
  for (;;) {
    WebFrame frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      frame_ready_.wait(lock, [this] { return closing_ || !queue_.empty(); });
      if (closing_) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
    const bool encode = !last_encoded_ns_ || start_ns - *last_encoded_ns_ >= min_encode_interval_ns_;
    std::optional<std::string> jpeg;
    try {
      jpeg = Draw(frame, encode);
    } catch (const std::exception& e) {
      // The page must never stop the teleoperation: this frame is not shown.
      LOG_EVERY_N(ERROR, 100) << "operator page: frame " << frame.frame_index << " not drawn: " << e.what();
      continue;
    }
    const core::Timestamp_ns end_ns = robot::SteadyNow_ns();
    nlohmann::json status = StatusOf(frame, end_ns);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.drawn;
      status_ = std::move(status);
      if (jpeg) {
        last_encoded_ns_ = start_ns;
        jpeg_ = WebJpeg{jpeg_.seq + 1, std::make_shared<const std::string>(std::move(*jpeg))};
        ++stats_.encoded;
        const double ms = MsBetween(start_ns, end_ns);
        encode_ms_total_ += ms;
        stats_.encode_ms_max = std::max(stats_.encode_ms_max, ms);
        stats_.encode_ms_mean = encode_ms_total_ / static_cast<double>(stats_.encoded);
      } else {
        ++stats_.skipped_rate;
      }
    }
    jpeg_ready_.notify_all();
  }
}

std::optional<std::string> WebFeed::Draw(const WebFrame& frame, bool encode) {
  // Every frame is drawn (the trajectory accumulates in the renderer); only some are encoded.
  const cv::Mat& canvas = renderer_.Render(frame.view);
  for (const robot::CommandDecision& d : frame.sent) {
    recent_.push_front(d);
    if (recent_.size() > static_cast<std::size_t>(options_.recent_commands)) recent_.pop_back();
  }
  if (!encode) return std::nullopt;
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".jpg", canvas, bytes, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality})) {
    throw std::runtime_error("JPEG encoding failed");
  }
  return std::string(bytes.begin(), bytes.end());
}

nlohmann::json WebFeed::StatusOf(const WebFrame& frame, core::Timestamp_ns drawn_ns) {
  const backend::FrameResult& r = frame.view.result;
  nlohmann::json s;
  s["frame"] = frame.frame_index;
  s["t_s"] = core::NanosecondsToSeconds(r.t_ns);
  s["health"] = robot::EstimateHealthName(frame.view.health);
  const std::optional<HealthLine> line = HealthStatusLine(frame.view.health);
  s["health_text"] = line ? line->text : "TRACKING";
  s["health_level"] = HealthLevel(frame.view.health);
  s["bootstrap_missing"] = r.bootstrap_missing;
  s["p_WI_m"] = {r.p_WI_m.x(), r.p_WI_m.y(), r.p_WI_m.z()};
  s["map_points"] = r.features_in_map;
  s["measured"] = r.features_measured;
  s["frame_ms"] = r.times.total_ms();
  // Latency from the frame's arrival: to the page (after its commands left), and to drawn.
  s["latency_to_page_ms"] = MsBetween(frame.arrival_ns, frame.handed_ns);
  s["latency_to_drawn_ms"] = MsBetween(frame.arrival_ns, drawn_ns);
  nlohmann::json robot_json = nullptr;
  if (frame.robot_state) {
    const robot::RobotStateMessage& m = frame.robot_state->reported;
    robot_json = {{"x_m", m.x_m}, {"y_m", m.y_m}, {"yaw_rad", m.yaw_rad}, {"mode", m.mode},
                  {"moving", m.moving}};
  }
  s["robot"] = robot_json;
  s["robot_connected"] = frame.robot_connected;
  nlohmann::json commands = nlohmann::json::array();
  for (const robot::CommandDecision& d : recent_) commands.push_back(CommandJson(d));
  s["recent_commands"] = commands;
  return s;
}

bool WebFeed::WaitJpeg(std::uint64_t after_seq, double timeout_s, WebJpeg* jpeg) const {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool fresh = jpeg_ready_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
    return closing_ || jpeg_.seq > after_seq;
  });
  if (!fresh || closing_) return false;
  *jpeg = jpeg_;
  return true;
}

nlohmann::json WebFeed::Status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void WebFeed::CountSkipped(std::int64_t jpegs) {
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.skipped_clients += jpegs;
}

WebFeedStats WebFeed::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace mimic::tools::teleop
