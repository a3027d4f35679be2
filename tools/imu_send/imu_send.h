#pragma once
// mimic_imu_send's logic (docs/live-sources.md): a dataset's imu0 and orient0 rows as the
// inertial line format, sent over UDP, optionally paced in real time; and a dataset's cam0
// frames written as a lossless video with a timestamps file beside it, for --camera.

#include <cstdint>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/time.h"

namespace mimic::tools::imu_send {

struct TimedLine {
  core::Timestamp_ns t_ns = 0;
  std::string text;  // with its '\n'
};

// imu0 and orient0 as lines, in SensorStream's order (time; at equal times inertial first).
std::vector<TimedLine> DatasetLines(const core::Dataset& dataset, bool include_orientation = true);

struct SendOptions {
  std::string udp_url;         // udp://HOST:PORT
  bool realtime = false;       // pace by dataset time (else as fast as possible)
  double speed = 1.0;          // realtime: dataset seconds per wall second
  double start_delay_s = 0.0;  // wait this long before the first line [s]
  bool send_end = true;        // send "end" after the last line
  // Not realtime: pause this long after each line so a receiver keeps up [s].
  double burst_gap_s = 20e-6;
};

struct SendOutcome {
  std::int64_t lines_sent = 0;
  std::int64_t send_errors = 0;
  double wall_s = 0.0;
};

// Throws core::Error naming the URL when it is not udp://HOST:PORT or cannot be resolved.
SendOutcome SendLines(const std::vector<TimedLine>& lines, const SendOptions& options);

// Writes the dataset's frames to `video_file` (AVI, grey, `fourcc`; FFV1 is lossless) and
// their timestamps, one per line, to NAME.timestamps.csv beside it, both under temporary
// names renamed into place at the end. Throws core::Error naming the file on failure.
// Returns the number of frames written.
int WriteDatasetVideo(const core::Dataset& dataset, const std::string& video_file, const std::string& fourcc = "FFV1");

// NAME.avi -> NAME.timestamps.csv (what LiveCameraProducer looks for).
std::string TimestampsFileFor(const std::string& video_file);

}  // namespace mimic::tools::imu_send
