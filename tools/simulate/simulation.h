#pragma once
// One scenario rendered into one dataset (docs/design.md "Data on disk"): camera frames, imu0,
// orient0, ground truth, markers.csv and markers.yaml, all from the scenario and the seed.

#include <cstdint>
#include <string>

#include "tools/simulate/scenario.h"

namespace mimic::tools::simulate {

struct SimulationSummary {
  int frames = 0;                // written to the dataset
  int frames_dropped_in_gaps = 0;   // faults.dropouts.camera_gaps
  int frames_dropped_at_random = 0; // faults.dropouts.camera_drop_fraction
  int blurred_frames = 0;        // frames averaged from more than one sub-frame
  int max_subframes = 0;
  double max_image_motion_px = 0.0;
  int inertial_samples = 0;
  int orientation_samples = 0;
  int inertial_samples_dropped = 0;     // faults.dropouts.imu_gaps
  int orientation_samples_dropped = 0;  // faults.dropouts.orientation_gaps
  int ground_truth_samples = 0;
  int occluder_samples = 0;  // rows of mav0/occluder0/data.csv (faults.occluder)
  double render_seconds = 0.0;   // wall time spent rendering and encoding frames
  double total_seconds = 0.0;
};

// Writes the dataset into `out_dir` through a staging folder renamed into place at the end
// (StagedFolder), so a failed run leaves nothing. `replace_dataset` allows replacing an
// existing dataset there. Throws core::Error naming the file on any problem.
SimulationSummary Simulate(const Scenario& scenario, std::uint64_t seed, const std::string& out_dir,
                           bool replace_dataset = false);

// As Simulate, for a drawn scenario (random_scenario.h): writes it as DIR/scenario.yaml
// (seed = `seed`), reads that file back (with every check of LoadScenario) and renders the
// dataset from what the file says, so `mimic_eval --scenario DIR/scenario.yaml` sees exactly
// the dataset's scene. `header` goes into the file's comment lines.
SimulationSummary SimulateWithScenarioFile(Scenario scenario, std::uint64_t seed, const std::string& out_dir,
                                           bool replace_dataset, const std::string& header);

// The name of that file inside the dataset folder.
inline constexpr char kDatasetScenarioFile[] = "scenario.yaml";

// Writes the dataset into `dir` directly (which DatasetWriter creates); Simulate's core.
SimulationSummary WriteSimulatedDataset(const Scenario& scenario, std::uint64_t seed,
                                        const std::string& dir);

}  // namespace mimic::tools::simulate
