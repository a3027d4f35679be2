#include "core/sensor_yaml.h"

#include <cmath>
#include <initializer_list>
#include <sstream>

#include "core/error.h"
#include "core/number_format.h"
#include "core/text_table.h"

namespace mimic::core {

namespace {

constexpr int kHomogeneousSize = 4;

// Builds the text of one sensor.yaml; the caller commits it with AtomicFileWriter.
class SensorYamlText {
 public:
  SensorYamlText(std::string path, const std::string& sensor_type, const std::string& comment)
      : path_(std::move(path)) {
    text_ << "%YAML:1.0\n"
          << "# Written by mimic in EuRoC's sensor.yaml format.\n"
          << "sensor_type: " << sensor_type << "\n"
          << "comment: " << comment << "\n";
  }

  void Comment(const std::string& comment) { text_ << "\n# " << comment << "\n"; }

  void Real(const std::string& key, double value, const std::string& unit_comment = "") {
    text_ << key << ": " << Checked(key, value);
    if (!unit_comment.empty()) text_ << "  # " << unit_comment;
    text_ << "\n";
  }

  void Word(const std::string& key, const std::string& value) {
    text_ << key << ": " << value << "\n";
  }

  void Integers(const std::string& key, std::initializer_list<int> values) {
    text_ << key << ": [";
    const char* separator = "";
    for (const int v : values) {
      text_ << separator << v;
      separator = ", ";
    }
    text_ << "]\n";
  }

  template <typename Vector>
  void Reals(const std::string& key, const Vector& values, const std::string& unit_comment = "") {
    text_ << key << ": [";
    for (int i = 0; i < static_cast<int>(values.size()); ++i) {
      text_ << (i == 0 ? "" : ", ") << Checked(key, values[i]);
    }
    text_ << "]";
    if (!unit_comment.empty()) text_ << "  # " << unit_comment;
    text_ << "\n";
  }

  // EuRoC's form: a map of cols, rows and the row-major data, one matrix row per text line.
  void Pose(const std::string& key, const Eigen::Isometry3d& T) {
    text_ << key << ":\n  cols: " << kHomogeneousSize << "\n  rows: " << kHomogeneousSize
          << "\n  data: [";
    for (int r = 0; r < kHomogeneousSize; ++r) {
      for (int c = 0; c < kHomogeneousSize; ++c) {
        const bool last = r == kHomogeneousSize - 1 && c == kHomogeneousSize - 1;
        const bool row_end = c == kHomogeneousSize - 1;
        text_ << Checked(key, T.matrix()(r, c)) << (last ? "]\n" : row_end ? ",\n         " : ", ");
      }
    }
  }

  void Commit() {
    AtomicFileWriter writer(path_);
    writer.stream() << text_.str();
    writer.Commit();
  }

 private:
  std::string Checked(const std::string& key, double value) const {
    if (!std::isfinite(value)) ThrowFileError(path_, "key '" + key + "': value is not finite");
    return FormatYamlReal(value);
  }

  std::string path_;
  std::ostringstream text_;
};

const char* DistortionModelName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kRadialTangential:
      return "radial-tangential";
    case DistortionModel::kDavisonRadial:
      return "davison-radial";
    case DistortionModel::kNone:
      break;
  }
  return "none";
}

}  // namespace

void WriteCameraSensorYaml(const std::string& path, const CameraCalibration& calib) {
  if (calib.width_px <= 0 || calib.height_px <= 0) {
    ThrowFileError(path, "key 'resolution': width and height must be positive");
  }
  SensorYamlText yaml(path, "camera", "mimic interface camera");
  yaml.Comment("Sensor extrinsics wrt. the body-frame.");
  yaml.Pose("T_BS", calib.T_BS);
  yaml.Comment("Camera specific definitions.");
  yaml.Real("rate_hz", calib.rate_hz, "0 = unknown");
  yaml.Integers("resolution", {calib.width_px, calib.height_px});
  yaml.Word("camera_model", "pinhole");
  yaml.Reals("intrinsics", Eigen::Vector4d(calib.fu_px, calib.fv_px, calib.cu_px, calib.cv_px),
             "fu, fv, cu, cv");
  yaml.Word("distortion_model", DistortionModelName(calib.distortion));
  if (calib.distortion == DistortionModel::kRadialTangential) {
    yaml.Reals("distortion_coefficients", calib.radtan, "k1, k2, p1, p2");
  } else if (calib.distortion == DistortionModel::kDavisonRadial) {
    yaml.Reals("distortion_coefficients", Eigen::Matrix<double, 1, 1>(calib.kd1_per_px2),
               "kd1 [px^-2]");
  }
  yaml.Comment("Image formation (0 = unknown).");
  yaml.Real("exposure_s", calib.exposure_s, "shutter time [s]");
  yaml.Real("noise_sigma_grey", calib.noise_sigma_grey, "additive image noise std [grey levels]");
  yaml.Commit();
}

void WriteInertialSensorYaml(const std::string& path, const InertialCalibration& calib) {
  SensorYamlText yaml(path, "imu", "mimic interface accelerometer and gyroscope");
  yaml.Comment("Sensor extrinsics wrt. the body-frame.");
  yaml.Pose("T_BS", calib.T_BS);
  yaml.Real("rate_hz", calib.rate_hz, "0 = unknown");
  yaml.Comment("inertial sensor noise model parameters (static)");
  yaml.Real("gyroscope_noise_density", calib.gyroscope_noise_density, "[ rad / s / sqrt(Hz) ]");
  yaml.Real("gyroscope_random_walk", calib.gyroscope_random_walk, "[ rad / s^2 / sqrt(Hz) ]");
  yaml.Real("accelerometer_noise_density", calib.accelerometer_noise_density,
            "[ m / s^2 / sqrt(Hz) ]");
  yaml.Real("accelerometer_random_walk", calib.accelerometer_random_walk, "[ m / s^3 / sqrt(Hz) ]");
  yaml.Commit();
}

void WriteOrientationSensorYaml(const std::string& path, const OrientationCalibration& calib) {
  SensorYamlText yaml(path, "orientation", "mimic interface orientation sensor (q^OS)");
  yaml.Comment("Sensor extrinsics wrt. the body-frame.");
  yaml.Pose("T_BS", calib.T_BS);
  yaml.Real("rate_hz", calib.rate_hz, "0 = unknown");
  yaml.Comment("orientation sensor noise model parameters (RMS)");
  yaml.Real("pitch_roll_noise_rad", calib.pitch_roll_noise_rad, "[ rad ]");
  yaml.Real("yaw_noise_rad", calib.yaw_noise_rad, "[ rad ]");
  yaml.Real("resolution_rad", calib.resolution_rad, "[ rad ]");
  yaml.Commit();
}

}  // namespace mimic::core
