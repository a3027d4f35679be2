#pragma once
// Shared by the libFuzzer targets (tests/fuzz/, docs/testing.md "Fuzzing"): the readers under
// test take file paths, so an input is written to files in a scratch folder of this process;
// bad input must come back as core::Error, and anything else (another exception, a crash, a
// sanitizer report, a hang) is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace mimic::fuzz {

// A scratch folder of this process, created on first use (under $TMPDIR, else /tmp).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp != nullptr ? tmp : "/tmp") /
                              ("mimic_fuzz." + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `bytes` to ScratchDir()/name and returns the path.
inline std::string WriteScratch(const std::string& name, std::string_view bytes) {
  const std::filesystem::path path = ScratchDir() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(),
                                                                 static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

// The input split at each "\n@@\n" into parts (for targets that read several files); a
// separator the input lacks gives one part.
inline std::vector<std::string_view> SplitParts(std::string_view input) {
  static constexpr std::string_view kSeparator = "\n@@\n";
  std::vector<std::string_view> parts;
  while (true) {
    const std::size_t at = input.find(kSeparator);
    if (at == std::string_view::npos) break;
    parts.push_back(input.substr(0, at));
    input.remove_prefix(at + kSeparator.size());
  }
  parts.push_back(input);
  return parts;
}

// Runs `read`; core::Error is the expected answer to bad input, anything else propagates
// (libFuzzer reports the uncaught exception as a crash).
template <typename Read>
void Expect(const Read& read) {
  try {
    read();
  } catch (const core::Error&) {
  }
}

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

}  // namespace mimic::fuzz
