// The protocol's JSON (robot/json_line.h, nlohmann-json underneath): strict flat objects in,
// exact text out, every rejection with a reason. Where nlohmann-json alone would accept what
// the protocol refuses (null, nesting, duplicate keys, a bare value) the test says so.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "robot/json_line.h"

namespace mimic::robot {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// The error of parsing `text` ("" when it parses).
std::string ErrorOf(const std::string& text) {
  JsonObject object;
  std::string error;
  if (ParseJsonObject(text, &object, &error)) return "";
  return error;
}

TEST(JsonLine, ParsesAFlatObject) {
  JsonObject o;
  std::string error;
  ASSERT_TRUE(
      ParseJsonObject(R"( {"type":"move_to", "seq" : 12,"x":-0.25,"y":1e-3,"ok":true,"no":false} )"
                      "\r\n",
                      &o, &error))
      << error;
  ASSERT_EQ(o.size(), 6u);
  EXPECT_EQ(o["type"], "move_to");
  EXPECT_TRUE(o["seq"].is_number_integer());
  EXPECT_EQ(o["seq"].get<std::int64_t>(), 12);
  EXPECT_EQ(o["x"].get<double>(), -0.25);
  EXPECT_EQ(o["y"].get<double>(), 1e-3);
  EXPECT_TRUE(o["ok"].get<bool>());
  EXPECT_FALSE(o["no"].get<bool>());
  EXPECT_EQ(o.find("missing"), o.end());
  EXPECT_EQ(o.begin().key(), "type");  // order kept
}

TEST(JsonLine, ParsesTheEmptyObject) {
  EXPECT_EQ(ErrorOf("{}"), "");
  EXPECT_EQ(ErrorOf(" { } \n"), "");
}

TEST(JsonLine, IntegersReadBackExactlyBeyondDoublePrecision) {
  JsonObject o;
  std::string error;
  ASSERT_TRUE(ParseJsonObject(
      R"({"t_ns":9007199254740993,"f":1.5,"e":1e3,"n":-7,"u":9223372036854775808,"big":18446744073709551616})",
      &o, &error))
      << error;
  EXPECT_TRUE(o["t_ns"].is_number_integer());
  EXPECT_EQ(o["t_ns"].get<std::int64_t>(), 9007199254740993LL);  // 2^53 + 1: not a double
  EXPECT_TRUE(o["f"].is_number_float());
  EXPECT_TRUE(o["e"].is_number_float());  // an exponent is not an integer literal
  EXPECT_EQ(o["n"].get<std::int64_t>(), -7);
  // 2^63 is an unsigned integer (the protocol refuses it where an int64 is meant); 2^64 does
  // not fit one and is read as the nearest double.
  EXPECT_TRUE(o["u"].is_number_unsigned());
  EXPECT_EQ(o["u"].get<std::uint64_t>(), 9223372036854775808ULL);
  EXPECT_TRUE(o["big"].is_number_float());
  EXPECT_EQ(o["big"].get<double>(), 18446744073709551616.0);
}

TEST(JsonLine, DecodesEscapesAndUtf8) {
  JsonObject o;
  std::string error;
  ASSERT_TRUE(ParseJsonObject(R"({"s":"a\"b\\c\/d\n\t\u00e9\ud83d\ude00","u":"é"})", &o, &error))
      << error;
  EXPECT_EQ(o["s"].get<std::string>(), "a\"b\\c/d\n\t\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_EQ(o["u"].get<std::string>(), "\xc3\xa9");
}

TEST(JsonLine, AFailedParseLeavesTheObjectUntouched) {
  JsonObject o = {{"kept", 1}};
  std::string error;
  EXPECT_FALSE(ParseJsonObject(R"({"a":1,"b":null})", &o, &error));
  EXPECT_EQ(o, JsonObject({{"kept", 1}}));
}

// What is not JSON: nlohmann-json's reasons, with the column of the byte where it stopped.
TEST(JsonLine, RejectsMalformedInputWithTheColumn) {
  EXPECT_THAT(ErrorOf(""), StartsWith("column 1: syntax error while parsing value - unexpected end of input"));
  EXPECT_THAT(ErrorOf("garbage"), StartsWith("column 1: syntax error while parsing value - invalid literal"));
  EXPECT_THAT(ErrorOf(R"({"a":1)"), StartsWith("column 7: syntax error while parsing object - unexpected end of input"));
  EXPECT_THAT(ErrorOf(R"({"a" 1})"), StartsWith("column 6: syntax error while parsing object separator"));
  EXPECT_THAT(ErrorOf(R"({a:1})"), StartsWith("column 2: syntax error while parsing object key"));
  EXPECT_THAT(ErrorOf(R"({"a":1,})"), StartsWith("column 8: syntax error while parsing object key"));
  EXPECT_THAT(ErrorOf(R"({"a":1 "b":2})"), StartsWith("column 10: syntax error while parsing object"));
  EXPECT_THAT(ErrorOf(R"({"a":"x)"), StartsWith("column 8: syntax error while parsing value - invalid string"));
  EXPECT_THAT(ErrorOf(R"({"a":tru})"), HasSubstr("invalid literal"));
  EXPECT_THAT(ErrorOf(R"({"a":'x'})"), StartsWith("column 6: syntax error while parsing value - invalid literal"));
}

TEST(JsonLine, RejectsTextAfterTheObject) {
  EXPECT_THAT(ErrorOf(R"({"a":1}x)"), StartsWith("column 8:"));
  EXPECT_THAT(ErrorOf(R"({"a":1}x)"), HasSubstr("expected end of input"));
  EXPECT_THAT(ErrorOf(R"({"a":1}{"b":2})"), HasSubstr("expected end of input"));
}

// JSON, but not the protocol's: nlohmann-json would accept each of these.
TEST(JsonLine, RejectsWhatTheProtocolDoesNotUseNamingTheKey) {
  EXPECT_EQ(ErrorOf(R"({"a":null})"),
            "key 'a': null is not allowed (values are strings, numbers or booleans)");
  EXPECT_EQ(ErrorOf(R"({"a":{"b":1}})"), "key 'a': nested objects and arrays are not allowed");
  EXPECT_EQ(ErrorOf(R"({"a":[1]})"), "key 'a': nested objects and arrays are not allowed");
  // RFC 8259 leaves duplicate keys' meaning open (nlohmann-json keeps the last): refused, also
  // when only their escapes differ.
  EXPECT_EQ(ErrorOf(R"({"a":1,"a":2})"), "duplicate key 'a'");
  EXPECT_EQ(ErrorOf(R"({"a":1,"\u0061":2})"), "duplicate key 'a'");
  EXPECT_EQ(ErrorOf("[1,2]"), "expected '{' (a message is one JSON object)");
  EXPECT_EQ(ErrorOf("5"), "expected '{' (a message is one JSON object)");
  EXPECT_EQ(ErrorOf(R"("move_to")"), "expected '{' (a message is one JSON object)");
  EXPECT_EQ(ErrorOf("true"), "expected '{' (a message is one JSON object)");
  EXPECT_EQ(ErrorOf("null"), "expected '{' (a message is one JSON object)");
}

TEST(JsonLine, RejectsNumbersJsonDoesNotAllowOrADoubleCannotHold) {
  EXPECT_EQ(ErrorOf(R"({"x":1e999})"), "column 10: number overflow parsing '1e999'");
  EXPECT_EQ(ErrorOf(R"({"x":-1e999})"), "column 11: number overflow parsing '-1e999'");
  for (const char* not_json : {R"({"x":NaN})", R"({"x":Infinity})", R"({"x":nan})", R"({"x":-Infinity})",
                               R"({"x":+1})", R"({"x":.5})", R"({"x":1.})", R"({"x":1e})", R"({"x":-})",
                               R"({"x":01})", R"({"x":0x10})"}) {
    EXPECT_THAT(ErrorOf(not_json), StartsWith("column ")) << not_json;
    EXPECT_THAT(ErrorOf(not_json), HasSubstr("syntax error")) << not_json;
  }
  EXPECT_THAT(ErrorOf(R"({"x":01})"), HasSubstr("unexpected number literal"));  // 0, then 1
}

TEST(JsonLine, RejectsBadStrings) {
  EXPECT_THAT(ErrorOf("{\"a\":\"x\ty\"}"), HasSubstr("control character U+0009"));
  EXPECT_THAT(ErrorOf(R"({"a":"\x"})"), HasSubstr("forbidden character after backslash"));
  EXPECT_THAT(ErrorOf(R"({"a":"\u12"})"), HasSubstr("'\\u' must be followed by 4 hex digits"));
  EXPECT_THAT(ErrorOf(R"({"a":"\ude00"})"), HasSubstr("surrogate U+DC00..U+DFFF must follow U+D800..U+DBFF"));
  EXPECT_THAT(ErrorOf(R"({"a":"\ud83dx"})"), HasSubstr("surrogate U+D800..U+DBFF must be followed by U+DC00..U+DFFF"));
  EXPECT_THAT(ErrorOf("{\"a\":\"\xff\"}"), HasSubstr("ill-formed UTF-8 byte"));
  EXPECT_THAT(ErrorOf("{\"a\":\"\xc3\"}"), HasSubstr("ill-formed UTF-8 byte"));      // truncated
  EXPECT_THAT(ErrorOf("{\"a\":\"\xc0\xaf\"}"), HasSubstr("ill-formed UTF-8 byte"));  // overlong '/'
  EXPECT_THAT(ErrorOf("{\"a\":\"\xed\xa0\x80\"}"), HasSubstr("ill-formed UTF-8 byte"));  // surrogate
  EXPECT_THAT(ErrorOf("{\"\xff\":1}"), HasSubstr("ill-formed UTF-8 byte"));  // in a key, too
}

TEST(JsonLine, WritesOneLineThatParsesBackExactly) {
  const double x = 0.1 + 0.2;  // 0.30000000000000004: needs all its digits
  const JsonObject written = {{"type", "state"},
                              {"t_ns", std::int64_t{1403715273262142976}},
                              {"x", x},
                              {"tiny", 5e-324},
                              {"moving", true},
                              {"text", "quote\" backslash\\ newline\n bell\x07"}};
  std::string line;
  ASSERT_TRUE(WriteJsonLine(written, &line));
  ASSERT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);  // exactly one line
  EXPECT_THAT(line, StartsWith(R"({"type":"state","t_ns":1403715273262142976,"x":0.30000000000000004,)"));
  JsonObject o;
  std::string error;
  ASSERT_TRUE(ParseJsonObject(line, &o, &error)) << error << ": " << line;
  EXPECT_EQ(o, written);
  EXPECT_EQ(o["x"].get<double>(), x);
  EXPECT_EQ(o["tiny"].get<double>(), 5e-324);
}

TEST(JsonLine, WriterReplacesInvalidUtf8SoTheLineStaysJson) {
  std::string line;
  ASSERT_TRUE(WriteJsonLine({{"reason", "last read: '\xff'"}}, &line));
  EXPECT_EQ(line, "{\"reason\":\"last read: '\xef\xbf\xbd'\"}\n");  // U+FFFD
  EXPECT_EQ(ErrorOf(line), "");
}

TEST(JsonLine, WriterRefusesNonFiniteNumbers) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    std::string line = "untouched";
    EXPECT_FALSE(WriteJsonLine({{"x", 1.0}, {"y", bad}}, &line));
    EXPECT_EQ(line, "untouched");
  }
}

}  // namespace
}  // namespace mimic::robot
