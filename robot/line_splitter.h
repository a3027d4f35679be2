#pragma once
// Splits a byte stream into '\n'-terminated lines, refusing lines longer than a limit without
// ever holding more than the limit in memory.

#include <cstddef>
#include <string>
#include <string_view>

namespace mimic::robot {

class LineSplitter {
 public:
  explicit LineSplitter(std::size_t max_line_bytes) : max_line_bytes_(max_line_bytes) {}

  void Append(std::string_view bytes);

  enum class Result { kNone, kLine, kTooLong };
  // kLine: *line holds the next complete line, without its '\n'. kTooLong: a line exceeded the
  // limit (newline included); it is reported once and its bytes are dropped up to its newline.
  // kNone: no complete line yet.
  Result Next(std::string* line);

  void Clear();

 private:
  std::size_t max_line_bytes_;
  std::string buffer_;
  bool discarding_ = false;  // inside an overlong line, dropping bytes until its newline
};

}  // namespace mimic::robot
