#include "robot/command_log.h"

#include "core/number_format.h"

namespace mimic::robot {

namespace {

constexpr int kColumns = 10;
enum Column { kTime, kKind, kX, kY, kMaxSpeed, kPan, kTilt, kDecision, kReason, kHealth };
constexpr char kSent[] = "sent";
constexpr char kSuppressed[] = "suppressed";

std::string Value(bool present, double value) {
  return present ? core::FormatExact(value) : std::string();
}

// The value in `column`; false when the field is empty. Throws on a non-number.
bool OptionalDouble(const core::TableReader& reader, int column, double* value) {
  if (reader.String(column).empty()) return false;
  *value = reader.Double(column);
  return true;
}

}  // namespace

std::string FormatCommandRow(const CommandDecision& d) {
  const bool move = d.has_values && d.command.kind == CommandKind::kMove;
  const bool head = d.has_values && d.command.kind == CommandKind::kHead;
  return std::to_string(d.t_ns) + ',' + CommandKindName(d.command.kind) + ',' +
         Value(move, d.command.x_m) + ',' + Value(move, d.command.y_m) + ',' +
         Value(move, d.command.max_speed_mps) + ',' + Value(head, d.command.pan_rad) + ',' +
         Value(head, d.command.tilt_rad) + ',' + (d.sent ? kSent : kSuppressed) + ',' +
         DecisionReasonName(d.reason) + ',' + EstimateHealthName(d.health);
}

CommandLogWriter::CommandLogWriter(const std::string& path) : writer_(path) {
  writer_.stream() << kCommandsCsvHeader << '\n';
}

void CommandLogWriter::Append(const CommandDecision& decision) {
  writer_.stream() << FormatCommandRow(decision) << '\n';
  ++rows_;
}

void CommandLogWriter::Append(const std::vector<CommandDecision>& decisions) {
  for (const CommandDecision& d : decisions) Append(d);
}

void CommandLogWriter::Commit() { writer_.Commit(); }

void WriteCommandsCsv(const std::string& path, const std::vector<CommandDecision>& decisions) {
  CommandLogWriter writer(path);
  writer.Append(decisions);
  writer.Commit();
}

std::vector<CommandDecision> ReadCommandsCsv(const std::string& path) {
  core::TableReader reader(path, ',');
  std::vector<CommandDecision> decisions;
  while (reader.Next()) {
    if (reader.size() != kColumns) {
      reader.Fail("row has " + std::to_string(reader.size()) + " fields, expected " +
                  std::to_string(kColumns));
    }
    CommandDecision d;
    d.t_ns = reader.Int64(kTime);
    if (!ParseCommandKind(reader.String(kKind), &d.command.kind)) {
      reader.Fail("kind '" + reader.String(kKind) + "' is not one of move, head, stop");
    }
    const std::string& decision = reader.String(kDecision);
    if (decision != kSent && decision != kSuppressed) {
      reader.Fail("decision '" + decision + "' is not one of sent, suppressed");
    }
    d.sent = decision == kSent;
    if (!ParseDecisionReason(reader.String(kReason), &d.reason)) {
      reader.Fail("reason '" + reader.String(kReason) + "' is not a known reason");
    }
    if (!ParseEstimateHealth(reader.String(kHealth), &d.health)) {
      reader.Fail("health '" + reader.String(kHealth) + "' is not a known health");
    }
    RobotCommand& c = d.command;
    const bool has_x = OptionalDouble(reader, kX, &c.x_m);
    const bool has_y = OptionalDouble(reader, kY, &c.y_m);
    const bool has_speed = OptionalDouble(reader, kMaxSpeed, &c.max_speed_mps);
    const bool has_pan = OptionalDouble(reader, kPan, &c.pan_rad);
    const bool has_tilt = OptionalDouble(reader, kTilt, &c.tilt_rad);
    const bool any_move = has_x || has_y || has_speed;
    const bool all_move = has_x && has_y && has_speed;
    const bool any_head = has_pan || has_tilt;
    const bool all_head = has_pan && has_tilt;
    switch (c.kind) {
      case CommandKind::kMove:
        if (any_head) reader.Fail("a move row has head values");
        if (any_move && !all_move) reader.Fail("a move row needs all of x_m, y_m, max_speed_mps");
        d.has_values = all_move;
        break;
      case CommandKind::kHead:
        if (any_move) reader.Fail("a head row has move values");
        if (any_head && !all_head) reader.Fail("a head row needs both pan_rad and tilt_rad");
        d.has_values = all_head;
        break;
      case CommandKind::kStop:
        if (any_move || any_head) reader.Fail("a stop row has values");
        if (!d.sent) reader.Fail("a stop is never suppressed");
        break;
    }
    if (d.sent && c.kind != CommandKind::kStop && !d.has_values) {
      reader.Fail("a sent " + CommandKindName(c.kind) + " has no values");
    }
    decisions.push_back(d);
  }
  return decisions;
}

}  // namespace mimic::robot
