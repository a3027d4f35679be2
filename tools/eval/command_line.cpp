#include "tools/eval/command_line.h"

#include <gflags/gflags.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace mimic::tools::eval {

namespace {

const char* const kBoolType = "bool";
const char* const kNegationPrefix = "no";

// Whether `value` parses as a flag of `type`, checked on a scratch copy so that nothing is set.
bool ValueParses(const std::string& type, const std::string& value) {
  char* end = nullptr;
  errno = 0;
  if (type == "string") return true;
  if (type == kBoolType) {
    for (const char* ok : {"true", "false", "1", "0", "yes", "no", "t", "f", "y", "n"}) {
      if (value == ok) return true;
    }
    return false;
  }
  if (value.empty()) return false;
  if (type == "double") {
    std::strtod(value.c_str(), &end);
  } else if (type == "uint32" || type == "uint64") {
    if (value[0] == '-') return false;
    std::strtoull(value.c_str(), &end, 0);
  } else {
    std::strtoll(value.c_str(), &end, 0);
  }
  return errno == 0 && end == value.c_str() + value.size();
}

}  // namespace

std::string CheckCommandLine(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;  // gflags stops parsing here too
    if (arg.size() < 2 || arg[0] != '-') continue;  // a positional argument
    const std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
    const auto equals = body.find('=');
    std::string name = body.substr(0, equals);
    const bool has_value = equals != std::string::npos;
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info)) {
      // "--noverbose" negates a boolean flag "verbose".
      const bool negation = !has_value && name.rfind(kNegationPrefix, 0) == 0 &&
                            gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info) &&
                            info.type == kBoolType;
      if (negation) continue;
      return "unknown flag --" + name + " (see --help)";
    }
    if (info.type == kBoolType && !has_value) continue;
    std::string value;
    if (has_value) {
      value = body.substr(equals + 1);
    } else if (i + 1 < argc) {
      value = argv[++i];
    } else {
      return "flag --" + name + " is missing its value";
    }
    if (!ValueParses(info.type, value)) {
      return "flag --" + name + ": '" + value + "' is not a valid " + info.type;
    }
  }
  return "";
}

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
