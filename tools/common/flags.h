#pragma once
// The command line of every mimic executable: gflags, plus the contract of docs/design.md
// ("The executables"). gflags itself exits with status 1 on an unknown flag or a value that
// does not parse, and accepts "nan" and "inf" for a double; mimic's tools promise status 2
// and a message naming the flag for every bad input, and a finite number wherever a number is
// meant. ParseFlags checks argv first and only then hands it to gflags.

#include <optional>
#include <string>

namespace mimic::tools {

// The first problem with argv[1..], or "": an unknown flag, a flag without its value, a value
// that does not parse as the flag's type (checked by gflags itself, on a scratch copy of the
// flags), a double that is not finite, an argument that is not a flag. Every message names
// the flag or the argument. "--no-NAME" is the flag "no_NAME" (gflags reads '-' in a name as
// '_'); "--noNAME" negates a boolean flag NAME, as in gflags.
std::string CheckFlags(int argc, char** argv);

// Whether argv asks for the help ("--help", "-help" or "-h" before any "--").
bool HelpRequested(int argc, char** argv);

// Parses the command line into this executable's gflags. Returns the exit status the program
// must end with now, or nothing when it goes on: with --help, `usage` and the executable's own
// flags on stdout and kExitOk; on bad input (CheckFlags), the message on stderr and
// kExitBadInput.
std::optional<int> ParseFlags(const std::string& usage, int* argc, char*** argv);

// Whether flag `name` was given on the command line (even with its default value).
bool FlagGiven(const char* name);

}  // namespace mimic::tools
