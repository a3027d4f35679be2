#include "core/text_table.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace mimic::core {

namespace {

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

}  // namespace

TableReader::TableReader(const std::string& path, char delimiter)
    : path_(path), delimiter_(delimiter), in_(path) {
  if (!in_.is_open()) ThrowFileError(path, std::string("cannot open file: ") + std::strerror(errno));
}

bool TableReader::Next() {
  while (std::getline(in_, text_)) {
    ++line_number_;
    const std::string trimmed = Trim(text_);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    fields_.clear();
    if (delimiter_ == ' ') {
      std::size_t pos = 0;
      while (pos < trimmed.size()) {
        const auto begin = trimmed.find_first_not_of(" \t", pos);
        if (begin == std::string::npos) break;
        auto end = trimmed.find_first_of(" \t", begin);
        if (end == std::string::npos) end = trimmed.size();
        fields_.push_back(trimmed.substr(begin, end - begin));
        pos = end;
      }
    } else {
      std::size_t begin = 0;
      while (true) {
        const auto end = trimmed.find(delimiter_, begin);
        fields_.push_back(Trim(trimmed.substr(begin, end - begin)));
        if (end == std::string::npos) break;
        begin = end + 1;
      }
    }
    return true;
  }
  if (in_.bad()) Fail("read error");
  return false;
}

void TableReader::Fail(const std::string& message) const {
  ThrowFileLineError(path_, line_number_, message);
}

void TableReader::RequireFields(int n) const {
  if (size() < n) {
    Fail("row has " + std::to_string(size()) + " fields, expected " + std::to_string(n) +
         " (truncated row?)");
  }
}

const std::string& TableReader::String(int column) const {
  RequireFields(column + 1);
  return fields_[column];
}

double TableReader::Double(int column) const {
  const std::string& field = String(column);
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE) {
    Fail("column " + std::to_string(column + 1) + ": '" + field + "' is not a number");
  }
  if (!std::isfinite(value)) {
    Fail("column " + std::to_string(column + 1) + ": '" + field + "' is not finite");
  }
  return value;
}

std::int64_t TableReader::Int64(int column) const {
  const std::string& field = String(column);
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(field.c_str(), &end, 10);
  if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE) {
    Fail("column " + std::to_string(column + 1) + ": '" + field + "' is not an integer");
  }
  return static_cast<std::int64_t>(value);
}

AtomicFileWriter::AtomicFileWriter(const std::string& path)
    : path_(path), temp_path_(path + ".part") {
  out_.open(temp_path_, std::ios::out | std::ios::trunc);
  if (!out_.is_open()) {
    ThrowFileError(path, std::string("cannot write file: ") + std::strerror(errno));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

void AtomicFileWriter::Commit() {
  out_.flush();
  const bool ok = out_.good();
  out_.close();
  if (!ok) ThrowFileError(path_, "write failed");
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) ThrowFileError(path_, "cannot move the written file into place: " + ec.message());
  committed_ = true;
}

}  // namespace mimic::core
