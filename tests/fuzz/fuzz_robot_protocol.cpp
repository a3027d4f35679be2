// The robot protocol decoder (robot/protocol.h): the byte stream split into lines as the
// robot simulator and the link split it, each line decoded as both sides decode it.

#include "robot/line_splitter.h"
#include "robot/protocol.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mimic;
  robot::LineSplitter lines(robot::kMaxLineBytes);
  lines.Append(fuzz::AsText(data, size));
  std::string line;
  while (true) {
    const robot::LineSplitter::Result result = lines.Next(&line);
    if (result == robot::LineSplitter::Result::kNone) break;
    if (result == robot::LineSplitter::Result::kTooLong) continue;
    robot::ClientMessage client;
    std::string reason;
    robot::DecodeClientMessage(line, &client, &reason);
    robot::RobotMessage message;
    robot::DecodeRobotMessage(line, &message, &reason);
  }
  return 0;
}
