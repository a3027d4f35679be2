#include "tools/eval/json_writer.h"

#include <cmath>
#include <cstdio>

#include "core/number_format.h"

namespace mimic::tools::eval {

namespace {
constexpr int kIndent = 2;
constexpr unsigned char kFirstPrintable = 0x20;
}  // namespace

void JsonWriter::Newline() {
  out_ << '\n' << std::string(has_element_.size() * kIndent, ' ');
}

void JsonWriter::BeforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!has_element_.empty()) {
    if (has_element_.back()) out_ << ',';
    has_element_.back() = true;
    Newline();
  }
}

void JsonWriter::BeginObject() {
  BeforeValue();
  out_ << '{';
  has_element_.push_back(false);
}

void JsonWriter::EndObject() {
  const bool had = has_element_.back();
  has_element_.pop_back();
  if (had) Newline();
  out_ << '}';
  if (has_element_.empty()) out_ << '\n';
}

void JsonWriter::BeginArray() {
  BeforeValue();
  out_ << '[';
  has_element_.push_back(false);
}

void JsonWriter::EndArray() {
  const bool had = has_element_.back();
  has_element_.pop_back();
  if (had) Newline();
  out_ << ']';
}

void JsonWriter::Key(const std::string& key) {
  BeforeValue();
  WriteEscaped(key);
  out_ << ": ";
  after_key_ = true;
}

void JsonWriter::String(const std::string& value) {
  BeforeValue();
  WriteEscaped(value);
}

void JsonWriter::WriteEscaped(const std::string& value) {
  out_ << '"';
  for (const char c : value) {
    switch (c) {
      case '"': out_ << "\\\""; break;
      case '\\': out_ << "\\\\"; break;
      case '\n': out_ << "\\n"; break;
      case '\r': out_ << "\\r"; break;
      case '\t': out_ << "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < kFirstPrintable) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04x", static_cast<unsigned>(c));
          out_ << buffer;
        } else {
          out_ << c;
        }
    }
  }
  out_ << '"';
}

void JsonWriter::Number(double value) {
  BeforeValue();
  if (std::isfinite(value)) {
    out_ << core::FormatExact(value);
  } else {
    out_ << "null";
  }
}

void JsonWriter::Integer(std::int64_t value) {
  BeforeValue();
  out_ << value;
}

void JsonWriter::Bool(bool value) {
  BeforeValue();
  out_ << (value ? "true" : "false");
}

void JsonWriter::Null() {
  BeforeValue();
  out_ << "null";
}

void JsonWriter::NumberArray(const std::string& key, const std::vector<double>& values) {
  Key(key);
  // Inline, one line: per-pose arrays would otherwise take a line per number.
  BeforeValue();
  out_ << '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out_ << ", ";
    out_ << (std::isfinite(values[i]) ? core::FormatExact(values[i]) : "null");
  }
  out_ << ']';
}

}  // namespace mimic::tools::eval
