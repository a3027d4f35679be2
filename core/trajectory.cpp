#include "core/trajectory.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/number_format.h"
#include "core/text_table.h"

namespace mimic::core {

namespace {

constexpr int kTumColumns = 8;     // t tx ty tz qx qy qz qw
constexpr int kKittiColumns = 12;  // r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz
constexpr int kEurocColumns = 17;  // t, p xyz, q wxyz, v xyz, bw xyz, ba xyz
constexpr int kFractionDigits = 9;  // nanoseconds
constexpr std::int64_t kPowersOfTen[kFractionDigits + 1] = {
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};
// A quaternion shorter than this carries no rotation worth normalizing: the row is corrupt.
constexpr double kMinQuaternionNorm = 1e-6;
// A quaternion whose squared norm is this close to 1 is unit to machine precision; it is kept
// bit for bit, so that writing and reading a trajectory back is exact.
constexpr double kUnitSquaredNormTolerance = 4.0 * std::numeric_limits<double>::epsilon();

void RequireExactFields(const TableReader& reader, int n, const char* format) {
  if (reader.size() != n) {
    reader.Fail("row has " + std::to_string(reader.size()) + " fields, expected " +
                std::to_string(n) + " for the " + format + " format");
  }
}

// Parses decimal seconds ("1311868164.363181") into nanoseconds without going through a
// double: a double holds only ~16 digits, so epoch stamps would be off by up to ~100 ns.
// Returns false when the text is not a plain decimal (e.g. has an exponent) or overflows.
bool ParseDecimalSeconds(const std::string& text, Timestamp_ns* t_ns) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
    negative = text[i] == '-';
    ++i;
  }
  constexpr std::int64_t kMaxSeconds =
      std::numeric_limits<std::int64_t>::max() / kPowersOfTen[kFractionDigits] - 1;
  std::int64_t seconds = 0;
  int integer_digits = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
    seconds = seconds * 10 + (text[i] - '0');
    if (seconds > kMaxSeconds) return false;
    ++integer_digits;
    ++i;
  }
  std::int64_t fraction = 0;
  int fraction_digits = 0;
  bool round_up = false;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      if (fraction_digits < kFractionDigits) {
        fraction = fraction * 10 + (text[i] - '0');
      } else if (fraction_digits == kFractionDigits) {
        round_up = text[i] >= '5';  // round half away from zero at the nanosecond
      }
      ++fraction_digits;
      ++i;
    }
  }
  if (i != text.size() || (integer_digits == 0 && fraction_digits == 0)) return false;
  const int kept = fraction_digits < kFractionDigits ? fraction_digits : kFractionDigits;
  fraction *= kPowersOfTen[kFractionDigits - kept];
  std::int64_t value = seconds * kPowersOfTen[kFractionDigits] + fraction + (round_up ? 1 : 0);
  *t_ns = negative ? -value : value;
  return true;
}

Timestamp_ns ReadSecondsField(const TableReader& reader, int column) {
  Timestamp_ns t_ns = 0;
  if (ParseDecimalSeconds(reader.String(column), &t_ns)) return t_ns;
  // Exponent notation and the like: a double is as exact as such a file can be.
  const double t_s = reader.Double(column);
  constexpr double kMaxRepresentableSeconds =
      static_cast<double>(std::numeric_limits<std::int64_t>::max()) / kNanosecondsPerSecond;
  if (std::abs(t_s) >= kMaxRepresentableSeconds) {
    reader.Fail("column " + std::to_string(column + 1) + ": timestamp '" +
                reader.String(column) + "' is out of range");
  }
  return SecondsToNanoseconds(t_s);
}

Eigen::Quaterniond NormalizedQuaternion(const TableReader& reader, double w, double x, double y,
                                        double z) {
  Eigen::Quaterniond q(w, x, y, z);
  const double squared_norm = q.squaredNorm();
  if (!(std::sqrt(squared_norm) >= kMinQuaternionNorm)) {
    reader.Fail("quaternion has (near) zero norm; cannot normalize");
  }
  if (std::abs(squared_norm - 1.0) > kUnitSquaredNormTolerance) q.normalize();
  return q;
}

void RequireNotBackwards(const TableReader& reader, Timestamp_ns previous_ns, Timestamp_ns t_ns,
                         bool has_previous) {
  if (has_previous && t_ns < previous_ns) {
    reader.Fail("timestamp " + std::to_string(t_ns) + " ns goes backwards (previous row " +
                std::to_string(previous_ns) + " ns)");
  }
}

// The rotation nearest (in Frobenius norm) to a 3x3 matrix that is only nearly orthonormal,
// as KITTI's 9-digit text is: R = U V^T, with the sign fixed so that det R = +1.
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace

Trajectory ReadTumTrajectory(const std::string& path) {
  TableReader reader(path, ' ');
  Trajectory trajectory;
  while (reader.Next()) {
    RequireExactFields(reader, kTumColumns, "TUM (t tx ty tz qx qy qz qw)");
    StampedPose pose;
    pose.t_ns = ReadSecondsField(reader, 0);
    RequireNotBackwards(reader, trajectory.empty() ? 0 : trajectory.back().t_ns, pose.t_ns,
                        !trajectory.empty());
    pose.p_RB = Eigen::Vector3d(reader.Double(1), reader.Double(2), reader.Double(3));
    // TUM stores the quaternion x y z w.
    pose.q_RB = NormalizedQuaternion(reader, reader.Double(7), reader.Double(4), reader.Double(5),
                                     reader.Double(6));
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory ReadKittiTrajectory(const std::string& path, Timestamp_ns period_ns) {
  if (period_ns <= 0) ThrowFileError(path, "KITTI pose period must be positive");
  TableReader reader(path, ' ');
  Trajectory trajectory;
  while (reader.Next()) {
    RequireExactFields(reader, kKittiColumns, "KITTI (row-major 3x4 [R|t])");
    Eigen::Matrix<double, 3, 4> T_RB;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) T_RB(row, col) = reader.Double(row * 4 + col);
    }
    const Eigen::Matrix3d R_RB = NearestRotation(T_RB.leftCols<3>());
    StampedPose pose;
    pose.t_ns = static_cast<Timestamp_ns>(trajectory.size()) * period_ns;
    pose.p_RB = T_RB.col(3);
    pose.q_RB = Eigen::Quaterniond(R_RB).normalized();
    trajectory.push_back(pose);
  }
  return trajectory;
}

std::vector<EurocGroundTruthSample> ReadEurocGroundTruth(const std::string& path) {
  TableReader reader(path, ',');
  std::vector<EurocGroundTruthSample> samples;
  while (reader.Next()) {
    RequireExactFields(reader, kEurocColumns, "EuRoC ground truth");
    EurocGroundTruthSample sample;
    sample.pose.t_ns = reader.Int64(0);
    RequireNotBackwards(reader, samples.empty() ? 0 : samples.back().pose.t_ns, sample.pose.t_ns,
                        !samples.empty());
    sample.pose.p_RB = Eigen::Vector3d(reader.Double(1), reader.Double(2), reader.Double(3));
    sample.pose.q_RB = NormalizedQuaternion(reader, reader.Double(4), reader.Double(5),
                                            reader.Double(6), reader.Double(7));
    sample.v_RB_mps = Eigen::Vector3d(reader.Double(8), reader.Double(9), reader.Double(10));
    sample.gyro_bias_radps = Eigen::Vector3d(reader.Double(11), reader.Double(12), reader.Double(13));
    sample.accel_bias_mps2 = Eigen::Vector3d(reader.Double(14), reader.Double(15), reader.Double(16));
    samples.push_back(sample);
  }
  return samples;
}

Trajectory PosesOf(const std::vector<EurocGroundTruthSample>& samples) {
  Trajectory trajectory;
  trajectory.reserve(samples.size());
  for (const EurocGroundTruthSample& sample : samples) trajectory.push_back(sample.pose);
  return trajectory;
}

std::optional<StampedPose> InterpolatePose(const Trajectory& poses, Timestamp_ns t_ns) {
  if (poses.empty() || t_ns < poses.front().t_ns || t_ns > poses.back().t_ns) return std::nullopt;
  const auto after = std::lower_bound(
      poses.begin(), poses.end(), t_ns,
      [](const StampedPose& pose, Timestamp_ns t) { return pose.t_ns < t; });
  if (after->t_ns == t_ns) return *after;
  const StampedPose& b = *after;
  const StampedPose& a = *(after - 1);
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  StampedPose pose;
  pose.t_ns = t_ns;
  pose.p_RB = a.p_RB + s * (b.p_RB - a.p_RB);
  pose.q_RB = a.q_RB.normalized().slerp(s, b.q_RB.normalized()).normalized();
  return pose;
}

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const StampedPose& pose = trajectory[i];
    const bool finite = pose.p_RB.allFinite() && pose.q_RB.coeffs().allFinite();
    if (!finite) ThrowFileError(path, "pose " + std::to_string(i) + " is not finite; not written");
    if (i > 0 && pose.t_ns < trajectory[i - 1].t_ns) {
      ThrowFileError(path, "pose " + std::to_string(i) + ": timestamps go backwards; not written");
    }
  }
  AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (const StampedPose& pose : trajectory) {
    // The stamp is written from its integer nanoseconds, so it is exact (no double rounding).
    const std::int64_t magnitude_ns = pose.t_ns < 0 ? -pose.t_ns : pose.t_ns;
    char stamp[48];
    std::snprintf(stamp, sizeof(stamp), "%s%" PRId64 ".%09" PRId64, pose.t_ns < 0 ? "-" : "",
                  magnitude_ns / kPowersOfTen[kFractionDigits],
                  magnitude_ns % kPowersOfTen[kFractionDigits]);
    // Values in their shortest text that reads back as the same double.
    out << stamp;
    for (const double value : {pose.p_RB.x(), pose.p_RB.y(), pose.p_RB.z(), pose.q_RB.x(),
                               pose.q_RB.y(), pose.q_RB.z(), pose.q_RB.w()}) {
      out << ' ' << FormatExact(value);
    }
    out << '\n';
  }
  writer.Commit();
}

}  // namespace mimic::core
