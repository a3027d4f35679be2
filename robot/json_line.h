#pragma once
// The JSON of the robot protocol (docs/robot-protocol.md, "Transport and framing"): one
// message is one line holding one flat JSON object. nlohmann-json reads and writes it; this
// adds what the protocol restricts. Rejected, each with a reason: what is not JSON (named by
// nlohmann-json with the byte column: NaN, Infinity, leading zeros, control characters in
// strings, invalid escapes and invalid UTF-8, text after the object), numbers that do not fit
// a double, and, though JSON, anything but one object of strings, numbers and booleans: null,
// nested objects and arrays, duplicate keys (RFC 8259 leaves their meaning open).

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace mimic::robot {

// A flat object, its keys in the order written. Integers stay integers (number_integer or
// number_unsigned, read exactly beyond 2^53); a number with a fraction or an exponent is a
// number_float.
using JsonObject = nlohmann::ordered_json;

// "a string", "a number", "a boolean" (or "an object", "an array", "null").
std::string JsonTypeName(const JsonObject& value);

// Parses `text` (one line, without or with its trailing newline) into *object. On failure
// returns false, leaves *object untouched and sets *error, e.g. "column 1: syntax error while
// parsing value - invalid literal; last read: 'g'" or "key 'seq': null is not allowed".
bool ParseJsonObject(std::string_view text, JsonObject* object, std::string* error);

// `object` as one line and a '\n' in *line; false (and *line untouched) when a number in it is
// not finite (JSON has no form for one). Numbers are written as the shortest text that reads
// back as the same double; invalid UTF-8 in a string becomes U+FFFD.
bool WriteJsonLine(const JsonObject& object, std::string* line);

}  // namespace mimic::robot
