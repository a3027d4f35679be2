#pragma once
// Text from outside (a network line, a file's field) as it may go into a log or a message:
// control bytes and bytes outside printable ASCII written as \xNN (and '\' as "\\"), so that a
// hostile sender cannot put terminal escape sequences or binary into the operator's terminal
// or log (issue 23).

#include <cstddef>
#include <string>
#include <string_view>

namespace mimic::core {

// The escaped text of at most the first `max_bytes` bytes of `text`, with "..." when cut.
std::string Printable(std::string_view text, std::size_t max_bytes);

}  // namespace mimic::core
