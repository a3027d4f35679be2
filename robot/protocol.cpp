#include "robot/protocol.h"

#include <limits>
#include <set>

#include "robot/json_line.h"

namespace mimic::robot {

namespace {

// Field names on the wire (docs/robot-protocol.md).
constexpr char kType[] = "type";
constexpr char kSeq[] = "seq";
constexpr char kProtocol[] = "protocol";
constexpr char kVersion[] = "version";
constexpr char kClient[] = "client";
constexpr char kRobot[] = "robot";
constexpr char kX[] = "x";
constexpr char kY[] = "y";
constexpr char kMaxSpeed[] = "max_speed";
constexpr char kPan[] = "pan";
constexpr char kTilt[] = "tilt";
constexpr char kReason[] = "reason";
constexpr char kMaxTarget[] = "max_target";
constexpr char kPanMin[] = "pan_min";
constexpr char kPanMax[] = "pan_max";
constexpr char kTiltMin[] = "tilt_min";
constexpr char kTiltMax[] = "tilt_max";
constexpr char kHeartbeatTimeout[] = "heartbeat_timeout";
constexpr char kStatePeriod[] = "state_period";
constexpr char kTime[] = "t_ns";
constexpr char kYaw[] = "yaw";
constexpr char kSpeed[] = "v";
constexpr char kOmega[] = "omega";
constexpr char kMoving[] = "moving";
constexpr char kMode[] = "mode";

constexpr MessageType kAllTypes[] = {
    MessageType::kHello,     MessageType::kMoveTo, MessageType::kHead, MessageType::kStop,
    MessageType::kHeartbeat, MessageType::kAck,    MessageType::kNack, MessageType::kState};

// True when `value` is an integer as written (no fraction, no exponent) that fits an int64;
// then *out holds it.
bool AsInt64(const JsonObject& value, std::int64_t* out) {
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return false;
    *out = static_cast<std::int64_t>(u);
    return true;
  }
  if (!value.is_number_integer()) return false;
  *out = value.get<std::int64_t>();
  return true;
}

// Typed, strict access to a parsed object: the first problem becomes the reason, and
// NoOtherFields() rejects any key no getter asked for.
class FieldReader {
 public:
  explicit FieldReader(const JsonObject& object) : object_(object) {}

  bool String(const char* key, std::string* out) {
    const JsonObject* v = Get(key, &JsonObject::is_string, "a string");
    if (v == nullptr) return false;
    *out = v->get<std::string>();
    return true;
  }
  bool Number(const char* key, double* out) {
    const JsonObject* v = Get(key, &JsonObject::is_number, "a number");
    if (v == nullptr) return false;
    *out = v->get<double>();
    return true;
  }
  bool Bool(const char* key, bool* out) {
    const JsonObject* v = Get(key, &JsonObject::is_boolean, "a boolean");
    if (v == nullptr) return false;
    *out = v->get<bool>();
    return true;
  }
  // An integer literal (no fraction, no exponent) that fits an int64.
  bool Integer(const char* key, std::int64_t* out) {
    const JsonObject* v = Get(key, &JsonObject::is_number, "a number");
    if (v == nullptr) return false;
    if (!AsInt64(*v, out)) return Fail(kReasonWrongType, std::string(key) + " must be an integer");
    return true;
  }
  // A non-negative integer (sequence numbers, versions, timestamps).
  bool Count(const char* key, std::int64_t* out) {
    std::int64_t value = 0;
    if (!Integer(key, &value)) return false;
    if (value < 0) return Fail(kReasonOutOfRange, std::string(key) + " must not be negative");
    *out = value;
    return true;
  }
  bool NoOtherFields() {
    for (const auto& field : object_.items()) {
      if (read_.count(field.key()) == 0) return Fail(kReasonUnknownField, field.key());
    }
    return true;
  }
  bool Fail(const char* code, const std::string& detail) {
    if (reason_.empty()) reason_ = std::string(code) + ": " + detail;
    return false;
  }
  const std::string& reason() const { return reason_; }

 private:
  const JsonObject* Get(const char* key, bool (JsonObject::*is_type)() const noexcept,
                        const char* type_name) {
    read_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end()) {
      Fail(kReasonMissingField, key);
      return nullptr;
    }
    if (!((*it).*is_type)()) {
      Fail(kReasonWrongType,
           std::string(key) + " must be " + type_name + ", got " + JsonTypeName(*it));
      return nullptr;
    }
    return &*it;
  }

  const JsonObject& object_;
  std::set<std::string> read_;
  std::string reason_;
};

bool TypeFromName(const std::string& name, MessageType* type) {
  for (MessageType t : kAllTypes) {
    if (MessageTypeName(t) == name) {
      *type = t;
      return true;
    }
  }
  return false;
}

// Parses the line and reads its "type"; false with *reason set otherwise.
bool ParseTyped(std::string_view line, JsonObject* object, MessageType* type, std::string* reason) {
  std::string error;
  if (!ParseJsonObject(line, object, &error)) {
    *reason = std::string(kReasonMalformed) + ": " + error;
    return false;
  }
  FieldReader fields(*object);
  std::string name;
  if (!fields.String(kType, &name)) {
    *reason = fields.reason();
    return false;
  }
  if (!TypeFromName(name, type)) {
    *reason = std::string(kReasonUnknownType) + ": '" + name + "'";
    return false;
  }
  return true;
}

// The protocol name and version of a hello.
bool ReadProtocol(FieldReader* fields) {
  std::string protocol;
  std::int64_t version = 0;
  if (!fields->String(kProtocol, &protocol) || !fields->Count(kVersion, &version)) return false;
  if (protocol != kProtocolName) {
    return fields->Fail(kReasonUnsupportedProtocol,
                        "protocol '" + protocol + "', expected '" + kProtocolName + "'");
  }
  if (version != kProtocolVersion) {
    return fields->Fail(
        kReasonUnsupportedProtocol,
        "version " + std::to_string(version) + ", expected " + std::to_string(kProtocolVersion));
  }
  return true;
}

// A message: its type, the protocol's name and version in a hello, then `fields` in order.
JsonObject Message(MessageType type, const JsonObject& fields) {
  JsonObject m = {{kType, MessageTypeName(type)}};
  if (type == MessageType::kHello) {
    m[kProtocol] = kProtocolName;
    m[kVersion] = kProtocolVersion;
  }
  for (const auto& field : fields.items()) m[field.key()] = field.value();
  return m;
}

// The line of a message that holds no number that could be non-finite.
std::string LineOf(const JsonObject& message) {
  std::string line;
  WriteJsonLine(message, &line);
  return line;
}

bool DecodeClientFields(MessageType type, FieldReader* f, ClientMessage* m) {
  switch (type) {
    case MessageType::kHello: return ReadProtocol(f) && f->String(kClient, &m->hello.client);
    case MessageType::kMoveTo:
      m->command.kind = CommandKind::kMove;
      return f->Number(kX, &m->command.x_m) && f->Number(kY, &m->command.y_m) &&
             f->Number(kMaxSpeed, &m->command.max_speed_mps);
    case MessageType::kHead:
      m->command.kind = CommandKind::kHead;
      return f->Number(kPan, &m->command.pan_rad) && f->Number(kTilt, &m->command.tilt_rad);
    case MessageType::kStop: m->command.kind = CommandKind::kStop; return true;
    case MessageType::kHeartbeat: return true;
    default:
      return f->Fail(kReasonUnknownType, "'" + MessageTypeName(type) + "' is not a client message");
  }
}

bool DecodeRobotFields(MessageType type, FieldReader* f, RobotMessage* m) {
  switch (type) {
    case MessageType::kHello: {
      CommandLimits& l = m->hello.limits;
      return ReadProtocol(f) && f->String(kRobot, &m->hello.robot) &&
             f->Number(kMaxTarget, &l.max_target_abs_m) && f->Number(kMaxSpeed, &l.max_speed_mps) &&
             f->Number(kPanMin, &l.pan_min_rad) && f->Number(kPanMax, &l.pan_max_rad) &&
             f->Number(kTiltMin, &l.tilt_min_rad) && f->Number(kTiltMax, &l.tilt_max_rad) &&
             f->Number(kHeartbeatTimeout, &m->hello.heartbeat_timeout_s) &&
             f->Number(kStatePeriod, &m->hello.state_period_s);
    }
    case MessageType::kAck: return f->Count(kSeq, &m->seq);
    case MessageType::kNack:
      // A nack for an unreadable line carries seq -1 (kUnknownSeq), so any integer is valid.
      return f->Integer(kSeq, &m->seq) && f->String(kReason, &m->reason);
    case MessageType::kState: {
      RobotStateMessage& s = m->state;
      std::int64_t t_ns = 0;
      const bool ok = f->Count(kTime, &t_ns) && f->Number(kX, &s.x_m) && f->Number(kY, &s.y_m) &&
                      f->Number(kYaw, &s.yaw_rad) && f->Number(kSpeed, &s.v_mps) &&
                      f->Number(kOmega, &s.omega_radps) && f->Number(kPan, &s.pan_rad) &&
                      f->Number(kTilt, &s.tilt_rad) && f->Bool(kMoving, &s.moving) &&
                      f->String(kMode, &s.mode);
      s.t_ns = t_ns;
      return ok;
    }
    default:
      return f->Fail(kReasonUnknownType, "'" + MessageTypeName(type) + "' is not a robot message");
  }
}

}  // namespace

std::string MessageTypeName(MessageType type) {
  switch (type) {
    case MessageType::kHello: return "hello";
    case MessageType::kMoveTo: return "move_to";
    case MessageType::kHead: return "head";
    case MessageType::kStop: return "stop";
    case MessageType::kHeartbeat: return "heartbeat";
    case MessageType::kAck: return "ack";
    case MessageType::kNack: return "nack";
    case MessageType::kState: return "state";
  }
  return "unknown";
}

std::string EncodeClientHello(const ClientHello& hello) {
  return LineOf(Message(MessageType::kHello, {{kClient, hello.client}}));
}

bool EncodeCommand(std::int64_t seq, const RobotCommand& c, std::string* line) {
  switch (c.kind) {
    case CommandKind::kMove:
      return WriteJsonLine(Message(MessageType::kMoveTo, {{kSeq, seq},
                                                          {kX, c.x_m},
                                                          {kY, c.y_m},
                                                          {kMaxSpeed, c.max_speed_mps}}),
                           line);
    case CommandKind::kHead:
      return WriteJsonLine(
          Message(MessageType::kHead, {{kSeq, seq}, {kPan, c.pan_rad}, {kTilt, c.tilt_rad}}), line);
    case CommandKind::kStop: return WriteJsonLine(Message(MessageType::kStop, {{kSeq, seq}}), line);
  }
  return false;
}

std::string EncodeHeartbeat(std::int64_t seq) {
  return LineOf(Message(MessageType::kHeartbeat, {{kSeq, seq}}));
}

bool DecodeRobotMessage(std::string_view line, RobotMessage* message, std::string* error) {
  JsonObject object;
  RobotMessage m;
  if (!ParseTyped(line, &object, &m.type, error)) return false;
  FieldReader fields(object);
  std::string type_name;
  fields.String(kType, &type_name);
  if (!DecodeRobotFields(m.type, &fields, &m) || !fields.NoOtherFields()) {
    *error = fields.reason();
    return false;
  }
  *message = std::move(m);
  return true;
}

bool DecodeClientMessage(std::string_view line, ClientMessage* message, std::string* reason) {
  message->seq = kUnknownSeq;
  JsonObject object;
  ClientMessage m;
  if (!ParseTyped(line, &object, &m.type, reason)) {
    // Echo the seq of a well-formed object with a bad type, so the client can match the nack.
    const auto seq = object.find(kSeq);
    std::int64_t value = 0;
    if (seq != object.end() && AsInt64(*seq, &value) && value >= 0) message->seq = value;
    return false;
  }
  FieldReader fields(object);
  std::string type_name;
  fields.String(kType, &type_name);
  const bool has_seq = m.type != MessageType::kHello;
  if (has_seq && !fields.Count(kSeq, &m.seq)) {
    *reason = fields.reason();
    return false;
  }
  message->seq = m.seq;
  if (!DecodeClientFields(m.type, &fields, &m) || !fields.NoOtherFields()) {
    *reason = fields.reason();
    return false;
  }
  *message = std::move(m);
  return true;
}

bool EncodeRobotHello(const RobotHello& hello, std::string* line) {
  const CommandLimits& l = hello.limits;
  return WriteJsonLine(Message(MessageType::kHello, {{kRobot, hello.robot},
                                                     {kMaxTarget, l.max_target_abs_m},
                                                     {kMaxSpeed, l.max_speed_mps},
                                                     {kPanMin, l.pan_min_rad},
                                                     {kPanMax, l.pan_max_rad},
                                                     {kTiltMin, l.tilt_min_rad},
                                                     {kTiltMax, l.tilt_max_rad},
                                                     {kHeartbeatTimeout, hello.heartbeat_timeout_s},
                                                     {kStatePeriod, hello.state_period_s}}),
                       line);
}

std::string EncodeAck(std::int64_t seq) { return LineOf(Message(MessageType::kAck, {{kSeq, seq}})); }

std::string EncodeNack(std::int64_t seq, const std::string& reason) {
  return LineOf(Message(MessageType::kNack, {{kSeq, seq}, {kReason, reason}}));
}

bool EncodeState(const RobotStateMessage& s, std::string* line) {
  return WriteJsonLine(Message(MessageType::kState, {{kTime, s.t_ns},
                                                     {kX, s.x_m},
                                                     {kY, s.y_m},
                                                     {kYaw, s.yaw_rad},
                                                     {kSpeed, s.v_mps},
                                                     {kOmega, s.omega_radps},
                                                     {kPan, s.pan_rad},
                                                     {kTilt, s.tilt_rad},
                                                     {kMoving, s.moving},
                                                     {kMode, s.mode}}),
                       line);
}

}  // namespace mimic::robot
