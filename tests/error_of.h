#pragma once
// The message of the core::Error a callable throws, for tests of bad input.

#include <string>

#include "core/error.h"

namespace mimic::test {

// What `run` throws as core::Error ("" when it throws none; any other exception propagates).
template <typename Run>
std::string ErrorOf(const Run& run) {
  try {
    run();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace mimic::test
