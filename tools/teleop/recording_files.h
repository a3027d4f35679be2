#pragma once
// The files a recording (mimic_teleop --record, session_recorder.h) adds to the EuRoC layout,
// and their readers (the replay with --replay_timing recorded, recorded_source.h):
//   mav0/<sensor>/arrival.csv  #timestamp [ns],arrival [ns],sequence
//       each sample's stamp (as in data.csv), its arrival (steady clock, when the pipeline
//       received it) and its place in the order the pipeline received every sample (0, 1, ...;
//       one sequence over all sensors)
//   mav0/cam0/send.csv         #timestamp [ns],horizon [ns],ahead_samples
//       per frame, the command prediction (docs/teleop.md, "Command at send time"): from the
//       frame's stamp to the moment predicted to, and how many inertial/orientation samples
//       received after the frame it used (the next ones of the recording)
//   config.yaml, recording.json

#include <cstdint>
#include <string>
#include <vector>

#include "core/time.h"

namespace mimic::tools::teleop {

inline constexpr char kRecordingJson[] = "recording.json";
inline constexpr char kRecordedConfig[] = "config.yaml";
inline constexpr char kArrivalCsv[] = "arrival.csv";
inline constexpr char kSendCsv[] = "send.csv";
inline constexpr char kArrivalHeader[] = "#timestamp [ns],arrival [ns],sequence";
inline constexpr char kSendHeader[] = "#timestamp [ns],horizon [ns],ahead_samples";

struct RecordedArrival {
  core::Timestamp_ns t_ns = 0;
  core::Timestamp_ns arrival_ns = 0;
  std::int64_t sequence = 0;
};

// The command prediction of one frame: what a replay needs to repeat it.
struct SendRecord {
  core::Timestamp_ns frame_t_ns = 0;
  core::Timestamp_ns horizon_ns = 0;  // frame stamp -> the moment predicted to
  int ahead_samples = 0;  // inertial/orientation samples received after the frame that it used
};

// Throw core::Error naming the file and line on a missing file, a row with the wrong number of
// fields or a bad number (a negative sequence, horizon or count).
std::vector<RecordedArrival> ReadArrivalCsv(const std::string& path);
std::vector<SendRecord> ReadSendCsv(const std::string& path);

}  // namespace mimic::tools::teleop
