#pragma once
// One time-ordered stream of sensor samples, what the estimator consumes: camera frames
// (decoded only when pulled), orientation readings and inertial readings.
//
// Order: by timestamp; at equal timestamps inertial first, then orientation, then camera.
// The filter predicts to each sample's time and then updates, so the order at one instant
// does not change the prediction; putting the cheap inertial updates first means the costly
// image update (active search) uses a state that already holds every inertial reading up to
// its time, so its search ellipses are the tightest. The order is deterministic: the same
// dataset always gives the same sequence.

#include <cstddef>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/camera_frame_ref.h"
#include "core/dataset.h"
#include "core/image_folder.h"
#include "core/samples.h"

namespace mimic::core {

// Anything that yields samples in time order: a replayed dataset, or a live source later.
class SensorSource {
 public:
  virtual ~SensorSource() = default;
  // Writes the next sample to `out` and returns true; false at the end (and ever after).
  // Throws core::Error when a sample cannot be produced (e.g. an image does not decode); that
  // sample is consumed, so a caller may go on with the next one.
  virtual bool Next(SensorSample* out) = 0;
};

struct SensorStreamOptions {
  bool include_camera = true;
  bool include_orientation = true;
  bool include_inertial = true;
  // Only samples with begin_ns <= t_ns <= end_ns, e.g. the camera's span of a dataset whose
  // inertial log runs longer (EuRoC's imu0 covers the whole flight).
  Timestamp_ns begin_ns = std::numeric_limits<Timestamp_ns>::min();
  Timestamp_ns end_ns = std::numeric_limits<Timestamp_ns>::max();
};

class SensorStream : public SensorSource {
 public:
  // Copies the dataset's sample tables (so the dataset may go away); images stay on disk and
  // are checked against the calibration's resolution when decoded. Throws core::Error if a
  // stream is not in strictly increasing time (LoadDataset guarantees it; hand-built
  // datasets might not).
  static SensorStream FromDataset(const Dataset& dataset, const SensorStreamOptions& options = {});
  // Camera frames only (begin_ns/end_ns apply; the include_* flags do not).
  static SensorStream FromImageFolder(const ImageFolder& folder,
                                      const SensorStreamOptions& options = {});

  bool Next(SensorSample* out) override;

  std::size_t size() const;       // samples in the stream, pulled or not
  std::size_t remaining() const;  // samples not yet pulled

 private:
  SensorStream() = default;

  std::vector<InertialSample> inertial_;
  std::vector<OrientationSample> orientation_;
  std::vector<CameraFrameRef> frames_;
  cv::Size image_size_;  // expected size of every frame; empty when unknown
  std::size_t next_inertial_ = 0;
  std::size_t next_orientation_ = 0;
  std::size_t next_frame_ = 0;
};

}  // namespace mimic::core
