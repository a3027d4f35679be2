#pragma once
// Reading and writing the text tables mimic's files are made of (CSV, TUM, KITTI), with
// errors that name the file and the line.

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace mimic::core {

// Reads a table row by row. Blank lines and lines starting with '#' are skipped.
// With delimiter ',' fields are split on commas (spaces around them trimmed); with ' ' on
// any run of spaces or tabs.
class TableReader {
 public:
  TableReader(const std::string& path, char delimiter);  // throws core::Error if unreadable

  // Advances to the next data row; false at the end of the file.
  bool Next();

  int line() const { return line_number_; }  // 1-based line of the current row
  int size() const { return static_cast<int>(fields_.size()); }
  const std::string& file() const { return path_; }

  // Throws unless the row has at least `n` fields ("has 3 fields, expected 7").
  void RequireFields(int n) const;
  // Typed fields; each throws naming file, line and column on a bad value.
  double Double(int column) const;  // finite values only
  std::int64_t Int64(int column) const;
  const std::string& String(int column) const;

  [[noreturn]] void Fail(const std::string& message) const;

 private:
  std::string path_;
  char delimiter_;
  std::ifstream in_;
  std::string text_;
  int line_number_ = 0;
  std::vector<std::string> fields_;
};

// Writes a file through a temporary beside it, renamed into place by Commit(), so readers
// never see a half-written file; without Commit() the temporary is removed.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);  // throws core::Error if unwritable
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ofstream& stream() { return out_; }
  void Commit();  // throws core::Error if the write or the rename failed

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace mimic::core
