#pragma once
// Errors that reach the user: every one names the file, and the line or key, that caused it.
// Tools catch mimic::core::Error in main() and exit with status 2 (bad input).

#include <stdexcept>
#include <string>

namespace mimic::core {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "FILE: message" / "FILE:LINE: message", the format compilers use, so editors can jump there.
[[noreturn]] void ThrowFileError(const std::string& file, const std::string& message);
[[noreturn]] void ThrowFileLineError(const std::string& file, int line, const std::string& message);

}  // namespace mimic::core
