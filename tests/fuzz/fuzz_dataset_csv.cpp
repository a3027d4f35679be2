// The dataset's CSV readers (core/sensor_csv.h, core/markers.h, the ground truth): one input,
// read as each table.

#include "core/markers.h"
#include "core/sensor_csv.h"
#include "core/trajectory.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mimic;
  const std::string path = fuzz::WriteScratch("data.csv", fuzz::AsText(data, size));
  fuzz::Expect([&] { core::ReadInertialCsv(path, core::SensorRanges{}); });
  fuzz::Expect([&] { core::ReadOrientationCsv(path); });
  fuzz::Expect([&] { core::ReadCameraIndex(path, fuzz::ScratchDir().string()); });
  fuzz::Expect([&] { core::ReadMarkerEvents(path); });
  fuzz::Expect([&] { core::ReadEurocGroundTruth(path); });
  return 0;
}
