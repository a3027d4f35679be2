#include "tools/imu_send/imu_send.h"

#include <glog/logging.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <thread>

#include "core/camera_frame_ref.h"
#include "core/error.h"
#include "tools/common/inertial_line.h"

namespace mimic::tools::imu_send {

namespace fs = std::filesystem;

std::vector<TimedLine> DatasetLines(const core::Dataset& dataset, bool include_orientation) {
  std::vector<TimedLine> lines;
  std::size_t i = 0;
  std::size_t o = 0;
  const std::size_t n_orient = include_orientation ? dataset.orientation.size() : 0;
  while (i < dataset.inertial.size() || o < n_orient) {
    const bool take_inertial =
        o >= n_orient || (i < dataset.inertial.size() && dataset.inertial[i].t_ns <= dataset.orientation[o].t_ns);
    if (take_inertial) {
      lines.push_back({dataset.inertial[i].t_ns, FormatInertialLine(dataset.inertial[i])});
      ++i;
    } else {
      lines.push_back({dataset.orientation[o].t_ns, FormatOrientationLine(dataset.orientation[o])});
      ++o;
    }
  }
  return lines;
}

SendOutcome SendLines(const std::vector<TimedLine>& lines, const SendOptions& options) {
  using Clock = std::chrono::steady_clock;
  std::string host;
  int port = 0;
  if (!ParseUdpUrl(options.udp_url, &host, &port) || port == 0) {
    throw core::Error("--udp " + options.udp_url + ": expected udp://HOST:PORT with a port");
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (rc != 0) throw core::Error("--udp " + options.udp_url + ": cannot resolve: " + gai_strerror(rc));
  const int fd = socket(found->ai_family, found->ai_socktype, found->ai_protocol);
  if (fd < 0) {
    freeaddrinfo(found);
    throw core::Error("--udp " + options.udp_url + ": socket: " + std::strerror(errno));
  }
  SendOutcome outcome;
  auto send = [&](const std::string& text) {
    if (sendto(fd, text.data(), text.size(), 0, found->ai_addr, found->ai_addrlen) !=
        static_cast<ssize_t>(text.size())) {
      ++outcome.send_errors;
    } else {
      ++outcome.lines_sent;
    }
  };
  if (options.start_delay_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(options.start_delay_s));
  const Clock::time_point start = Clock::now();
  const core::Timestamp_ns t0_ns = lines.empty() ? 0 : lines.front().t_ns;
  for (const TimedLine& line : lines) {
    if (options.realtime) {
      const double dataset_s = core::NanosecondsToSeconds(line.t_ns - t0_ns) / options.speed;
      std::this_thread::sleep_until(start + std::chrono::nanoseconds(core::SecondsToNanoseconds(dataset_s)));
    } else if (options.burst_gap_s > 0.0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(options.burst_gap_s));
    }
    send(line.text);
  }
  if (options.send_end) send(kEndLine);
  outcome.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  close(fd);
  freeaddrinfo(found);
  return outcome;
}

std::string TimestampsFileFor(const std::string& video_file) {
  return fs::path(video_file).replace_extension(".timestamps.csv").string();
}

int WriteDatasetVideo(const core::Dataset& dataset, const std::string& video_file, const std::string& fourcc) {
  if (fourcc.size() != 4) throw core::Error("--video_fourcc " + fourcc + ": must be 4 characters");
  if (dataset.frames.empty()) core::ThrowFileError(dataset.root, "no cam0 frames to write");
  const fs::path out(video_file);
  if (!out.parent_path().empty() && !fs::is_directory(out.parent_path())) {
    throw core::Error("--video " + video_file + ": the folder " + out.parent_path().string() + " does not exist");
  }
  const std::string partial = (out.parent_path() / (out.stem().string() + ".partial" + out.extension().string())).string();
  const std::string times_file = TimestampsFileFor(video_file);
  const std::string times_partial = times_file + ".partial";
  const double fps = dataset.camera.rate_hz > 0.0 ? dataset.camera.rate_hz : 30.0;
  cv::VideoWriter writer;
  if (!writer.open(partial, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), fps,
                   dataset.image_size(), false)) {
    throw core::Error("--video " + video_file + ": cannot open " + partial + " for writing (" + fourcc + " in AVI)");
  }
  std::ofstream times(times_partial);
  if (!times) throw core::Error("--video " + video_file + ": cannot write " + times_partial);
  times << "#timestamp [ns] of each frame of " << out.filename().string() << "\n";
  int written = 0;
  for (const core::CameraFrameRef& ref : dataset.frames) {
    const core::CameraFrame frame = core::LoadCameraFrame(ref, dataset.image_size());
    writer.write(frame.image);
    times << ref.t_ns << "\n";
    ++written;
  }
  writer.release();
  times.close();
  if (!times) throw core::Error("--video " + video_file + ": cannot write " + times_partial);
  std::error_code ec;
  fs::rename(times_partial, times_file, ec);
  if (!ec) fs::rename(partial, video_file, ec);
  if (ec) throw core::Error("--video " + video_file + ": cannot rename into place: " + ec.message());
  return written;
}

}  // namespace mimic::tools::imu_send
