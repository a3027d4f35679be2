#pragma once
// Exit statuses shared by every mimic executable.

namespace mimic::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // the run itself failed (estimate lost, peer gone)
inline constexpr int kExitBadInput = 2;  // a flag, file or value was wrong; nothing was written

}  // namespace mimic::tools
