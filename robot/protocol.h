#pragma once
// The robot protocol, version 1 (docs/robot-protocol.md is the specification; this is its one
// implementation, used by the client in robot/ and by mimic_robot_sim).
//
// TCP, one JSON object per '\n'-terminated line (robot/json_line.h). The client opens with a
// hello, the robot answers with its own hello (carrying its limits), then the client sends
// commands, each with a sequence number that the robot's ack or nack echoes. The robot reports
// its state unprompted at 10 Hz or more. Decoding is strict: a missing, mistyped or unknown
// field is an error with a reason from the list below.

#include <cstdint>
#include <string>
#include <string_view>

#include "core/time.h"
#include "robot/robot_command.h"

namespace mimic::robot {

inline constexpr char kProtocolName[] = "mimic-robot";
inline constexpr int kProtocolVersion = 1;
// Longest line either side accepts, newline included; every message of version 1 is far
// shorter. Longer lines are refused whole.
inline constexpr std::size_t kMaxLineBytes = 1024;
// The seq of a nack for a line whose seq could not be read.
inline constexpr std::int64_t kUnknownSeq = -1;

// Nack reason codes (with kReasonNonFinite and kReasonOutOfRange of robot_command.h). A reason
// on the wire is "CODE" or "CODE: detail".
inline constexpr char kReasonMalformed[] = "malformed";        // not one flat JSON object
inline constexpr char kReasonLineTooLong[] = "line_too_long";  // longer than kMaxLineBytes
inline constexpr char kReasonMissingField[] = "missing_field";
inline constexpr char kReasonWrongType[] = "wrong_type";
inline constexpr char kReasonUnknownField[] = "unknown_field";
inline constexpr char kReasonUnknownType[] = "unknown_type";      // "type" names no message
inline constexpr char kReasonHelloRequired[] = "hello_required";  // a command before hello
inline constexpr char kReasonUnsupportedProtocol[] = "unsupported_protocol";  // name/version

enum class MessageType { kHello, kMoveTo, kHead, kStop, kHeartbeat, kAck, kNack, kState };

// The wire name: "hello", "move_to", "head", "stop", "heartbeat", "ack", "nack", "state".
std::string MessageTypeName(MessageType type);

struct ClientHello {
  std::string client;  // who is speaking, for the robot's log
};

// The robot's hello: who it is and what it accepts.
struct RobotHello {
  std::string robot;
  CommandLimits limits;
  double heartbeat_timeout_s = 0.0;  // the robot stops when the client is silent this long
  double state_period_s = 0.0;       // a state message at least this often
};

// The robot's state: base pose and velocity in its frame WE, head angles.
struct RobotStateMessage {
  core::Timestamp_ns t_ns = 0;  // the robot's monotonic clock
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;      // heading about z^WE, 0 = along x^WE, positive to the left
  double v_mps = 0.0;        // forward speed (along the heading)
  double omega_radps = 0.0;  // turn rate about z^WE
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  bool moving = false;  // the base is moving (v or omega not zero)
  std::string mode;     // what the base is doing: "idle", "turning", "driving", ...
};

// A message from the client, as the robot reads it.
struct ClientMessage {
  MessageType type = MessageType::kHello;
  std::int64_t seq = kUnknownSeq;  // commands and heartbeats
  ClientHello hello;               // kHello
  RobotCommand command;            // kMoveTo, kHead, kStop
};

// A message from the robot, as the client reads it.
struct RobotMessage {
  MessageType type = MessageType::kHello;
  std::int64_t seq = kUnknownSeq;  // kAck, kNack
  std::string reason;              // kNack
  RobotHello hello;                // kHello
  RobotStateMessage state;         // kState
};

// ---- Client side ----------------------------------------------------------------------------
std::string EncodeClientHello(const ClientHello& hello);
// False (and *line untouched) when a value is not finite; validate with ValidateCommand first.
bool EncodeCommand(std::int64_t seq, const RobotCommand& command, std::string* line);
std::string EncodeHeartbeat(std::int64_t seq);
// False with *error set when the line is not a valid robot message.
bool DecodeRobotMessage(std::string_view line, RobotMessage* message, std::string* error);

// ---- Robot side -----------------------------------------------------------------------------
// False with *reason set (a nack reason) when the line is not a valid client message; then
// message->seq holds the line's seq when it could be read, kUnknownSeq otherwise. Range checks
// are the caller's (ValidateCommand with the robot's limits): decoding checks form only.
bool DecodeClientMessage(std::string_view line, ClientMessage* message, std::string* reason);
bool EncodeRobotHello(const RobotHello& hello, std::string* line);
std::string EncodeAck(std::int64_t seq);
std::string EncodeNack(std::int64_t seq, const std::string& reason);
bool EncodeState(const RobotStateMessage& state, std::string* line);

}  // namespace mimic::robot
