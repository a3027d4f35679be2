#include "core/dataset_writer.h"

#include <filesystem>
#include <glog/logging.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/sensor_csv.h"
#include "core/sensor_yaml.h"
#include "core/text_table.h"

namespace mimic::core {

namespace {

namespace fs = std::filesystem;

// PNG: lossless, grey, what EuRoC uses.
const char* const kImageExtension = ".png";

void CreateFolder(const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) ThrowFileError(folder, "cannot create folder: " + ec.message());
}

std::string SizeText(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

// Each stream must be in strictly increasing time, as LoadDataset requires.
void RequireAfter(const std::string& file, bool first, Timestamp_ns previous_ns,
                  Timestamp_ns t_ns) {
  if (!first && t_ns <= previous_ns) {
    ThrowFileError(file, "sample at t=" + std::to_string(t_ns) +
                             " ns is not after the previous one at " + std::to_string(previous_ns) +
                             " ns (timestamps must increase strictly)");
  }
}

template <typename Sample>
void RequireAfterLast(const std::string& file, const std::vector<Sample>& samples,
                      Timestamp_ns t_ns) {
  RequireAfter(file, samples.empty(), samples.empty() ? 0 : samples.back().t_ns, t_ns);
}

// Refused when added, so a bad value names its sample and Finish() writes only good tables.
void RequireFinite(const std::string& file, Timestamp_ns t_ns, const Eigen::VectorXd& values) {
  if (!values.allFinite()) {
    ThrowFileError(file, "sample at t=" + std::to_string(t_ns) + " ns has a non-finite value");
  }
}

cv::Size CalibratedSize(const CameraCalibration& calib) {
  return cv::Size(calib.width_px, calib.height_px);
}

}  // namespace

DatasetWriter::DatasetWriter(const std::string& dir) : layout_(dir) {
  CreateFolder(layout_.CameraImageDir());
  CreateFolder(layout_.InertialDir());
}

DatasetWriter::~DatasetWriter() {
  if (!finished_ && !frames_.empty()) {
    LOG(WARNING) << layout_.root() << ": DatasetWriter destroyed before Finish(); "
                 << frames_.size() << " images were written but the dataset is incomplete";
  }
}

void DatasetWriter::RequireOpen(const std::string& file) const {
  if (finished_) ThrowFileError(file, "the dataset was already finished; nothing can be added");
}

void DatasetWriter::SetCameraCalibration(const CameraCalibration& calib) {
  RequireOpen(layout_.CameraYaml());
  camera_ = calib;
}

void DatasetWriter::SetInertialCalibration(const InertialCalibration& calib) {
  RequireOpen(layout_.InertialYaml());
  inertial_calibration_ = calib;
}

void DatasetWriter::SetOrientationCalibration(const OrientationCalibration& calib) {
  RequireOpen(layout_.OrientationYaml());
  orientation_calibration_ = calib;
}

void DatasetWriter::SetMarkers(const MarkerMap& markers) {
  RequireOpen(layout_.MarkerMapYaml());
  markers_ = markers;
}

CameraFrameRef DatasetWriter::AddCameraFrame(Timestamp_ns t_ns, const cv::Mat& image_grey) {
  const std::string csv = layout_.CameraCsv();
  RequireOpen(csv);
  if (!frames_.empty() && t_ns <= frames_.back().t_ns) {
    ThrowFileError(
        csv, "frame at t=" + std::to_string(t_ns) + " ns is not after the previous one at " +
                 std::to_string(frames_.back().t_ns) + " ns (timestamps must increase strictly)");
  }
  const std::string at = "frame at t=" + std::to_string(t_ns) + " ns: ";
  if (image_grey.empty() || image_grey.type() != CV_8UC1) {
    ThrowFileError(csv, at + "expected a non-empty 8-bit grey image (CV_8UC1)");
  }
  if (!frame_size_.empty() && image_grey.size() != frame_size_) {
    ThrowFileError(csv, at + "image is " + SizeText(image_grey.size()) +
                            " px, earlier frames are " + SizeText(frame_size_));
  }
  if (camera_ && image_grey.size() != CalibratedSize(*camera_)) {
    ThrowFileError(csv, at + "image is " + SizeText(image_grey.size()) +
                            " px, the calibration's resolution is " +
                            SizeText(CalibratedSize(*camera_)));
  }
  CameraFrameRef ref;
  ref.t_ns = t_ns;
  ref.path =
      (fs::path(layout_.CameraImageDir()) / (std::to_string(t_ns) + kImageExtension)).string();
  std::vector<uchar> png;
  if (!cv::imencode(kImageExtension, image_grey, png))
    ThrowFileError(ref.path, "cannot encode image");
  AtomicFileWriter writer(ref.path);
  writer.stream().write(reinterpret_cast<const char*>(png.data()),
                        static_cast<std::streamsize>(png.size()));
  writer.Commit();
  frame_size_ = image_grey.size();
  frames_.push_back(ref);
  return ref;
}

void DatasetWriter::AddInertial(const InertialSample& sample) {
  RequireOpen(layout_.InertialCsv());
  RequireAfterLast(layout_.InertialCsv(), inertial_, sample.t_ns);
  RequireFinite(layout_.InertialCsv(), sample.t_ns, sample.w_S_radps);
  RequireFinite(layout_.InertialCsv(), sample.t_ns, sample.f_S_mps2);
  inertial_.push_back(sample);
}

void DatasetWriter::AddOrientation(const OrientationSample& sample) {
  RequireOpen(layout_.OrientationCsv());
  RequireAfterLast(layout_.OrientationCsv(), orientation_, sample.t_ns);
  RequireFinite(layout_.OrientationCsv(), sample.t_ns, sample.q_OS.coeffs());
  orientation_.push_back(sample);
}

void DatasetWriter::AddGroundTruth(const EurocGroundTruthSample& sample) {
  const std::string csv = layout_.GroundTruthCsv();
  RequireOpen(csv);
  RequireAfter(csv, ground_truth_.empty(),
               ground_truth_.empty() ? 0 : ground_truth_.back().pose.t_ns, sample.pose.t_ns);
  for (const Eigen::Vector3d& part :
       {sample.pose.p_RB, sample.v_RB_mps, sample.gyro_bias_radps, sample.accel_bias_mps2}) {
    RequireFinite(csv, sample.pose.t_ns, part);
  }
  RequireFinite(csv, sample.pose.t_ns, sample.pose.q_RB.coeffs());
  ground_truth_.push_back(sample);
}

void DatasetWriter::AddMarkerEvent(const MarkerEvent& event) {
  RequireOpen(layout_.MarkerEventsCsv());
  RequireAfterLast(layout_.MarkerEventsCsv(), marker_events_, event.t_ns);
  marker_events_.push_back(event);
}

void DatasetWriter::Finish() {
  RequireOpen(layout_.root());
  // Check the relations between streams before writing, so a refused dataset leaves no tables.
  if (!camera_)
    ThrowFileError(layout_.CameraYaml(), "no camera calibration was set (SetCameraCalibration)");
  if (!inertial_calibration_) {
    ThrowFileError(layout_.InertialYaml(),
                   "no inertial calibration was set (SetInertialCalibration)");
  }
  if (!frame_size_.empty() && frame_size_ != CalibratedSize(*camera_)) {
    ThrowFileError(layout_.CameraYaml(), "the frames are " + SizeText(frame_size_) +
                                             " px but the calibration's resolution is " +
                                             SizeText(CalibratedSize(*camera_)));
  }
  if (!orientation_.empty() && !orientation_calibration_) {
    ThrowFileError(
        layout_.OrientationYaml(),
        "orientation samples were added but no calibration was set (SetOrientationCalibration)");
  }
  if (markers_) {
    for (const MarkerEvent& event : marker_events_) {
      if (markers_->FindMarker(event.marker_id) == nullptr) {
        ThrowFileError(layout_.MarkerEventsCsv(),
                       "marker id " + std::to_string(event.marker_id) +
                           " is not among the markers given to SetMarkers");
      }
    }
  }

  WriteCameraSensorYaml(layout_.CameraYaml(), *camera_);
  WriteInertialSensorYaml(layout_.InertialYaml(), *inertial_calibration_);
  WriteInertialCsv(layout_.InertialCsv(), inertial_);
  if (orientation_calibration_) {
    CreateFolder(layout_.OrientationDir());
    WriteOrientationSensorYaml(layout_.OrientationYaml(), *orientation_calibration_);
    WriteOrientationCsv(layout_.OrientationCsv(), orientation_);
  }
  if (!ground_truth_.empty()) {
    CreateFolder(layout_.GroundTruthDir());
    WriteEurocGroundTruthCsv(layout_.GroundTruthCsv(), ground_truth_);
  }
  if (markers_) WriteMarkerMap(layout_.MarkerMapYaml(), *markers_);
  if (!marker_events_.empty()) WriteMarkerEvents(layout_.MarkerEventsCsv(), marker_events_);
  // Last, so the folder becomes a loadable dataset only once everything else is in place.
  WriteCameraIndex(layout_.CameraCsv(), frames_);
  finished_ = true;
}

void WriteDataset(const Dataset& dataset, const std::string& dir,
                  const FrameImageProvider& image_of) {
  DatasetWriter writer(dir);
  writer.SetCameraCalibration(dataset.camera);
  writer.SetInertialCalibration(dataset.inertial_calibration);
  if (dataset.orientation_calibration)
    writer.SetOrientationCalibration(*dataset.orientation_calibration);
  if (!dataset.markers.empty()) writer.SetMarkers(dataset.markers);
  for (const CameraFrameRef& frame : dataset.frames) {
    const cv::Mat image =
        image_of ? image_of(frame) : LoadCameraFrame(frame, dataset.image_size()).image;
    writer.AddCameraFrame(frame.t_ns, image);
  }
  for (const InertialSample& sample : dataset.inertial) writer.AddInertial(sample);
  for (const OrientationSample& sample : dataset.orientation) writer.AddOrientation(sample);
  for (const EurocGroundTruthSample& sample : dataset.ground_truth) writer.AddGroundTruth(sample);
  for (const MarkerEvent& event : dataset.marker_events) writer.AddMarkerEvent(event);
  writer.Finish();
}

}  // namespace mimic::core
