#pragma once
// gflags exits with status 1 on an unknown flag or a value that does not parse; mimic's tools
// promise status 2 for every bad input. CheckCommandLine finds those errors first, so main()
// can report them (naming the flag) and exit with kExitBadInput.

#include <string>
#include <vector>

namespace mimic::tools::eval {

// Every "-name", "--name", "--name=value" or "--name value" of argv[1..] must be a defined
// flag (or "--noname" of a boolean one) whose value parses as the flag's type. Returns ""
// when all are well, else a message naming the first bad flag. Values are only checked, not
// kept: gflags parses the command line afterwards as usual.
std::string CheckCommandLine(int argc, char** argv);

// "1,2,5" -> {1, 2, 5}; throws core::Error naming `flag` on an empty item or a non-number.
std::vector<double> ParseNumberList(const std::string& text, const std::string& flag);

}  // namespace mimic::tools::eval
