#include "core/error.h"

namespace mimic::core {

void ThrowFileError(const std::string& file, const std::string& message) {
  throw Error(file + ": " + message);
}

void ThrowFileLineError(const std::string& file, int line, const std::string& message) {
  throw Error(file + ":" + std::to_string(line) + ": " + message);
}

}  // namespace mimic::core
