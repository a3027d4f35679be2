#include "core/printable.h"

namespace mimic::core {

std::string Printable(std::string_view text, std::size_t max_bytes) {
  static const char kHex[] = "0123456789abcdef";
  constexpr unsigned char kFirstPrintable = 0x20;  // ' '
  constexpr unsigned char kLastPrintable = 0x7e;   // '~'
  std::string out;
  const std::size_t n = text.size() < max_bytes ? text.size() : max_bytes;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= kFirstPrintable && c <= kLastPrintable) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (n < text.size()) out += "...";
  return out;
}

}  // namespace mimic::core
