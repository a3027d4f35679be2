#pragma once
// The JSON of the robot protocol: one message is one line holding one flat JSON object
// (RFC 8259, restricted to what the protocol needs). Keys are strings; values are strings,
// numbers, true or false. Rejected, each with a reason naming the byte column: nested objects
// and arrays, null, duplicate keys, text after the object, numbers that do not fit a double,
// control characters in strings, invalid escapes and invalid UTF-8.
//
// No JSON library is installed, and the protocol's messages are flat, so this small strict
// reader and writer is all the protocol needs.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mimic::robot {

class JsonValue {
 public:
  enum class Type { kString, kNumber, kBool };

  static JsonValue String(std::string text);
  // `literal` is the number as written (kept so integers read back exactly, beyond 2^53).
  static JsonValue Number(std::string literal, double value);
  static JsonValue Bool(bool value);

  Type type() const { return type_; }
  const std::string& string_value() const { return text_; }  // kString
  double number() const { return number_; }                  // kNumber, always finite
  bool bool_value() const { return bool_; }                  // kBool
  // True when this is a number written as an integer (no fraction, no exponent) that fits an
  // int64; then *value holds it.
  bool AsInt64(std::int64_t* value) const;

 private:
  Type type_ = Type::kBool;
  std::string text_;  // the string, or the number's literal
  double number_ = 0.0;
  bool bool_ = false;
};

std::string JsonTypeName(JsonValue::Type type);  // "a string", "a number", "a boolean"

class JsonObject {
 public:
  // The value of `key`, or nullptr.
  const JsonValue* Find(std::string_view key) const;
  // In the order they were written.
  const std::vector<std::pair<std::string, JsonValue>>& fields() const { return fields_; }
  // False (and nothing added) when `key` is already present.
  bool Add(std::string key, JsonValue value);

 private:
  std::vector<std::pair<std::string, JsonValue>> fields_;
};

// Parses `text` (one line, without or with its trailing newline) into *object. On failure
// returns false and sets *error, e.g. "column 12: expected ':' after the key".
bool ParseJsonObject(std::string_view text, JsonObject* object, std::string* error);

// Builds one flat object as one line. Numbers are written as the shortest text that reads back
// as the same double.
class JsonLineWriter {
 public:
  JsonLineWriter& String(std::string_view key, std::string_view value);
  // A non-finite value has no JSON form: the writer remembers it and Finish() fails.
  JsonLineWriter& Number(std::string_view key, double value);
  JsonLineWriter& Integer(std::string_view key, std::int64_t value);
  JsonLineWriter& Bool(std::string_view key, bool value);

  // The object and a '\n' in *line; false (and *line untouched) when a number was not finite.
  bool Finish(std::string* line) const;

 private:
  void Key(std::string_view key);
  std::string body_;
  bool ok_ = true;
};

}  // namespace mimic::robot
