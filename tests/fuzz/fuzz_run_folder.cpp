// The run-folder reader (tools/common/run_folder.h): the input's parts (split at "\n@@\n") are
// the folder's trajectory.tum, map.csv, timing.csv, pose_covariance.csv, tracks.csv and
// commands.csv, in this order; missing parts are missing files.

#include <filesystem>

#include "tests/fuzz/fuzz_input.h"
#include "tools/common/run_folder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mimic;
  static const char* const kFiles[] = {"trajectory.tum",      "map.csv",    "timing.csv",
                                       "pose_covariance.csv", "tracks.csv", "commands.csv"};
  const std::filesystem::path dir = fuzz::ScratchDir() / "run";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::vector<std::string_view> parts = fuzz::SplitParts(fuzz::AsText(data, size));
  for (std::size_t i = 0; i < parts.size() && i < std::size(kFiles); ++i) {
    fuzz::WriteScratch(std::string("run/") + kFiles[i], parts[i]);
  }
  fuzz::Expect([&] { tools::ReadRunFolder(dir.string()); });
  return 0;
}
