#pragma once
// mimic_teleop --record DIR (docs/teleop.md, "Recording a session"): every sample the pipeline
// receives, as it came out of the input and before the estimator saw it, written to an
// EuRoC-layout dataset that `mimic_teleop --dataset DIR` replays:
//
//   DIR/mav0/cam0/data.csv, data/<t_ns>.png, sensor.yaml   the frames (PNG, lossless), stamped
//                                                           as the pipeline stamped them
//   DIR/mav0/imu0/data.csv, sensor.yaml                     the inertial samples
//   DIR/mav0/orient0/data.csv, sensor.yaml                  the orientation samples (when read)
//   DIR/mav0/{cam0,imu0,orient0}/arrival.csv                per sample: its stamp, its arrival
//                                                           (steady clock) and its place in the
//                                                           order the pipeline received them
//   DIR/mav0/cam0/send.csv                                  per frame: the command prediction's
//                                                           horizon and the samples it used
//   DIR/config.yaml                                         the config file of the run, a copy
//   DIR/recording.json                                      the run's flags and the counts
//
// The loop only queues (a bounded queue; a sample that finds it full is left out and counted,
// never waited for); a writer thread encodes the frames and keeps the tables. Everything is
// written into a staging folder that Finish() renames into place, so a run that fails leaves
// no recording, and one stopped by a signal leaves the recording of what was received.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/camera_calibration.h"
#include "core/samples.h"
#include "core/sensor_calibration.h"
#include "core/sensor_stream.h"
#include "tools/common/json_file.h"
#include "tools/common/staged_output.h"
#include "tools/teleop/recording_files.h"
#include "tools/teleop/teleop_options.h"

namespace mimic::core {
class DatasetWriter;
}

namespace mimic::tools::teleop {

// What the recording says about the sensors and the run, besides the samples.
struct RecordingSetup {
  core::CameraCalibration camera;
  // The inertial unit's calibration where the input has one (a dataset); live: unknown (the
  // filter's noises are the config's), written as zeros.
  core::InertialCalibration inertial;
  // Set when orientation samples are read: orient0 is written.
  std::optional<core::OrientationCalibration> orientation;
  std::string config_file;  // copied to DIR/config.yaml
  Json run;                 // the run's flags and source, into recording.json
};

struct RecorderStats {
  std::int64_t samples = 0;  // written
  std::int64_t frames = 0;
  std::int64_t dropped_full = 0;  // samples left out: the queue was full
  std::int64_t sends_dropped_full = 0;  // send plans left out (the replay predicts nothing there)
  std::int64_t max_queued = 0;    // the most samples waiting at once
};

class SessionRecorder {
 public:
  // Creates the staging folder beside `dir` (`flag` names it in errors, "--record DIR") and
  // copies the config. Throws core::Error naming the flag when `dir` exists and is neither
  // empty nor an earlier recording, or the folder or the copy cannot be made.
  SessionRecorder(const std::string& dir, const std::string& flag, RecordingSetup setup,
                  const RecorderOptions& options);
  ~SessionRecorder();  // without Finish(): the writer stops, the staging folder is removed
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  // Queues a copy of the sample with its arrival (steady clock); never blocks on the writer.
  void OnSample(const core::SensorSample& sample, core::Timestamp_ns arrival_ns);
  // Queues a frame's command prediction (after OnSample of that frame).
  void OnSend(const SendRecord& send);

  // Drains the queue, writes the tables and recording.json, and renames the recording into
  // place. Throws core::Error naming the flag or file when anything could not be written
  // (then nothing is left). Call once.
  RecorderStats Finish();

 private:
  struct Message {
    std::optional<core::SensorSample> sample;  // a sample, or else a send record
    core::Timestamp_ns arrival_ns = 0;
    std::int64_t sequence = 0;
    SendRecord send;
  };
  void Push(Message message);
  void RunWriter();
  void Write(const Message& message);
  void WriteTables();

  std::string flag_;
  RecordingSetup setup_;
  RecorderOptions options_;
  StagedOutputFolder staging_;
  std::unique_ptr<core::DatasetWriter> writer_;

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Message> queue_;
  bool closing_ = false;
  std::int64_t next_sequence_ = 0;
  RecorderStats stats_;  // dropped_full, max_queued under mutex_; the rest on the writer thread

  // The writer thread's: the tables written at Finish, the first error.
  std::vector<RecordedArrival> camera_rows_, inertial_rows_, orientation_rows_;
  std::vector<SendRecord> sends_;
  std::string error_;
  std::thread thread_;
};

// A source that hands every sample of `inner` to `recorder` as it passes (its arrival: the
// steady clock when `inner` returned it), before the pipeline processes it.
class RecordingSource final : public core::SensorSource {
 public:
  RecordingSource(core::SensorSource* inner, SessionRecorder* recorder) : inner_(inner), recorder_(recorder) {}
  bool Next(core::SensorSample* out) override;

 private:
  core::SensorSource* inner_;
  SessionRecorder* recorder_;
};

}  // namespace mimic::tools::teleop
