#include "robot/json_line.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "core/number_format.h"

namespace mimic::robot {

namespace {

constexpr char kHexDigits[] = "0123456789abcdef";
// Code points at or below this are control characters JSON requires escaped in strings.
constexpr unsigned char kLastControlChar = 0x1f;
constexpr std::uint32_t kHighSurrogateFirst = 0xd800;
constexpr std::uint32_t kLowSurrogateFirst = 0xdc00;
constexpr std::uint32_t kLowSurrogateLast = 0xdfff;
constexpr std::uint32_t kSurrogateBits = 10;
constexpr std::uint32_t kSurrogateMask = 0x3ff;
constexpr std::uint32_t kSupplementaryFirst = 0x10000;
constexpr std::uint32_t kLastCodePoint = 0x10ffff;

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void AppendUtf8(std::uint32_t code_point, std::string* out) {
  if (code_point < 0x80) {
    out->push_back(static_cast<char>(code_point));
  } else if (code_point < 0x800) {
    out->push_back(static_cast<char>(0xc0 | (code_point >> 6)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3f)));
  } else if (code_point < kSupplementaryFirst) {
    out->push_back(static_cast<char>(0xe0 | (code_point >> 12)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 6) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3f)));
  } else {
    out->push_back(static_cast<char>(0xf0 | (code_point >> 18)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 12) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 6) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3f)));
  }
}

// A recursive-descent parser for one flat object; the first error wins.
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  bool ParseObject(JsonObject* object) {
    SkipSpace();
    if (AtEnd()) return Fail("empty message, expected an object");
    if (Peek() != '{') return Fail("expected '{' (a message is one JSON object)");
    ++pos_;
    SkipSpace();
    if (!AtEnd() && Peek() == '}') {
      ++pos_;
      return ExpectEnd();
    }
    while (true) {
      SkipSpace();
      if (AtEnd() || Peek() != '"') return Fail("expected a string key");
      const std::size_t key_pos = pos_;
      std::string key;
      if (!ParseString(&key)) return false;
      SkipSpace();
      if (AtEnd() || Peek() != ':') return Fail("expected ':' after the key");
      ++pos_;
      SkipSpace();
      JsonValue value;
      if (!ParseValue(&value)) return false;
      if (!object->Add(key, std::move(value))) {
        pos_ = key_pos;
        return Fail("duplicate key '" + key + "'");
      }
      SkipSpace();
      if (AtEnd()) return Fail("unterminated object, expected ',' or '}'");
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      if (Peek() == '}') {
        ++pos_;
        return ExpectEnd();
      }
      return Fail("expected ',' or '}'");
    }
  }

  const std::string& error() const { return error_; }

 private:
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return text_[pos_]; }

  bool Fail(const std::string& message) {
    if (error_.empty()) error_ = "column " + std::to_string(pos_ + 1) + ": " + message;
    return false;
  }

  void SkipSpace() {
    while (!AtEnd() && (Peek() == ' ' || Peek() == '\t' || Peek() == '\n' || Peek() == '\r'))
      ++pos_;
  }

  bool ExpectEnd() {
    SkipSpace();
    if (!AtEnd()) return Fail("unexpected text after the object");
    return true;
  }

  bool ParseValue(JsonValue* value) {
    if (AtEnd()) return Fail("expected a value");
    const char c = Peek();
    if (c == '"') {
      std::string s;
      if (!ParseString(&s)) return false;
      *value = JsonValue::String(std::move(s));
      return true;
    }
    if (c == '-' || IsDigit(c)) return ParseNumber(value);
    if (c == 't' || c == 'f') return ParseBool(value);
    if (text_.substr(pos_, 4) == "null") {
      return Fail("null is not allowed (values are strings, numbers or booleans)");
    }
    if (c == '{' || c == '[') return Fail("nested objects and arrays are not allowed");
    return Fail(std::string("unexpected character '") + c + "', expected a value");
  }

  bool ParseBool(JsonValue* value) {
    for (const std::string_view word : {std::string_view("true"), std::string_view("false")}) {
      if (text_.substr(pos_, word.size()) == word) {
        pos_ += word.size();
        *value = JsonValue::Bool(word == "true");
        return true;
      }
    }
    return Fail("invalid literal (expected true or false)");
  }

  bool ParseDigits() {
    if (AtEnd() || !IsDigit(Peek())) return Fail("expected a digit");
    while (!AtEnd() && IsDigit(Peek())) ++pos_;
    return true;
  }

  bool ParseNumber(JsonValue* value) {
    const std::size_t begin = pos_;
    if (Peek() == '-') ++pos_;
    if (AtEnd() || !IsDigit(Peek())) return Fail("expected a digit after '-'");
    if (Peek() == '0') {
      ++pos_;
      if (!AtEnd() && IsDigit(Peek())) return Fail("leading zeros are not allowed");
    } else {
      ParseDigits();
    }
    if (!AtEnd() && Peek() == '.') {
      ++pos_;
      if (!ParseDigits()) return false;
    }
    if (!AtEnd() && (Peek() == 'e' || Peek() == 'E')) {
      ++pos_;
      if (!AtEnd() && (Peek() == '+' || Peek() == '-')) ++pos_;
      if (!ParseDigits()) return false;
    }
    const std::string_view literal = text_.substr(begin, pos_ - begin);
    double number = 0.0;
    const auto result = std::from_chars(literal.data(), literal.data() + literal.size(), number);
    if (result.ec == std::errc::result_out_of_range || !std::isfinite(number)) {
      pos_ = begin;
      return Fail("number " + std::string(literal) + " is out of the range of a double");
    }
    if (result.ec != std::errc() || result.ptr != literal.data() + literal.size()) {
      pos_ = begin;
      return Fail("invalid number " + std::string(literal));
    }
    *value = JsonValue::Number(std::string(literal), number);
    return true;
  }

  // Four hex digits after "\u".
  bool ParseHex4(std::uint32_t* unit) {
    if (pos_ + 4 > text_.size()) return Fail("truncated \\u escape");
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const int h = HexValue(text_[pos_ + i]);
      if (h < 0) return Fail("invalid hex digit in \\u escape");
      v = (v << 4) | static_cast<std::uint32_t>(h);
    }
    pos_ += 4;
    *unit = v;
    return true;
  }

  bool ParseUnicodeEscape(std::string* out) {
    std::uint32_t unit = 0;
    if (!ParseHex4(&unit)) return false;
    if (unit >= kLowSurrogateFirst && unit <= kLowSurrogateLast) {
      return Fail("lone low surrogate in \\u escape");
    }
    if (unit >= kHighSurrogateFirst && unit < kLowSurrogateFirst) {
      if (text_.substr(pos_, 2) != "\\u") return Fail("high surrogate not followed by \\u");
      pos_ += 2;
      std::uint32_t low = 0;
      if (!ParseHex4(&low)) return false;
      if (low < kLowSurrogateFirst || low > kLowSurrogateLast) {
        return Fail("high surrogate not followed by a low surrogate");
      }
      unit = kSupplementaryFirst +
             (((unit - kHighSurrogateFirst) << kSurrogateBits) | (low - kLowSurrogateFirst));
    }
    AppendUtf8(unit, out);
    return true;
  }

  // One UTF-8 encoded character starting with a byte >= 0x80, copied to *out.
  bool ParseUtf8(std::string* out) {
    const auto lead = static_cast<unsigned char>(Peek());
    int continuation = 0;
    std::uint32_t code_point = 0;
    std::uint32_t min_code_point = 0;  // below it the encoding is overlong
    if (lead >= 0xc2 && lead <= 0xdf) {
      continuation = 1;
      code_point = lead & 0x1f;
      min_code_point = 0x80;
    } else if (lead >= 0xe0 && lead <= 0xef) {
      continuation = 2;
      code_point = lead & 0x0f;
      min_code_point = 0x800;
    } else if (lead >= 0xf0 && lead <= 0xf4) {
      continuation = 3;
      code_point = lead & 0x07;
      min_code_point = kSupplementaryFirst;
    } else {
      return Fail("invalid UTF-8 lead byte");
    }
    if (pos_ + continuation >= text_.size()) return Fail("truncated UTF-8 sequence");
    for (int i = 1; i <= continuation; ++i) {
      const auto b = static_cast<unsigned char>(text_[pos_ + i]);
      if ((b & 0xc0) != 0x80) return Fail("invalid UTF-8 continuation byte");
      code_point = (code_point << 6) | (b & 0x3f);
    }
    if (code_point < min_code_point || code_point > kLastCodePoint ||
        (code_point >= kHighSurrogateFirst && code_point <= kLowSurrogateLast)) {
      return Fail("invalid UTF-8 sequence");
    }
    out->append(text_.substr(pos_, continuation + 1));
    pos_ += continuation + 1;
    return true;
  }

  bool ParseString(std::string* out) {
    ++pos_;  // the opening quote
    while (true) {
      if (AtEnd()) return Fail("unterminated string");
      const char c = Peek();
      const auto byte = static_cast<unsigned char>(c);
      if (c == '"') {
        ++pos_;
        return true;
      }
      if (byte <= kLastControlChar) return Fail("control character in a string");
      if (byte >= 0x80) {
        if (!ParseUtf8(out)) return false;
        continue;
      }
      if (c != '\\') {
        out->push_back(c);
        ++pos_;
        continue;
      }
      ++pos_;
      if (AtEnd()) return Fail("unterminated escape");
      const char e = Peek();
      ++pos_;
      switch (e) {
        case '"': out->push_back('"'); break;
        case '\\': out->push_back('\\'); break;
        case '/': out->push_back('/'); break;
        case 'b': out->push_back('\b'); break;
        case 'f': out->push_back('\f'); break;
        case 'n': out->push_back('\n'); break;
        case 'r': out->push_back('\r'); break;
        case 't': out->push_back('\t'); break;
        case 'u':
          if (!ParseUnicodeEscape(out)) return false;
          break;
        default: --pos_; return Fail(std::string("invalid escape '\\") + e + "'");
      }
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::string error_;
};

void AppendEscaped(std::string_view s, std::string* out) {
  out->push_back('"');
  for (const char c : s) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(c);
    } else if (c == '\n') {
      out->append("\\n");
    } else if (byte <= kLastControlChar) {
      out->append("\\u00");
      out->push_back(kHexDigits[byte >> 4]);
      out->push_back(kHexDigits[byte & 0xf]);
    } else {
      out->push_back(c);
    }
  }
  out->push_back('"');
}

}  // namespace

JsonValue JsonValue::String(std::string text) {
  JsonValue v;
  v.type_ = Type::kString;
  v.text_ = std::move(text);
  return v;
}

JsonValue JsonValue::Number(std::string literal, double value) {
  JsonValue v;
  v.type_ = Type::kNumber;
  v.text_ = std::move(literal);
  v.number_ = value;
  return v;
}

JsonValue JsonValue::Bool(bool value) {
  JsonValue v;
  v.type_ = Type::kBool;
  v.bool_ = value;
  return v;
}

bool JsonValue::AsInt64(std::int64_t* value) const {
  if (type_ != Type::kNumber) return false;
  if (text_.find_first_of(".eE") != std::string::npos) return false;
  std::int64_t v = 0;
  const auto result = std::from_chars(text_.data(), text_.data() + text_.size(), v);
  if (result.ec != std::errc() || result.ptr != text_.data() + text_.size()) return false;
  *value = v;
  return true;
}

std::string JsonTypeName(JsonValue::Type type) {
  switch (type) {
    case JsonValue::Type::kString: return "a string";
    case JsonValue::Type::kNumber: return "a number";
    case JsonValue::Type::kBool: return "a boolean";
  }
  return "an unknown type";
}

const JsonValue* JsonObject::Find(std::string_view key) const {
  for (const auto& [k, v] : fields_) {
    if (k == key) return &v;
  }
  return nullptr;
}

bool JsonObject::Add(std::string key, JsonValue value) {
  if (Find(key) != nullptr) return false;
  fields_.emplace_back(std::move(key), std::move(value));
  return true;
}

bool ParseJsonObject(std::string_view text, JsonObject* object, std::string* error) {
  if (!text.empty() && text.back() == '\n') text.remove_suffix(1);
  JsonObject parsed;
  Parser parser(text);
  if (!parser.ParseObject(&parsed)) {
    *error = parser.error();
    return false;
  }
  *object = std::move(parsed);
  return true;
}

void JsonLineWriter::Key(std::string_view key) {
  body_.push_back(body_.empty() ? '{' : ',');
  AppendEscaped(key, &body_);
  body_.push_back(':');
}

JsonLineWriter& JsonLineWriter::String(std::string_view key, std::string_view value) {
  Key(key);
  AppendEscaped(value, &body_);
  return *this;
}

JsonLineWriter& JsonLineWriter::Number(std::string_view key, double value) {
  Key(key);
  if (!std::isfinite(value)) {
    ok_ = false;
    return *this;
  }
  body_.append(core::FormatExact(value));
  return *this;
}

JsonLineWriter& JsonLineWriter::Integer(std::string_view key, std::int64_t value) {
  Key(key);
  body_.append(std::to_string(value));
  return *this;
}

JsonLineWriter& JsonLineWriter::Bool(std::string_view key, bool value) {
  Key(key);
  body_.append(value ? "true" : "false");
  return *this;
}

bool JsonLineWriter::Finish(std::string* line) const {
  if (!ok_) return false;
  *line = body_.empty() ? std::string("{}") : body_ + "}";
  line->push_back('\n');
  return true;
}

}  // namespace mimic::robot
