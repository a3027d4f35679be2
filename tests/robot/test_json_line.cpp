// The protocol's JSON: strict flat objects in, exact text out, every rejection with a reason.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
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
                      "\n",
                      &o, &error))
      << error;
  ASSERT_EQ(o.fields().size(), 6u);
  EXPECT_EQ(o.Find("type")->string_value(), "move_to");
  std::int64_t seq = 0;
  EXPECT_TRUE(o.Find("seq")->AsInt64(&seq));
  EXPECT_EQ(seq, 12);
  EXPECT_EQ(o.Find("x")->number(), -0.25);
  EXPECT_EQ(o.Find("y")->number(), 1e-3);
  EXPECT_TRUE(o.Find("ok")->bool_value());
  EXPECT_FALSE(o.Find("no")->bool_value());
  EXPECT_EQ(o.Find("missing"), nullptr);
  EXPECT_EQ(o.fields()[0].first, "type");  // order kept
}

TEST(JsonLine, ParsesTheEmptyObject) {
  EXPECT_EQ(ErrorOf("{}"), "");
  EXPECT_EQ(ErrorOf(" { } "), "");
}

TEST(JsonLine, IntegersReadBackExactlyBeyondDoublePrecision) {
  JsonObject o;
  std::string error;
  ASSERT_TRUE(ParseJsonObject(R"({"t_ns":9007199254740993,"f":1.5,"e":1e3,"n":-7})", &o, &error));
  std::int64_t v = 0;
  EXPECT_TRUE(o.Find("t_ns")->AsInt64(&v));
  EXPECT_EQ(v, 9007199254740993LL);  // 2^53 + 1: not a double
  EXPECT_FALSE(o.Find("f")->AsInt64(&v));
  EXPECT_FALSE(o.Find("e")->AsInt64(&v));  // an exponent is not an integer literal
  EXPECT_TRUE(o.Find("n")->AsInt64(&v));
  EXPECT_EQ(v, -7);
}

TEST(JsonLine, DecodesEscapesAndUtf8) {
  JsonObject o;
  std::string error;
  ASSERT_TRUE(ParseJsonObject(R"({"s":"a\"b\\c\/d\n\t\u00e9\ud83d\ude00","u":"é"})", &o, &error))
      << error;
  EXPECT_EQ(o.Find("s")->string_value(), "a\"b\\c/d\n\t\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_EQ(o.Find("u")->string_value(), "\xc3\xa9");
}

TEST(JsonLine, RejectsMalformedInputWithAReason) {
  EXPECT_THAT(ErrorOf(""), HasSubstr("empty message"));
  EXPECT_THAT(ErrorOf("garbage"), HasSubstr("expected '{'"));
  EXPECT_THAT(ErrorOf("[1,2]"), HasSubstr("expected '{'"));
  EXPECT_THAT(ErrorOf(R"({"a":1)"), HasSubstr("unterminated object"));
  EXPECT_THAT(ErrorOf(R"({"a" 1})"), HasSubstr("expected ':'"));
  EXPECT_THAT(ErrorOf(R"({a:1})"), HasSubstr("expected a string key"));
  EXPECT_THAT(ErrorOf(R"({"a":1,})"), HasSubstr("expected a string key"));
  EXPECT_THAT(ErrorOf(R"({"a":1 "b":2})"), HasSubstr("expected ',' or '}'"));
  EXPECT_THAT(ErrorOf(R"({"a":1}x)"), HasSubstr("unexpected text after the object"));
  EXPECT_THAT(ErrorOf(R"({"a":1}{"b":2})"), HasSubstr("unexpected text after the object"));
  EXPECT_THAT(ErrorOf(R"({"a":"x)"), HasSubstr("unterminated string"));
  EXPECT_THAT(ErrorOf(R"({"a":tru})"), HasSubstr("invalid literal"));
  EXPECT_THAT(ErrorOf(R"({"a":'x'})"), HasSubstr("unexpected character"));
}

TEST(JsonLine, ErrorsNameTheColumn) {
  EXPECT_THAT(ErrorOf(R"({"a":1,"b"})"), StartsWith("column 11:"));
}

TEST(JsonLine, RejectsWhatTheProtocolDoesNotUse) {
  EXPECT_THAT(ErrorOf(R"({"a":null})"), HasSubstr("null is not allowed"));
  EXPECT_THAT(ErrorOf(R"({"a":{"b":1}})"), HasSubstr("nested"));
  EXPECT_THAT(ErrorOf(R"({"a":[1]})"), HasSubstr("nested"));
  EXPECT_THAT(ErrorOf(R"({"a":1,"a":2})"), HasSubstr("duplicate key 'a'"));
}

TEST(JsonLine, RejectsNumbersJsonDoesNotAllowOrADoubleCannotHold) {
  EXPECT_THAT(ErrorOf(R"({"x":1e999})"), HasSubstr("out of the range of a double"));
  EXPECT_THAT(ErrorOf(R"({"x":-1e999})"), HasSubstr("out of the range of a double"));
  EXPECT_THAT(ErrorOf(R"({"x":NaN})"), HasSubstr("unexpected character"));
  EXPECT_THAT(ErrorOf(R"({"x":Infinity})"), HasSubstr("unexpected character"));
  EXPECT_THAT(ErrorOf(R"({"x":nan})"), HasSubstr("unexpected character 'n'"));
  EXPECT_THAT(ErrorOf(R"({"x":+1})"), HasSubstr("unexpected character"));
  EXPECT_THAT(ErrorOf(R"({"x":01})"), HasSubstr("leading zeros"));
  EXPECT_THAT(ErrorOf(R"({"x":1.})"), HasSubstr("expected a digit"));
  EXPECT_THAT(ErrorOf(R"({"x":.5})"), HasSubstr("unexpected character"));
  EXPECT_THAT(ErrorOf(R"({"x":1e})"), HasSubstr("expected a digit"));
  EXPECT_THAT(ErrorOf(R"({"x":-})"), HasSubstr("expected a digit"));
  EXPECT_THAT(ErrorOf(R"({"x":0x10})"), HasSubstr("expected ',' or '}'"));
}

TEST(JsonLine, RejectsBadStrings) {
  EXPECT_THAT(ErrorOf("{\"a\":\"x\ty\"}"), HasSubstr("control character"));
  EXPECT_THAT(ErrorOf(R"({"a":"\x"})"), HasSubstr("invalid escape"));
  EXPECT_THAT(ErrorOf(R"({"a":"\u12"})"), HasSubstr("hex digit"));
  EXPECT_THAT(ErrorOf(R"({"a":"\ude00"})"), HasSubstr("lone low surrogate"));
  EXPECT_THAT(ErrorOf(R"({"a":"\ud83dx"})"), HasSubstr("high surrogate"));
  EXPECT_THAT(ErrorOf("{\"a\":\"\xff\"}"), HasSubstr("UTF-8"));
  EXPECT_THAT(ErrorOf("{\"a\":\"\xc3\"}"), HasSubstr("UTF-8"));
  EXPECT_THAT(ErrorOf("{\"a\":\"\xc0\xaf\"}"), HasSubstr("UTF-8"));      // overlong '/'
  EXPECT_THAT(ErrorOf("{\"a\":\"\xed\xa0\x80\"}"), HasSubstr("UTF-8"));  // encoded surrogate
}

TEST(JsonLine, WritesOneLineThatParsesBackExactly) {
  const double x = 0.1 + 0.2;  // 0.30000000000000004: needs all its digits
  std::string line;
  ASSERT_TRUE(JsonLineWriter()
                  .String("type", "state")
                  .Integer("t_ns", 1403715273262142976)
                  .Number("x", x)
                  .Number("tiny", 5e-324)
                  .Bool("moving", true)
                  .String("text", "quote\" backslash\\ newline\n bell\x07")
                  .Finish(&line));
  ASSERT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);  // exactly one line
  JsonObject o;
  std::string error;
  ASSERT_TRUE(ParseJsonObject(line, &o, &error)) << error << ": " << line;
  EXPECT_EQ(o.Find("x")->number(), x);
  EXPECT_EQ(o.Find("tiny")->number(), 5e-324);
  std::int64_t t = 0;
  ASSERT_TRUE(o.Find("t_ns")->AsInt64(&t));
  EXPECT_EQ(t, 1403715273262142976);
  EXPECT_EQ(o.Find("text")->string_value(), "quote\" backslash\\ newline\n bell\x07");
}

TEST(JsonLine, WriterRefusesNonFiniteNumbers) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    std::string line = "untouched";
    EXPECT_FALSE(JsonLineWriter().Number("x", 1.0).Number("y", bad).Finish(&line));
    EXPECT_EQ(line, "untouched");
  }
}

}  // namespace
}  // namespace mimic::robot
