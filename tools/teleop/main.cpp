// mimic_teleop: the teleoperation pipeline. This first slice replays a dataset through the
// estimator as fast as possible and writes the run folder (docs/teleop.md); the robot link,
// live sources and the overlay come later.
//   mimic_teleop --dataset DIR --config configs/paper.yaml --out RUN [--no-inertial] [--no-vision]
// Exit status 0 on success, 1 when the run failed, 2 on bad input (naming the flag or file).

#include <glog/logging.h>

#include <exception>
#include <iostream>

#include "core/error.h"
#include "tools/common/exit_codes.h"
#include "tools/teleop/replay.h"

int main(int argc, char** argv) {
  using namespace mimic::tools;
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  const teleop::CommandLine cl = teleop::ParseCommandLine(argc, argv);
  if (cl.help) {
    std::cout << teleop::Usage() << "\n";
    return kExitOk;
  }
  if (!cl.error.empty()) {
    std::cerr << cl.error << "\nusage: " << teleop::Usage() << "\n";
    return kExitBadInput;
  }
  teleop::ReplayOutcome outcome;
  mimic::tools::RunFolder run;
  try {
    teleop::CheckOutputFolder(cl.options.out_dir);
  } catch (const std::exception& e) {
    std::cerr << "--out: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    run = teleop::Replay(cl.options, &outcome);
  } catch (const mimic::core::Error& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    teleop::WriteRunFolderAtomically(cl.options.out_dir, run);
  } catch (const std::exception& e) {
    std::cerr << "--out " << cl.options.out_dir << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  LOG(INFO) << outcome.frames << " frames in " << outcome.wall_s << " s; " << run.map.size()
            << " map points; " << outcome.unhealthy_frames << " unhealthy frames; "
            << outcome.rejected_updates << " rejected updates -> " << cl.options.out_dir;
  return outcome.unhealthy_frames > 0 ? kExitFailure : kExitOk;
}
