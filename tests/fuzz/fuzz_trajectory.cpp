// The trajectory readers (core/trajectory.h): TUM and KITTI.

#include "core/trajectory.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mimic;
  const std::string path = fuzz::WriteScratch("trajectory.txt", fuzz::AsText(data, size));
  fuzz::Expect([&] { core::ReadTumTrajectory(path); });
  fuzz::Expect([&] { core::ReadKittiTrajectory(path); });
  fuzz::Expect([&] { core::ReadKittiTrajectory(path, 33333333); });
  return 0;
}
