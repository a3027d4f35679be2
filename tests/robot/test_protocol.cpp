// The robot protocol's messages: what each side writes, the other reads back exactly, and
// anything else is refused with the documented reason code.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "robot/line_splitter.h"
#include "robot/protocol.h"

namespace mimic::robot {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

CommandLimits TestLimits() {
  CommandLimits l;
  l.max_target_abs_m = 10.0;
  l.max_speed_mps = 0.3;
  l.pan_min_rad = -1.5;
  l.pan_max_rad = 1.5;
  l.tilt_min_rad = -0.5;
  l.tilt_max_rad = 0.5;
  return l;
}

// The nack reason for `line` ("" when it decodes), and the seq the robot would echo.
std::string ReasonFor(const std::string& line, std::int64_t* seq = nullptr) {
  ClientMessage m;
  std::string reason;
  const bool ok = DecodeClientMessage(line, &m, &reason);
  if (seq != nullptr) *seq = m.seq;
  return ok ? "" : reason;
}

TEST(Protocol, CommandsRoundTrip) {
  const RobotCommand commands[] = {RobotCommand::MoveTo(1.25, -0.5, 0.3),
                                   RobotCommand::Head(0.1, -0.2), RobotCommand::Stop()};
  std::int64_t seq = 41;
  for (const RobotCommand& c : commands) {
    std::string line;
    ASSERT_TRUE(EncodeCommand(++seq, c, &line));
    ClientMessage m;
    std::string reason;
    ASSERT_TRUE(DecodeClientMessage(line, &m, &reason)) << reason << ": " << line;
    EXPECT_EQ(m.seq, seq);
    EXPECT_EQ(m.command.kind, c.kind);
    EXPECT_EQ(m.command.x_m, c.x_m);
    EXPECT_EQ(m.command.y_m, c.y_m);
    EXPECT_EQ(m.command.max_speed_mps, c.max_speed_mps);
    EXPECT_EQ(m.command.pan_rad, c.pan_rad);
    EXPECT_EQ(m.command.tilt_rad, c.tilt_rad);
  }
}

TEST(Protocol, WireFormatIsTheDocumentedOne) {
  std::string line;
  ASSERT_TRUE(EncodeCommand(7, RobotCommand::MoveTo(1.5, -0.25, 0.3), &line));
  EXPECT_EQ(line, "{\"type\":\"move_to\",\"seq\":7,\"x\":1.5,\"y\":-0.25,\"max_speed\":0.3}\n");
  ASSERT_TRUE(EncodeCommand(8, RobotCommand::Head(0.5, -0.125), &line));
  EXPECT_EQ(line, "{\"type\":\"head\",\"seq\":8,\"pan\":0.5,\"tilt\":-0.125}\n");
  ASSERT_TRUE(EncodeCommand(9, RobotCommand::Stop(), &line));
  EXPECT_EQ(line, "{\"type\":\"stop\",\"seq\":9}\n");
  EXPECT_EQ(EncodeHeartbeat(10), "{\"type\":\"heartbeat\",\"seq\":10}\n");
  EXPECT_EQ(EncodeClientHello({"mimic_teleop"}),
            "{\"type\":\"hello\",\"protocol\":\"mimic-robot\",\"version\":1,\"client\":\"mimic_"
            "teleop\"}\n");
  EXPECT_EQ(EncodeAck(7), "{\"type\":\"ack\",\"seq\":7}\n");
  EXPECT_EQ(EncodeNack(-1, "malformed: x"),
            "{\"type\":\"nack\",\"seq\":-1,\"reason\":\"malformed: x\"}\n");
}

TEST(Protocol, EncoderRefusesNonFiniteValues) {
  std::string line = "untouched";
  EXPECT_FALSE(EncodeCommand(1, RobotCommand::MoveTo(kNaN, 0.0, 0.3), &line));
  EXPECT_FALSE(
      EncodeCommand(1, RobotCommand::Head(0.0, std::numeric_limits<double>::infinity()), &line));
  EXPECT_EQ(line, "untouched");
}

TEST(Protocol, RobotMessagesRoundTrip) {
  RobotHello hello;
  hello.robot = "sim";
  hello.limits = TestLimits();
  hello.heartbeat_timeout_s = 0.5;
  hello.state_period_s = 0.05;
  std::string line;
  ASSERT_TRUE(EncodeRobotHello(hello, &line));
  RobotMessage m;
  std::string error;
  ASSERT_TRUE(DecodeRobotMessage(line, &m, &error)) << error;
  EXPECT_EQ(m.type, MessageType::kHello);
  EXPECT_EQ(m.hello.robot, "sim");
  EXPECT_EQ(m.hello.limits.pan_max_rad, 1.5);
  EXPECT_EQ(m.hello.limits.tilt_min_rad, -0.5);
  EXPECT_EQ(m.hello.limits.max_speed_mps, 0.3);
  EXPECT_EQ(m.hello.heartbeat_timeout_s, 0.5);

  RobotStateMessage s;
  s.t_ns = 1234567890123456789;
  s.x_m = 1.0;
  s.y_m = -2.0;
  s.yaw_rad = 0.5;
  s.v_mps = 0.25;
  s.omega_radps = -0.1;
  s.pan_rad = 0.2;
  s.tilt_rad = -0.3;
  s.moving = true;
  s.mode = "driving";
  ASSERT_TRUE(EncodeState(s, &line));
  ASSERT_TRUE(DecodeRobotMessage(line, &m, &error)) << error;
  EXPECT_EQ(m.type, MessageType::kState);
  EXPECT_EQ(m.state.t_ns, s.t_ns);
  EXPECT_EQ(m.state.y_m, -2.0);
  EXPECT_EQ(m.state.omega_radps, -0.1);
  EXPECT_TRUE(m.state.moving);
  EXPECT_EQ(m.state.mode, "driving");

  ASSERT_TRUE(DecodeRobotMessage(EncodeNack(kUnknownSeq, "malformed: x"), &m, &error)) << error;
  EXPECT_EQ(m.type, MessageType::kNack);
  EXPECT_EQ(m.seq, kUnknownSeq);
  EXPECT_EQ(m.reason, "malformed: x");
  ASSERT_TRUE(DecodeRobotMessage(EncodeAck(99), &m, &error)) << error;
  EXPECT_EQ(m.type, MessageType::kAck);
  EXPECT_EQ(m.seq, 99);
}

TEST(Protocol, HelloChecksProtocolAndVersion) {
  EXPECT_EQ(ReasonFor(R"({"type":"hello","protocol":"mimic-robot","version":1,"client":"c"})"), "");
  EXPECT_THAT(ReasonFor(R"({"type":"hello","protocol":"mimic-robot","version":2,"client":"c"})"),
              StartsWith("unsupported_protocol: version 2"));
  EXPECT_THAT(ReasonFor(R"({"type":"hello","protocol":"ros","version":1,"client":"c"})"),
              StartsWith("unsupported_protocol: protocol 'ros'"));
  EXPECT_THAT(ReasonFor(R"({"type":"hello","protocol":"mimic-robot","version":1})"),
              StartsWith("missing_field: client"));
}

TEST(Protocol, ClientMessagesAreDecodedStrictly) {
  std::int64_t seq = 0;
  // "n" could start null: the reader stops at the "o".
  EXPECT_THAT(ReasonFor("not json", &seq), StartsWith("malformed: column 2: syntax error"));
  EXPECT_EQ(seq, kUnknownSeq);
  EXPECT_THAT(ReasonFor(R"({"seq":3})", &seq), StartsWith("missing_field: type"));
  EXPECT_THAT(ReasonFor(R"({"type":"jump","seq":3})", &seq), StartsWith("unknown_type: 'jump'"));
  EXPECT_EQ(seq, 3);  // echoed, so the client can match the nack
  EXPECT_THAT(ReasonFor(R"({"type":"ack","seq":3})"), StartsWith("unknown_type"));  // robot's own
  EXPECT_THAT(ReasonFor(R"({"type":7,"seq":3})"), StartsWith("wrong_type: type"));
  EXPECT_THAT(ReasonFor(R"({"type":"stop"})"), StartsWith("missing_field: seq"));
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":-2})"), StartsWith("out_of_range: seq"));
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":1.5})"), StartsWith("wrong_type: seq"));
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":"1"})"), StartsWith("wrong_type: seq"));
  EXPECT_THAT(ReasonFor(R"({"type":"move_to","seq":4,"x":1,"y":2})", &seq),
              StartsWith("missing_field: max_speed"));
  EXPECT_EQ(seq, 4);
  EXPECT_THAT(ReasonFor(R"({"type":"move_to","seq":4,"x":"1","y":2,"max_speed":0.3})"),
              StartsWith("wrong_type: x must be a number, got a string"));
  EXPECT_THAT(ReasonFor(R"({"type":"head","seq":5,"pan":true,"tilt":0})"),
              StartsWith("wrong_type: pan"));
  EXPECT_THAT(ReasonFor(R"({"type":"head","seq":5,"pan":0,"tilt":0,"roll":0})"),
              StartsWith("unknown_field: roll"));
  EXPECT_THAT(ReasonFor(R"({"type":"move_to","seq":6,"x":1e400,"y":0,"max_speed":0.3})"),
              StartsWith("malformed:"));
  EXPECT_EQ(ReasonFor(R"({"type":"heartbeat","seq":0})"), "");
}

// Where a general JSON reader (nlohmann-json's DOM) would accept a line, or read it otherwise,
// the protocol decides (docs/robot-protocol.md, "Transport and framing").
TEST(Protocol, WhatJsonLeavesOpenIsRefusedOrReadExactly) {
  std::int64_t seq = 0;
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":1,"seq":2})", &seq),
              StartsWith("malformed: duplicate key 'seq'"));
  EXPECT_EQ(seq, kUnknownSeq);  // which seq would it be?
  EXPECT_THAT(ReasonFor(R"({"type":"head","seq":3,"pan":NaN,"tilt":0})"), StartsWith("malformed: column"));
  EXPECT_THAT(ReasonFor(R"({"type":"head","seq":3,"pan":Infinity,"tilt":0})"), StartsWith("malformed: column"));
  EXPECT_THAT(ReasonFor(R"({"type":"head","seq":3,"pan":[0],"tilt":0})"),
              StartsWith("malformed: key 'pan': nested"));
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":4} {"type":"stop","seq":5})"), StartsWith("malformed: column"));
  EXPECT_THAT(ReasonFor("{\"type\":\"hello\",\"protocol\":\"mimic-robot\",\"version\":1,\"client\":\"\xff\"}"),
              StartsWith("malformed: column"));
  // Integers: exact up to int64, beyond it not an integer; 1.0 and 1e0 are not integers either.
  ASSERT_EQ(ReasonFor(R"({"type":"stop","seq":9007199254740993})", &seq), "");
  EXPECT_EQ(seq, 9007199254740993LL);
  ASSERT_EQ(ReasonFor(R"({"type":"stop","seq":9223372036854775807})", &seq), "");
  EXPECT_EQ(seq, std::numeric_limits<std::int64_t>::max());
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":9223372036854775808})", &seq),
              StartsWith("wrong_type: seq must be an integer"));
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":1.0})"), StartsWith("wrong_type: seq must be an integer"));
  EXPECT_THAT(ReasonFor(R"({"type":"stop","seq":1e0})"), StartsWith("wrong_type: seq must be an integer"));
  // An integer where a number is meant is that number.
  ClientMessage m;
  std::string reason;
  ASSERT_TRUE(DecodeClientMessage(R"({"type":"move_to","seq":6,"x":2,"y":-1,"max_speed":1e-1})", &m, &reason))
      << reason;
  EXPECT_EQ(m.command.x_m, 2.0);
  EXPECT_EQ(m.command.y_m, -1.0);
  EXPECT_EQ(m.command.max_speed_mps, 0.1);
}

TEST(Protocol, ANackForInvalidUtf8IsItselfValidJson) {
  std::string reason;
  ClientMessage m;
  ASSERT_FALSE(DecodeClientMessage("\xff\xfe", &m, &reason));
  RobotMessage nack;
  std::string error;
  ASSERT_TRUE(DecodeRobotMessage(EncodeNack(m.seq, reason), &nack, &error)) << error;
  EXPECT_EQ(nack.type, MessageType::kNack);
  EXPECT_THAT(nack.reason, StartsWith("malformed: column 1"));
}

TEST(Protocol, RobotMessagesAreDecodedStrictly) {
  RobotMessage m;
  std::string error;
  EXPECT_FALSE(DecodeRobotMessage(R"({"type":"ack"})", &m, &error));
  EXPECT_THAT(error, StartsWith("missing_field: seq"));
  EXPECT_FALSE(
      DecodeRobotMessage(R"({"type":"move_to","seq":1,"x":0,"y":0,"max_speed":0.1})", &m, &error));
  EXPECT_THAT(error, StartsWith("unknown_type"));
  EXPECT_FALSE(DecodeRobotMessage(R"({"type":"ack","seq":1,"extra":1})", &m, &error));
  EXPECT_THAT(error, StartsWith("unknown_field: extra"));
}

TEST(Protocol, ValidateCommandChecksFinitenessAndLimits) {
  const CommandLimits l = TestLimits();
  EXPECT_EQ(ValidateCommand(RobotCommand::MoveTo(10.0, -10.0, 0.3), l), "");
  EXPECT_EQ(ValidateCommand(RobotCommand::Head(1.5, -0.5), l), "");
  EXPECT_EQ(ValidateCommand(RobotCommand::Stop(), l), "");
  EXPECT_THAT(ValidateCommand(RobotCommand::MoveTo(kNaN, 0.0, 0.3), l),
              StartsWith("non_finite: x"));
  EXPECT_THAT(
      ValidateCommand(RobotCommand::MoveTo(0.0, std::numeric_limits<double>::infinity(), 0.3), l),
      StartsWith("non_finite: y"));
  EXPECT_THAT(ValidateCommand(RobotCommand::MoveTo(0.0, 0.0, kNaN), l),
              StartsWith("non_finite: max_speed"));
  EXPECT_THAT(ValidateCommand(RobotCommand::MoveTo(10.5, 0.0, 0.3), l),
              StartsWith("out_of_range: x 10.5"));
  EXPECT_THAT(ValidateCommand(RobotCommand::MoveTo(0.0, 0.0, 0.31), l),
              StartsWith("out_of_range: max_speed 0.31 not in (0, 0.3]"));
  EXPECT_THAT(ValidateCommand(RobotCommand::MoveTo(0.0, 0.0, 0.0), l),
              StartsWith("out_of_range: max_speed"));
  EXPECT_THAT(ValidateCommand(RobotCommand::MoveTo(0.0, 0.0, -0.1), l),
              StartsWith("out_of_range: max_speed"));
  EXPECT_THAT(ValidateCommand(RobotCommand::Head(1.6, 0.0), l),
              StartsWith("out_of_range: pan 1.6"));
  EXPECT_THAT(ValidateCommand(RobotCommand::Head(0.0, -0.6), l), StartsWith("out_of_range: tilt"));
  EXPECT_THAT(ValidateCommand(RobotCommand::Head(kNaN, 0.0), l), StartsWith("non_finite: pan"));
}

TEST(Protocol, LimitsExceedingNamesTheFirstExcess) {
  CommandLimits inner = TestLimits();
  const CommandLimits outer = TestLimits();
  EXPECT_EQ(LimitsExceeding(inner, outer), "");
  inner.pan_max_rad = 1.6;
  EXPECT_THAT(LimitsExceeding(inner, outer), HasSubstr("pan_max 1.6 > 1.5"));
}

TEST(LineSplitter, SplitsAcrossChunksAndRefusesLongLines) {
  LineSplitter lines(8);
  std::string line;
  lines.Append("ab");
  EXPECT_EQ(lines.Next(&line), LineSplitter::Result::kNone);
  lines.Append("c\nde\n1234567\n");
  ASSERT_EQ(lines.Next(&line), LineSplitter::Result::kLine);
  EXPECT_EQ(line, "abc");
  ASSERT_EQ(lines.Next(&line), LineSplitter::Result::kLine);
  EXPECT_EQ(line, "de");
  ASSERT_EQ(lines.Next(&line), LineSplitter::Result::kLine);  // 7 + newline = the limit
  EXPECT_EQ(line, "1234567");
  lines.Append("12345678\nok\n");  // 9 bytes: too long
  EXPECT_EQ(lines.Next(&line), LineSplitter::Result::kTooLong);
  ASSERT_EQ(lines.Next(&line), LineSplitter::Result::kLine);
  EXPECT_EQ(line, "ok");
  // A long line without its newline yet is refused at once, and dropped until its newline.
  lines.Append("aaaaaaaaaaaaaaaa");
  EXPECT_EQ(lines.Next(&line), LineSplitter::Result::kTooLong);
  lines.Append("aaaa");
  EXPECT_EQ(lines.Next(&line), LineSplitter::Result::kNone);
  lines.Append("a\nnext\n");
  ASSERT_EQ(lines.Next(&line), LineSplitter::Result::kLine);
  EXPECT_EQ(line, "next");
  EXPECT_EQ(lines.Next(&line), LineSplitter::Result::kNone);
}

}  // namespace
}  // namespace mimic::robot
