#include "core/sensor_stream.h"

#include "core/error.h"

namespace mimic::core {

namespace {

// Names a hand-built dataset without a root in messages.
const char* const kUnnamedDataset = "<dataset>";

template <typename Sample>
std::vector<Sample> InWindow(const std::vector<Sample>& samples,
                             const SensorStreamOptions& options) {
  std::vector<Sample> out;
  for (const Sample& s : samples) {
    if (s.t_ns >= options.begin_ns && s.t_ns <= options.end_ns) out.push_back(s);
  }
  return out;
}

// Merging assumes each stream is sorted; equal timestamps within one stream would make the
// order between them arbitrary.
template <typename Sample>
void RequireIncreasing(const std::string& source, const char* stream,
                       const std::vector<Sample>& samples) {
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].t_ns <= samples[i - 1].t_ns) {
      ThrowFileError(source, std::string(stream) + " sample " + std::to_string(i) +
                                 " (t=" + std::to_string(samples[i].t_ns) +
                                 " ns) is not after the previous one (t=" +
                                 std::to_string(samples[i - 1].t_ns) + " ns)");
    }
  }
}

// The time of a stream's next sample, or nullptr when the stream is exhausted.
template <typename Sample>
const Timestamp_ns* HeadTime(const std::vector<Sample>& samples, std::size_t next) {
  return next < samples.size() ? &samples[next].t_ns : nullptr;
}

}  // namespace

SensorStream SensorStream::FromDataset(const Dataset& dataset, const SensorStreamOptions& options) {
  const std::string source = dataset.root.empty() ? kUnnamedDataset : dataset.root;
  RequireIncreasing(source, "inertial", dataset.inertial);
  RequireIncreasing(source, "orientation", dataset.orientation);
  RequireIncreasing(source, "camera", dataset.frames);
  SensorStream stream;
  if (options.include_inertial) stream.inertial_ = InWindow(dataset.inertial, options);
  if (options.include_orientation) stream.orientation_ = InWindow(dataset.orientation, options);
  if (options.include_camera) stream.frames_ = InWindow(dataset.frames, options);
  stream.image_size_ = dataset.image_size();
  return stream;
}

SensorStream SensorStream::FromImageFolder(const ImageFolder& folder,
                                           const SensorStreamOptions& options) {
  RequireIncreasing(folder.dir, "camera", folder.frames);
  SensorStream stream;
  stream.frames_ = InWindow(folder.frames, options);
  return stream;
}

bool SensorStream::Next(SensorSample* out) {
  // Pick the earliest head; ties go to the stream listed first (inertial, orientation, camera).
  enum class Pick { kNone, kInertial, kOrientation, kCamera };
  Pick pick = Pick::kNone;
  Timestamp_ns best_ns = 0;
  const auto consider = [&](const Timestamp_ns* t_ns, Pick candidate) {
    if (t_ns != nullptr && (pick == Pick::kNone || *t_ns < best_ns)) {
      pick = candidate;
      best_ns = *t_ns;
    }
  };
  consider(HeadTime(inertial_, next_inertial_), Pick::kInertial);
  consider(HeadTime(orientation_, next_orientation_), Pick::kOrientation);
  consider(HeadTime(frames_, next_frame_), Pick::kCamera);

  switch (pick) {
    case Pick::kInertial:
      *out = inertial_[next_inertial_++];
      return true;
    case Pick::kOrientation:
      *out = orientation_[next_orientation_++];
      return true;
    case Pick::kCamera: {
      // Consumed before decoding: a caller that chooses to go on past a bad image gets the
      // sample after it, not the same error again.
      const CameraFrameRef& ref = frames_[next_frame_++];
      *out = LoadCameraFrame(ref, image_size_);
      return true;
    }
    case Pick::kNone:
      break;
  }
  return false;
}

std::size_t SensorStream::size() const {
  return inertial_.size() + orientation_.size() + frames_.size();
}

std::size_t SensorStream::remaining() const {
  return (inertial_.size() - next_inertial_) + (orientation_.size() - next_orientation_) +
         (frames_.size() - next_frame_);
}

}  // namespace mimic::core
