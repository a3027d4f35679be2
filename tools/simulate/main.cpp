// mimic_simulate: renders a scenario (configs/scenarios/*.yaml) into a dataset with ground
// truth, in the layout of docs/design.md "Data on disk".
//
//   mimic_simulate --scenario configs/scenarios/paper_markers.yaml --out DIR [--seed N]
//   mimic_simulate --random SEED --out DIR [--scenario FILE_WITH_RANDOM_SECTION]
//
// Exit status 0 on success; 2 on bad input (a flag, the scenario, an existing --out), with a
// message naming the flag, file or key, and nothing written.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdint>
#include <exception>
#include <iostream>

#include "core/error.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/simulate/random_scenario.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"

DEFINE_string(scenario, "", "scenario file (configs/scenarios/*.yaml)");
DEFINE_string(out, "", "dataset folder to create (must not exist, or be empty)");
DEFINE_int64(seed, -1, "random seed for textures and noise; -1: the scenario's `seed`");
DEFINE_int64(random, -1,
             "draw a random scenario with this seed (docs/simulator.md \"Random scenes\"): from the "
             "built-in ranges, or from --scenario's `random:` section; DIR/scenario.yaml records it");
DEFINE_bool(overwrite, false, "replace an existing dataset (a folder with mav0/) at --out");

namespace {

int Run() {
  using mimic::tools::kExitBadInput;
  if (FLAGS_scenario.empty() && FLAGS_random < 0) {
    std::cerr << "--scenario: required (a file in configs/scenarios/), unless --random SEED is given\n";
    return kExitBadInput;
  }
  if (FLAGS_random < -1) {
    std::cerr << "--random: must be >= 0, got " << FLAGS_random << "\n";
    return kExitBadInput;
  }
  if (FLAGS_random >= 0 && FLAGS_seed >= 0) {
    std::cerr << "--random and --seed: give one (--random SEED is the drawn scenario's seed)\n";
    return kExitBadInput;
  }
  if (FLAGS_out.empty()) {
    std::cerr << "--out: required (the dataset folder to create)\n";
    return kExitBadInput;
  }
  if (FLAGS_seed < -1) {
    std::cerr << "--seed: must be >= 0 (or -1 for the scenario's seed), got " << FLAGS_seed << "\n";
    return kExitBadInput;
  }
  namespace sim = mimic::tools::simulate;
  const std::int64_t draw_seed = FLAGS_random >= 0 ? FLAGS_random : FLAGS_seed;
  sim::Scenario scenario = FLAGS_scenario.empty()
                               ? sim::DrawScenario(sim::RandomOptions{}, static_cast<std::uint64_t>(draw_seed),
                                                   "--random")
                               : sim::LoadScenario(FLAGS_scenario, draw_seed);
  if (FLAGS_scenario.empty()) scenario.drawn = true;
  if (FLAGS_random >= 0 && !scenario.drawn) {
    std::cerr << "--scenario " << FLAGS_scenario
              << ": has no `random:` section, which --random needs (or leave --scenario out for the "
                 "built-in ranges)\n";
    return kExitBadInput;
  }
  const std::uint64_t seed = FLAGS_seed >= 0 ? static_cast<std::uint64_t>(FLAGS_seed) : scenario.seed;
  const std::string source = FLAGS_scenario.empty() ? "the built-in ranges" : FLAGS_scenario;
  LOG(INFO) << "simulating " << source << " (" << scenario.duration_s << " s, seed " << seed
            << ") into " << FLAGS_out;
  // The dataset has no metadata file to hold the injected faults, and its sensor.yaml files
  // record the nominal calibration on purpose, so the log is where a human sees them.
  if (scenario.faults.AnyCalibration()) {
    LOG(WARNING) << "injecting calibration faults (the dataset records the nominal calibration): "
                 << sim::DescribeFaults(scenario.faults);
  }
  if (scenario.faults.AnyScene()) {
    LOG(WARNING) << "rendering fault scenes: " << sim::DescribeSceneFaults(scenario.faults);
  }
  const sim::SimulationSummary s =
      scenario.drawn ? sim::SimulateWithScenarioFile(scenario, seed, FLAGS_out, FLAGS_overwrite,
                                                     "A random scene: mimic_simulate drew it with seed " +
                                                         std::to_string(seed) + " from " + source + ".")
                     : sim::Simulate(scenario, seed, FLAGS_out, FLAGS_overwrite);
  LOG(INFO) << "wrote " << FLAGS_out << ": " << s.frames << " frames (" << s.blurred_frames
            << " motion-blurred, up to " << s.max_subframes << " sub-frames, image motion up to "
            << s.max_image_motion_px << " px), " << s.inertial_samples << " imu0, "
            << s.orientation_samples << " orient0, " << s.ground_truth_samples
            << " ground-truth samples; " << s.render_seconds << " s rendering, " << s.total_seconds
            << " s in all";
  if (scenario.faults.dropouts.Any()) {
    LOG(INFO) << "dropped " << s.frames_dropped_in_gaps << " frames in gaps and " << s.frames_dropped_at_random
              << " at random, " << s.inertial_samples_dropped << " imu0 and " << s.orientation_samples_dropped
              << " orient0 samples";
  }
  if (s.occluder_samples > 0) LOG(INFO) << "wrote " << s.occluder_samples << " occluder ground-truth rows";
  return mimic::tools::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto status = mimic::tools::ParseFlags(
          "mimic_simulate --scenario configs/scenarios/NAME.yaml --out DIR [--seed N]\n"
          "       mimic_simulate --random SEED --out DIR [--scenario FILE_WITH_RANDOM_SECTION]",
          &argc, &argv)) {
    return *status;
  }
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  return mimic::tools::RunWithExitStatus("mimic_simulate", Run);
}
