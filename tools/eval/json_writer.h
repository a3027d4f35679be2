#pragma once
// A minimal streaming JSON writer for report.json: objects, arrays, strings, numbers
// (shortest round-trip text; NaN and infinities become null), booleans. Indented two spaces.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace mimic::tools::eval {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}

  void BeginObject();
  void EndObject();
  void BeginArray();
  void EndArray();
  // Inside an object: the key of the next value.
  void Key(const std::string& key);

  void String(const std::string& value);
  void Number(double value);
  void Integer(std::int64_t value);
  void Bool(bool value);
  void Null();

  // Shorthands for a key and its value.
  void Field(const std::string& key, const std::string& value) { Key(key); String(value); }
  void Field(const std::string& key, const char* value) { Key(key); String(value); }
  void Field(const std::string& key, double value) { Key(key); Number(value); }
  void Field(const std::string& key, std::int64_t value) { Key(key); Integer(value); }
  void Field(const std::string& key, std::size_t value) { Key(key); Integer(static_cast<std::int64_t>(value)); }
  void Field(const std::string& key, int value) { Key(key); Integer(value); }
  void Field(const std::string& key, bool value) { Key(key); Bool(value); }
  void NumberArray(const std::string& key, const std::vector<double>& values);

 private:
  void BeforeValue();
  void WriteEscaped(const std::string& value);
  void Newline();

  std::ostream& out_;
  // One entry per open container: whether it already holds an element.
  std::vector<bool> has_element_;
  bool after_key_ = false;
};

}  // namespace mimic::tools::eval
