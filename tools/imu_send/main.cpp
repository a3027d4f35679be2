// mimic_imu_send: feeds a dataset to mimic_teleop's live sources (docs/live-sources.md).
//   mimic_imu_send --dataset DIR --udp udp://127.0.0.1:PORT [--realtime]   imu0 + orient0 as lines
//   mimic_imu_send --dataset DIR --video OUT.avi                         cam0 as a lossless video
// Both may be given: the video is written first. Exit status 0, or 2 on bad input.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <iostream>

#include "core/dataset.h"
#include "core/error.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/imu_send/imu_send.h"

DEFINE_string(dataset, "", "Dataset folder (ASL/EuRoC layout with mav0/).");
DEFINE_string(udp, "", "Send imu0 and orient0 as lines to this address, udp://HOST:PORT.");
DEFINE_bool(realtime, false, "Pace the lines by dataset time (else as fast as possible).");
DEFINE_double(speed, 1.0, "With --realtime: dataset seconds per wall second.");
DEFINE_double(start_delay_s, 0.0, "Wait this long before sending the first line [s].");
DEFINE_bool(orientation, true, "Send orient0 (where the dataset has it).");
DEFINE_bool(send_end, true, "Send an 'end' line after the last sample.");
DEFINE_string(video, "", "Write cam0 as a video (AVI) here, with NAME.timestamps.csv beside it.");
DEFINE_string(video_fourcc, "FFV1", "Codec of --video: FFV1 (lossless), Y800 (raw grey), MJPG, ...");

int main(int argc, char** argv) {
  using namespace mimic;
  if (const auto status = tools::ParseFlags(
          "mimic_imu_send --dataset DIR (--udp udp://HOST:PORT [--realtime] | --video OUT.avi)", &argc,
          &argv)) {
    return *status;
  }
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (FLAGS_dataset.empty()) {
    std::cerr << "--dataset: required (a dataset folder with mav0/)\n";
    return tools::kExitBadInput;
  }
  if (FLAGS_udp.empty() && FLAGS_video.empty()) {
    std::cerr << "give --udp udp://HOST:PORT and/or --video OUT.avi\n";
    return tools::kExitBadInput;
  }
  if (!(FLAGS_speed > 0.0)) {
    std::cerr << "--speed: must be > 0\n";
    return tools::kExitBadInput;
  }
  try {
    const core::Dataset dataset = core::LoadDataset(FLAGS_dataset);
    if (!FLAGS_video.empty()) {
      const int frames = tools::imu_send::WriteDatasetVideo(dataset, FLAGS_video, FLAGS_video_fourcc);
      LOG(INFO) << frames << " frames -> " << FLAGS_video << " (+ "
                << tools::imu_send::TimestampsFileFor(FLAGS_video) << ")";
    }
    if (!FLAGS_udp.empty()) {
      const std::vector<tools::imu_send::TimedLine> lines =
          tools::imu_send::DatasetLines(dataset, FLAGS_orientation);
      tools::imu_send::SendOptions options;
      options.udp_url = FLAGS_udp;
      options.realtime = FLAGS_realtime;
      options.speed = FLAGS_speed;
      options.start_delay_s = FLAGS_start_delay_s;
      options.send_end = FLAGS_send_end;
      LOG(INFO) << "sending " << lines.size() << " lines to " << FLAGS_udp << (FLAGS_realtime ? " in real time" : "");
      const tools::imu_send::SendOutcome outcome = tools::imu_send::SendLines(lines, options);
      LOG(INFO) << outcome.lines_sent << " lines sent in " << outcome.wall_s << " s; " << outcome.send_errors
                << " send errors";
      if (outcome.send_errors > 0) return tools::kExitFailure;
    }
  } catch (const core::Error& e) {
    std::cerr << e.what() << "\n";
    return tools::kExitBadInput;
  }
  return tools::kExitOk;
}
