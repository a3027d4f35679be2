#pragma once
// mimic_teleop --dataset REC --replay_timing recorded (docs/teleop.md, "Exact replay"): a
// recording (session_recorder.h) replayed in the order the recorded run received its samples
// (the sequence of its arrival.csv files), with the orientation quaternions exactly as the
// run used them (not normalized again), and each frame's command prediction as the run made
// it (its send.csv: the horizon, and the samples received after the frame that it used, which
// are the next ones of the recording). So the estimator and the policy see what the recorded
// run's saw, and write the same trajectory, map and commands.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/sensor_stream.h"
#include "tools/teleop/recording_files.h"

namespace mimic::tools::teleop {

class RecordedSource final : public core::SensorSource {
 public:
  // `dataset` is the recording loaded by core::LoadDataset; its orientation samples are read
  // again from orient0/data.csv without normalizing. Orientation (inertial) samples are left
  // out unless include_orientation (include_inertial). Throws core::Error naming the file
  // (and line) when an arrival.csv or send.csv is missing, does not match its data.csv row for
  // row, or two samples share a sequence number.
  RecordedSource(const core::Dataset& dataset, bool include_orientation, bool include_inertial);

  bool Next(core::SensorSample* out) override;

  std::size_t size() const { return order_.size(); }
  // Samples missing from the sequence (the recorder's queue was full, or the recording was
  // cut): the replay cannot be exact where they were.
  std::int64_t sequence_gaps() const { return sequence_gaps_; }
  // The recorded prediction of the frame stamped t_ns (nullptr when the run made none) and the
  // next `count` orientation/inertial samples after the frame delivered last.
  const SendRecord* SendOf(core::Timestamp_ns t_ns) const;
  std::vector<core::SensorSample> Ahead(int count) const;

 private:
  enum class Kind { kCamera, kOrientation, kInertial };
  struct Entry {
    std::int64_t sequence = 0;
    Kind kind = Kind::kCamera;
    std::size_t index = 0;  // into the dataset's table of that kind
  };
  core::SensorSample Sample(const Entry& entry) const;

  std::vector<core::CameraFrameRef> frames_;
  std::vector<core::OrientationSample> orientation_;
  std::vector<core::InertialSample> inertial_;
  cv::Size image_size_;
  std::vector<Entry> order_;
  std::size_t next_ = 0;
  std::map<core::Timestamp_ns, SendRecord> sends_;
  std::int64_t sequence_gaps_ = 0;
};

}  // namespace mimic::tools::teleop
