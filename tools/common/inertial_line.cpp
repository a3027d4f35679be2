#include "tools/common/inertial_line.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/error.h"

namespace mimic::tools {

namespace {

constexpr int kImuFields = 8;     // imu, t, 3 rates, 3 forces
constexpr int kOrientFields = 6;  // orient, t, 4 quaternion components

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool ParseInt64(std::string_view s, std::int64_t* value) {
  s = Trim(s);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  return ec == std::errc() && end == s.data() + s.size();
}

bool ParseDouble(std::string_view s, double* value) {
  s = Trim(s);
  constexpr std::size_t kMaxNumberChars = 64;
  if (s.empty() || s.size() >= kMaxNumberChars) return false;
  char buffer[kMaxNumberChars];
  std::memcpy(buffer, s.data(), s.size());
  buffer[s.size()] = '\0';
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(buffer, &end);
  return end == buffer + s.size() && errno != ERANGE;
}

// Reads fields[first..first+n) as finite doubles into `values`.
bool ParseValues(const std::vector<std::string_view>& fields, std::size_t first, int n, double* values,
                 std::string* error) {
  for (int k = 0; k < n; ++k) {
    if (!ParseDouble(fields[first + k], &values[k])) {
      *error = "field " + std::to_string(first + k + 1) + " '" + std::string(Trim(fields[first + k])) +
               "' is not a number";
      return false;
    }
    if (!std::isfinite(values[k])) {
      *error = "field " + std::to_string(first + k + 1) + " is not finite";
      return false;
    }
  }
  return true;
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return buffer;
}

}  // namespace

bool ParseInertialLine(std::string_view line, double quaternion_norm_tolerance, ParsedInertialLine* out,
                       std::string* error) {
  *out = ParsedInertialLine();
  line = Trim(line);
  if (line.empty() || line.front() == '#') return true;  // kSkip
  if (line == "end") {
    out->kind = ParsedInertialLine::Kind::kEnd;
    return true;
  }
  const std::vector<std::string_view> fields = Split(line);
  const std::string_view type = Trim(fields[0]);
  std::int64_t t_ns = 0;
  if (type == "imu") {
    if (fields.size() != kImuFields) {
      *error = "imu: expected " + std::to_string(kImuFields) + " fields, got " + std::to_string(fields.size());
      return false;
    }
    if (!ParseInt64(fields[1], &t_ns)) {
      *error = "field 2 '" + std::string(Trim(fields[1])) + "' is not an integer timestamp [ns]";
      return false;
    }
    double v[6];
    if (!ParseValues(fields, 2, 6, v, error)) return false;
    out->kind = ParsedInertialLine::Kind::kInertial;
    out->inertial.t_ns = t_ns;
    out->inertial.w_S_radps = Eigen::Vector3d(v[0], v[1], v[2]);
    out->inertial.f_S_mps2 = Eigen::Vector3d(v[3], v[4], v[5]);
    return true;
  }
  if (type == "orient") {
    if (fields.size() != kOrientFields) {
      *error = "orient: expected " + std::to_string(kOrientFields) + " fields, got " + std::to_string(fields.size());
      return false;
    }
    if (!ParseInt64(fields[1], &t_ns)) {
      *error = "field 2 '" + std::string(Trim(fields[1])) + "' is not an integer timestamp [ns]";
      return false;
    }
    double q[4];
    if (!ParseValues(fields, 2, 4, q, error)) return false;
    const Eigen::Quaterniond q_OS(q[0], q[1], q[2], q[3]);
    const double norm = q_OS.norm();
    if (!(std::abs(norm - 1.0) <= quaternion_norm_tolerance)) {
      *error = "quaternion norm " + Number(norm) + " is not 1";
      return false;
    }
    out->kind = ParsedInertialLine::Kind::kOrientation;
    out->orientation.t_ns = t_ns;
    out->orientation.q_OS = q_OS.normalized();
    return true;
  }
  *error = "unknown sample type '" + std::string(type) + "' (imu, orient or end)";
  return false;
}

std::string FormatInertialLine(const core::InertialSample& s) {
  return "imu," + std::to_string(s.t_ns) + "," + Number(s.w_S_radps.x()) + "," + Number(s.w_S_radps.y()) + "," +
         Number(s.w_S_radps.z()) + "," + Number(s.f_S_mps2.x()) + "," + Number(s.f_S_mps2.y()) + "," +
         Number(s.f_S_mps2.z()) + "\n";
}

std::string FormatOrientationLine(const core::OrientationSample& s) {
  return "orient," + std::to_string(s.t_ns) + "," + Number(s.q_OS.w()) + "," + Number(s.q_OS.x()) + "," +
         Number(s.q_OS.y()) + "," + Number(s.q_OS.z()) + "\n";
}
bool ParseUdpUrl(const std::string& url, std::string* host, int* port) {
  const std::string scheme = "udp://";
  if (url.rfind(scheme, 0) != 0) return false;
  const std::string rest = url.substr(scheme.size());
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= rest.size()) {
    throw core::Error(url + ": expected udp://HOST:PORT");
  }
  std::int64_t value = 0;
  constexpr std::int64_t kMaxPort = 65535;
  if (!ParseInt64(rest.substr(colon + 1), &value) || value < 0 || value > kMaxPort) {
    throw core::Error(url + ": the port must be an integer in 0..65535");
  }
  *host = rest.substr(0, colon);
  if (host->size() >= 2 && host->front() == '[' && host->back() == ']') *host = host->substr(1, host->size() - 2);
  *port = static_cast<int>(value);
  return true;
}

}  // namespace mimic::tools
