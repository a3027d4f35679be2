#include "core/sensor_csv.h"

#include <cmath>
#include <filesystem>
#include <ostream>

#include "core/error.h"
#include "core/number_format.h"
#include "core/text_table.h"

namespace mimic::core {

namespace {

namespace fs = std::filesystem;

const char* const kCameraHeader = "#timestamp [ns],filename";
const char* const kInertialHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";
const char* const kOrientationHeader = "#timestamp [ns],q_w,q_x,q_y,q_z";
const char* const kGroundTruthHeader =
    "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
    "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
    "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
    "b_a_RS_S_z [m s^-2]";

constexpr int kTimestampColumn = 0;
constexpr int kCameraColumns = 2;
constexpr int kFilenameColumn = 1;
constexpr int kInertialColumns = 7;
constexpr int kFirstGyroColumn = 1;
constexpr int kFirstAccelColumn = 4;
constexpr int kOrientationColumns = 5;
constexpr int kQuaternionWColumn = 1;
constexpr int kGroundTruthColumns = 17;
// Sensors print quaternions to 4-6 digits; a norm further from 1 than this means the columns
// are not a quaternion (wrong file or column order), not rounding.
constexpr double kUnitNormTolerance = 1e-2;

void RequireExactFields(const TableReader& reader, int n) {
  if (reader.size() != n) {
    reader.Fail("row has " + std::to_string(reader.size()) + " fields, expected " +
                std::to_string(n) + (reader.size() < n ? " (truncated row?)" : ""));
  }
}

// Reads the timestamp column and checks it increases strictly over `previous_ns`.
Timestamp_ns ReadIncreasingTimestamp(const TableReader& reader, bool first,
                                     Timestamp_ns previous_ns) {
  const Timestamp_ns t_ns = reader.Int64(kTimestampColumn);
  if (!first && t_ns <= previous_ns) {
    reader.Fail("timestamp " + std::to_string(t_ns) + " is not after the previous row's " +
                std::to_string(previous_ns) + " (timestamps must increase strictly)");
  }
  return t_ns;
}

Eigen::Vector3d ReadVector3(const TableReader& reader, int first_column) {
  return Eigen::Vector3d(reader.Double(first_column), reader.Double(first_column + 1),
                         reader.Double(first_column + 2));
}

// Writers refuse values the readers would refuse, so a written file always reads back.
void CheckFinite(const std::string& path, Timestamp_ns t_ns, const Eigen::VectorXd& values) {
  if (!values.allFinite()) {
    ThrowFileError(path, "sample at t=" + std::to_string(t_ns) + " ns has a non-finite value");
  }
}

void CheckIncreasing(const std::string& path, bool first, Timestamp_ns previous_ns,
                     Timestamp_ns t_ns) {
  if (!first && t_ns <= previous_ns) {
    ThrowFileError(path, "sample at t=" + std::to_string(t_ns) +
                             " ns is not after the previous one at " + std::to_string(previous_ns) +
                             " ns (timestamps must increase strictly)");
  }
}

void WriteReals(std::ostream& out, const Eigen::VectorXd& values) {
  for (int i = 0; i < values.size(); ++i) out << "," << FormatExact(values[i]);
}

}  // namespace

std::vector<CameraFrameRef> ReadCameraIndex(const std::string& csv_path,
                                            const std::string& image_dir) {
  TableReader reader(csv_path, ',');
  std::vector<CameraFrameRef> frames;
  while (reader.Next()) {
    RequireExactFields(reader, kCameraColumns);
    CameraFrameRef frame;
    frame.t_ns =
        ReadIncreasingTimestamp(reader, frames.empty(), frames.empty() ? 0 : frames.back().t_ns);
    const std::string& filename = reader.String(kFilenameColumn);
    const fs::path name(filename);
    if (filename.empty() || name.filename() != name) {
      reader.Fail("filename '" + filename + "' must be a plain file name inside " + image_dir);
    }
    if (name.stem().string() != std::to_string(frame.t_ns)) {
      reader.Fail("filename '" + filename + "' does not match the timestamp " +
                  std::to_string(frame.t_ns) + " (EuRoC names each image <timestamp>.png)");
    }
    frame.path = (fs::path(image_dir) / name).string();
    std::error_code ec;
    if (!fs::is_regular_file(frame.path, ec)) reader.Fail("image not found: " + frame.path);
    frames.push_back(std::move(frame));
  }
  return frames;
}

void WriteCameraIndex(const std::string& csv_path, const std::vector<CameraFrameRef>& frames) {
  AtomicFileWriter writer(csv_path);
  writer.stream() << kCameraHeader << "\n";
  for (const CameraFrameRef& frame : frames) {
    writer.stream() << frame.t_ns << "," << fs::path(frame.path).filename().string() << "\n";
  }
  writer.Commit();
}

std::vector<InertialSample> ReadInertialCsv(const std::string& path, const SensorRanges& ranges) {
  TableReader reader(path, ',');
  std::vector<InertialSample> samples;
  while (reader.Next()) {
    RequireExactFields(reader, kInertialColumns);
    InertialSample sample;
    sample.t_ns =
        ReadIncreasingTimestamp(reader, samples.empty(), samples.empty() ? 0 : samples.back().t_ns);
    sample.w_S_radps = ReadVector3(reader, kFirstGyroColumn);
    sample.f_S_mps2 = ReadVector3(reader, kFirstAccelColumn);
    const std::string problem = InertialSampleProblem(sample, ranges);
    if (!problem.empty()) reader.Fail(problem + " (sensor_ranges in the config)");
    samples.push_back(sample);
  }
  return samples;
}

void WriteInertialCsv(const std::string& path, const std::vector<InertialSample>& samples) {
  AtomicFileWriter writer(path);
  writer.stream() << kInertialHeader << "\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const InertialSample& s = samples[i];
    CheckIncreasing(path, i == 0, i == 0 ? 0 : samples[i - 1].t_ns, s.t_ns);
    CheckFinite(path, s.t_ns, s.w_S_radps);
    CheckFinite(path, s.t_ns, s.f_S_mps2);
    writer.stream() << s.t_ns;
    WriteReals(writer.stream(), s.w_S_radps);
    WriteReals(writer.stream(), s.f_S_mps2);
    writer.stream() << "\n";
  }
  writer.Commit();
}

std::vector<OrientationSample> ReadOrientationCsv(const std::string& path, bool normalize) {
  TableReader reader(path, ',');
  std::vector<OrientationSample> samples;
  while (reader.Next()) {
    RequireExactFields(reader, kOrientationColumns);
    OrientationSample sample;
    sample.t_ns =
        ReadIncreasingTimestamp(reader, samples.empty(), samples.empty() ? 0 : samples.back().t_ns);
    const int w = kQuaternionWColumn;
    const Eigen::Quaterniond q_OS(reader.Double(w), reader.Double(w + 1), reader.Double(w + 2),
                                  reader.Double(w + 3));
    if (std::abs(q_OS.norm() - 1.0) > kUnitNormTolerance) {
      reader.Fail("quaternion norm " + FormatExact(q_OS.norm()) +
                  " is not 1 (columns are q_w,q_x,q_y,q_z)");
    }
    sample.q_OS = normalize ? q_OS.normalized() : q_OS;
    samples.push_back(sample);
  }
  return samples;
}

void WriteOrientationCsv(const std::string& path, const std::vector<OrientationSample>& samples) {
  AtomicFileWriter writer(path);
  writer.stream() << kOrientationHeader << "\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const OrientationSample& s = samples[i];
    CheckIncreasing(path, i == 0, i == 0 ? 0 : samples[i - 1].t_ns, s.t_ns);
    const Eigen::Vector4d wxyz(s.q_OS.w(), s.q_OS.x(), s.q_OS.y(), s.q_OS.z());
    CheckFinite(path, s.t_ns, wxyz);
    writer.stream() << s.t_ns;
    WriteReals(writer.stream(), wxyz);
    writer.stream() << "\n";
  }
  writer.Commit();
}

void WriteEurocGroundTruthCsv(const std::string& path,
                              const std::vector<EurocGroundTruthSample>& samples) {
  AtomicFileWriter writer(path);
  writer.stream() << kGroundTruthHeader << "\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const EurocGroundTruthSample& s = samples[i];
    const Timestamp_ns t_ns = s.pose.t_ns;
    CheckIncreasing(path, i == 0, i == 0 ? 0 : samples[i - 1].pose.t_ns, t_ns);
    const Eigen::Quaterniond& q = s.pose.q_RB;
    Eigen::Matrix<double, kGroundTruthColumns - 1, 1> values;
    values << s.pose.p_RB, q.w(), q.x(), q.y(), q.z(), s.v_RB_mps, s.gyro_bias_radps,
        s.accel_bias_mps2;
    CheckFinite(path, t_ns, values);
    writer.stream() << t_ns;
    WriteReals(writer.stream(), values);
    writer.stream() << "\n";
  }
  writer.Commit();
}

}  // namespace mimic::core
