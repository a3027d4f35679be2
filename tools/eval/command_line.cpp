#include "tools/eval/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace mimic::tools::eval {

std::vector<double> ParseNumberList(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  if (text.empty()) return values;
  std::size_t begin = 0;
  while (true) {
    const auto end = text.find(',', begin);
    const std::string item = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    char* stop = nullptr;
    errno = 0;
    const double value = std::strtod(item.c_str(), &stop);
    if (item.empty() || stop != item.c_str() + item.size() || errno != 0 || !std::isfinite(value)) {
      throw core::Error("flag --" + flag + ": '" + item + "' in '" + text + "' is not a number");
    }
    values.push_back(value);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return values;
}

}  // namespace mimic::tools::eval
