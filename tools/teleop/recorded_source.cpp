#include "tools/teleop/recorded_source.h"

#include <algorithm>
#include <filesystem>

#include "core/dataset_layout.h"
#include "core/error.h"
#include "core/sensor_csv.h"

namespace mimic::tools::teleop {

namespace {

namespace fs = std::filesystem;

std::string ArrivalPath(const std::string& sensor_dir) { return (fs::path(sensor_dir) / kArrivalCsv).string(); }

// The arrival rows of one sensor, checked against the stamps of its data.csv.
template <typename Stamped>
std::vector<RecordedArrival> ReadMatchingArrivals(const std::string& sensor_dir, const std::vector<Stamped>& samples) {
  const std::string path = ArrivalPath(sensor_dir);
  if (!fs::is_regular_file(path)) {
    core::ThrowFileError(path, "missing: not a recording (mimic_teleop --record), so there is no recorded order");
  }
  std::vector<RecordedArrival> rows = ReadArrivalCsv(path);
  if (rows.size() != samples.size()) {
    core::ThrowFileError(path, "has " + std::to_string(rows.size()) + " rows, data.csv " +
                                   std::to_string(samples.size()));
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].t_ns != samples[i].t_ns) {
      core::ThrowFileError(path, "row " + std::to_string(i + 1) + ": timestamp " + std::to_string(rows[i].t_ns) +
                                     " is not data.csv's " + std::to_string(samples[i].t_ns));
    }
  }
  return rows;
}

}  // namespace

RecordedSource::RecordedSource(const core::Dataset& dataset, bool include_orientation, bool include_inertial)
    : frames_(dataset.frames), inertial_(dataset.inertial), image_size_(dataset.image_size()) {
  const core::DatasetLayout layout(dataset.root);
  auto add = [this](const std::vector<RecordedArrival>& rows, Kind kind) {
    for (std::size_t i = 0; i < rows.size(); ++i) order_.push_back({rows[i].sequence, kind, i});
  };
  add(ReadMatchingArrivals(layout.CameraDir(), frames_), Kind::kCamera);
  if (include_inertial) add(ReadMatchingArrivals(layout.InertialDir(), inertial_), Kind::kInertial);
  if (include_orientation && dataset.has_orientation()) {
    // As the recorded run used them: normalizing again could change their last bits.
    orientation_ = core::ReadOrientationCsv(layout.OrientationCsv(), /*normalize=*/false);
    add(ReadMatchingArrivals(layout.OrientationDir(), orientation_), Kind::kOrientation);
  }
  std::sort(order_.begin(), order_.end(), [](const Entry& a, const Entry& b) { return a.sequence < b.sequence; });
  for (std::size_t i = 1; i < order_.size(); ++i) {
    if (order_[i].sequence == order_[i - 1].sequence) {
      core::ThrowFileError(dataset.root, "two samples have the sequence number " +
                                             std::to_string(order_[i].sequence) + " in the arrival.csv files");
    }
    sequence_gaps_ += order_[i].sequence - order_[i - 1].sequence - 1;
  }
  const std::string send_path = (fs::path(layout.CameraDir()) / kSendCsv).string();
  if (!fs::is_regular_file(send_path)) core::ThrowFileError(send_path, "missing: not a recording");
  for (const SendRecord& send : ReadSendCsv(send_path)) sends_[send.frame_t_ns] = send;
}

core::SensorSample RecordedSource::Sample(const Entry& entry) const {
  switch (entry.kind) {
    case Kind::kCamera: return core::LoadCameraFrame(frames_[entry.index], image_size_);
    case Kind::kOrientation: return orientation_[entry.index];
    case Kind::kInertial: return inertial_[entry.index];
  }
  return inertial_[entry.index];
}

bool RecordedSource::Next(core::SensorSample* out) {
  if (next_ >= order_.size()) return false;
  const Entry& entry = order_[next_++];  // consumed even when the image does not decode
  *out = Sample(entry);
  return true;
}

const SendRecord* RecordedSource::SendOf(core::Timestamp_ns t_ns) const {
  const auto it = sends_.find(t_ns);
  return it == sends_.end() ? nullptr : &it->second;
}

std::vector<core::SensorSample> RecordedSource::Ahead(int count) const {
  std::vector<core::SensorSample> ahead;
  for (std::size_t i = next_; i < order_.size() && static_cast<int>(ahead.size()) < count; ++i) {
    if (order_[i].kind != Kind::kCamera) ahead.push_back(Sample(order_[i]));
  }
  return ahead;
}

}  // namespace mimic::tools::teleop
