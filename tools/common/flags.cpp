#include "tools/common/flags.h"

#include <gflags/gflags.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "tools/common/exit_codes.h"

namespace mimic::tools {

namespace {

const char* const kBoolType = "bool";
const char* const kDoubleType = "double";
const char* const kNegationPrefix = "no";
const char* const kEndOfFlags = "--";
// Only the flags defined in mimic's tools/ are listed by --help, not glog's and gflags' own.
const char* const kOwnFlagsPath = "tools/";

// A command-line argument that is a flag: "-name", "--name" or either with "=value".
struct FlagArgument {
  std::string name;
  bool has_value = false;
  std::string value;
};

bool IsFlag(const std::string& arg) { return arg.size() >= 2 && arg[0] == '-'; }

FlagArgument SplitFlag(const std::string& arg) {
  const std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
  const auto equals = body.find('=');
  FlagArgument flag;
  flag.name = body.substr(0, equals);
  flag.has_value = equals != std::string::npos;
  if (flag.has_value) flag.value = body.substr(equals + 1);
  return flag;
}

// Whether "--NAME" negates a boolean flag (gflags' "--noverbose" for "verbose").
bool IsNegation(const FlagArgument& flag) {
  gflags::CommandLineFlagInfo info;
  return !flag.has_value && flag.name.rfind(kNegationPrefix, 0) == 0 &&
         gflags::GetCommandLineFlagInfo(flag.name.substr(2).c_str(), &info) &&
         info.type == kBoolType;
}

// "" when `value` is a valid value of the flag, else why not. gflags parses it (on a copy of
// the flags, restored on return), so what is accepted here is exactly what gflags accepts.
std::string CheckValue(const gflags::CommandLineFlagInfo& info, const std::string& value) {
  {
    gflags::FlagSaver restore_flags;
    if (gflags::SetCommandLineOption(info.name.c_str(), value.c_str()).empty()) {
      return "flag --" + info.name + ": '" + value + "' is not a valid " + info.type;
    }
  }
  if (info.type == kDoubleType && !std::isfinite(std::strtod(value.c_str(), nullptr))) {
    return "flag --" + info.name + ": '" + value + "' is not a finite number";
  }
  return "";
}

}  // namespace

std::string CheckFlags(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == kEndOfFlags) {
      if (i + 1 < argc) {
        return std::string("unexpected argument '") + argv[i + 1] + "' (every input is a flag)";
      }
      break;
    }
    if (!IsFlag(arg)) return "unexpected argument '" + arg + "' (every input is a flag)";
    const FlagArgument flag = SplitFlag(arg);
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(flag.name.c_str(), &info)) {
      if (IsNegation(flag)) continue;
      return "unknown flag --" + flag.name + " (see --help)";
    }
    if (info.type == kBoolType && !flag.has_value) continue;
    std::string value = flag.value;
    if (!flag.has_value) {
      if (i + 1 >= argc) return "flag --" + info.name + " is missing its value";
      value = argv[++i];
    }
    const std::string problem = CheckValue(info, value);
    if (!problem.empty()) return problem;
  }
  return "";
}

bool HelpRequested(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == kEndOfFlags) break;
    if (arg == "--help" || arg == "-help" || arg == "-h") return true;
  }
  return false;
}

std::optional<int> ParseFlags(const std::string& usage, int* argc, char*** argv) {
  gflags::SetUsageMessage(usage);
  if (HelpRequested(*argc, *argv)) {
    gflags::ShowUsageWithFlagsRestrict((*argv)[0], kOwnFlagsPath);
    return kExitOk;
  }
  const std::string problem = CheckFlags(*argc, *argv);
  if (!problem.empty()) {
    std::cerr << problem << "\n";
    return kExitBadInput;
  }
  gflags::ParseCommandLineFlags(argc, argv, /*remove_flags=*/true);
  return std::nullopt;
}

bool FlagGiven(const char* name) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(name, &info) && !info.is_default;
}

}  // namespace mimic::tools
