#include "robot/line_splitter.h"

namespace mimic::robot {

void LineSplitter::Append(std::string_view bytes) { buffer_.append(bytes); }

LineSplitter::Result LineSplitter::Next(std::string* line) {
  while (true) {
    const auto newline = buffer_.find('\n');
    if (discarding_) {
      if (newline == std::string::npos) {
        buffer_.clear();
        return Result::kNone;
      }
      buffer_.erase(0, newline + 1);
      discarding_ = false;
      continue;
    }
    if (newline == std::string::npos) {
      if (buffer_.size() < max_line_bytes_) return Result::kNone;
      // Already too long without its newline: drop it now rather than buffer it.
      buffer_.clear();
      discarding_ = true;
      return Result::kTooLong;
    }
    if (newline + 1 > max_line_bytes_) {
      buffer_.erase(0, newline + 1);
      return Result::kTooLong;
    }
    line->assign(buffer_, 0, newline);
    buffer_.erase(0, newline + 1);
    return Result::kLine;
  }
}

void LineSplitter::Clear() {
  buffer_.clear();
  discarding_ = false;
}

}  // namespace mimic::robot
