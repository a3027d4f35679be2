#pragma once
// Exit statuses shared by every mimic executable.

#include <exception>
#include <iostream>

#include "core/error.h"

namespace mimic::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // the run itself failed (estimate lost, peer gone)
inline constexpr int kExitBadInput = 2;  // a flag, file or value was wrong; nothing was written

// Runs a tool's body and maps what it throws to the exit status: core::Error (bad input,
// message naming the file, key or flag) to kExitBadInput, anything else to kExitFailure with
// the tool's name; both messages on stderr.
template <typename Body>
int RunWithExitStatus(const char* tool, Body body) {
  try {
    return body();
  } catch (const core::Error& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace mimic::tools
