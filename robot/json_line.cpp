#include "robot/json_line.h"

#include <cmath>
#include <cstdint>
#include <set>

namespace mimic::robot {

namespace {

constexpr char kNotAnObject[] = "expected '{' (a message is one JSON object)";
constexpr int kCompact = -1;  // nlohmann-json's indent for "all on one line"

// nlohmann-json's SAX events, kept only while they build one flat object. The first problem
// (nlohmann-json's own or the protocol's) stops the parse and is kept as the error.
class FlatObjectReader : public nlohmann::json_sax<JsonObject> {
 public:
  bool null() override {
    if (!in_object_) return Fail(kNotAnObject);
    return Fail(AtKey() + "null is not allowed (values are strings, numbers or booleans)");
  }
  bool boolean(bool value) override { return Value(value); }
  bool number_integer(std::int64_t value) override { return Value(value); }
  bool number_unsigned(std::uint64_t value) override { return Value(value); }
  bool number_float(double value, const std::string& /*literal*/) override { return Value(value); }
  bool string(std::string& value) override { return Value(value); }
  bool binary(binary_t& /*value*/) override { return Fail("binary values are not JSON"); }
  bool start_object(std::size_t /*elements*/) override {
    if (in_object_) return Fail(AtKey() + "nested objects and arrays are not allowed");
    in_object_ = true;
    object_ = JsonObject::object();
    return true;
  }
  bool key(std::string& key) override {
    if (!keys_.insert(key).second) return Fail("duplicate key '" + key + "'");
    key_ = key;
    return true;
  }
  bool end_object() override { return true; }
  bool start_array(std::size_t /*elements*/) override {
    return Fail(in_object_ ? AtKey() + "nested objects and arrays are not allowed" : kNotAnObject);
  }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const nlohmann::detail::exception& e) override {
    return Fail("column " + std::to_string(position) + ": " + Describe(e));
  }

  JsonObject& object() { return object_; }
  const std::string& error() const { return error_; }

 private:
  template <typename T>
  bool Value(const T& value) {
    if (!in_object_) return Fail(kNotAnObject);
    object_[key_] = value;
    return true;
  }
  bool Fail(const std::string& error) {
    error_ = error;
    return false;
  }
  std::string AtKey() const { return "key '" + key_ + "': "; }

  // nlohmann-json's message without its "[json.exception.parse_error.101] parse error at line 1,
  // column 8: " prefix: the column is given already, and a message is one line.
  static std::string Describe(const nlohmann::detail::exception& e) {
    std::string what = e.what();
    const auto id_end = what.find("] ");
    if (id_end != std::string::npos) what.erase(0, id_end + 2);
    const auto location_end = what.find(": ");
    if (what.rfind("parse error", 0) == 0 && location_end != std::string::npos) {
      what.erase(0, location_end + 2);
    }
    return what;
  }

  JsonObject object_;
  bool in_object_ = false;
  std::string key_;
  std::set<std::string> keys_;
  std::string error_;
};

bool AllNumbersFinite(const JsonObject& value) {
  if (value.is_number_float()) return std::isfinite(value.get<double>());
  if (!value.is_structured()) return true;
  for (const JsonObject& element : value) {
    if (!AllNumbersFinite(element)) return false;
  }
  return true;
}

}  // namespace

std::string JsonTypeName(const JsonObject& value) {
  if (value.is_string()) return "a string";
  if (value.is_number()) return "a number";
  if (value.is_boolean()) return "a boolean";
  if (value.is_object()) return "an object";
  if (value.is_array()) return "an array";
  return "null";
}

bool ParseJsonObject(std::string_view text, JsonObject* object, std::string* error) {
  FlatObjectReader reader;
  if (!JsonObject::sax_parse(text.begin(), text.end(), &reader)) {
    *error = reader.error();
    return false;
  }
  *object = std::move(reader.object());
  return true;
}

bool WriteJsonLine(const JsonObject& object, std::string* line) {
  if (!AllNumbersFinite(object)) return false;
  *line = object.dump(kCompact, ' ', /*ensure_ascii=*/false, JsonObject::error_handler_t::replace);
  line->push_back('\n');
  return true;
}

}  // namespace mimic::robot
