#pragma once
// The inertial line format (docs/live-sources.md), shared by mimic_teleop's live inertial source
// (tools/teleop/inertial_line_source.h) and mimic_imu_send, which writes it:
//   imu,<t_ns>,<wx>,<wy>,<wz>,<ax>,<ay>,<az>   angular rate [rad/s], specific force [m/s^2], in S
//   orient,<t_ns>,<qw>,<qx>,<qy>,<qz>           q_OS, Hamilton (w, x, y, z)
//   end                                          the sender is done: the stream ends
// One sample per line ('\n', a trailing '\r' is ignored); empty lines and lines starting with
// '#' are skipped. t_ns is the sender's time [ns], an integer.

#include <string>
#include <string_view>

#include "core/samples.h"

namespace mimic::tools {

struct ParsedInertialLine {
  enum class Kind { kSkip, kInertial, kOrientation, kEnd };
  Kind kind = Kind::kSkip;
  core::InertialSample inertial;
  core::OrientationSample orientation;
};

// Parses one line (without its '\n'). False, with *error saying why, when it is malformed.
// Quaternions are normalized; |norm − 1| > quaternion_norm_tolerance is malformed.
bool ParseInertialLine(std::string_view line, double quaternion_norm_tolerance, ParsedInertialLine* out,
                       std::string* error);

// The lines for a sample, with '\n'; values are written with 17 significant digits, so that
// parsing gives back exactly the same doubles.
std::string FormatInertialLine(const core::InertialSample& sample);
std::string FormatOrientationLine(const core::OrientationSample& sample);
inline constexpr const char* kEndLine = "end\n";

// "udp://HOST:PORT" -> host and port (port 0: any free port). False when not a udp:// URL;
// throws core::Error naming the URL when it is one but malformed.
bool ParseUdpUrl(const std::string& url, std::string* host, int* port);

}  // namespace mimic::tools
