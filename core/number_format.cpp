#include "core/number_format.h"

#include <charconv>
#include <system_error>

namespace mimic::core {

namespace {
// Longest shortest-round-trip text of a double: sign, 17 digits, point, exponent "e-308".
constexpr int kMaxDoubleChars = 32;
}  // namespace

std::string FormatExact(double value) {
  char buffer[kMaxDoubleChars];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  // Cannot fail with this buffer size; fall back to an honest marker rather than garbage.
  if (result.ec != std::errc()) return "nan";
  return std::string(buffer, result.ptr);
}

std::string FormatYamlReal(double value) {
  std::string text = FormatExact(value);
  if (text.find_first_of(".eEna") == std::string::npos) text += ".0";
  return text;
}

}  // namespace mimic::core
