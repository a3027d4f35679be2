#pragma once
// summary.json of a teleoperation run (docs/run-folder.md): what was run, on what, and how it
// ended, from the pipeline's parts once the loop is over. Building it is bookkeeping only; the
// parts hand over their counts, nothing here reaches back into them.

#include <optional>
#include <string>
#include <vector>

#include "backend/smoother/background_smoother.h"
#include "tools/common/run_folder.h"
#include "tools/teleop/live_source.h"
#include "tools/teleop/operator_view.h"
#include "tools/teleop/session_recorder.h"
#include "tools/teleop/smoother_tap.h"
#include "tools/teleop/teleop_config.h"
#include "tools/teleop/teleop_loop.h"

namespace mimic::tools::teleop {

// What the summary is made of, besides the config and the loop's outcome.
struct SummaryInputs {
  std::string orientation_source;  // orient0, ahrs, live, none
  std::string live_description;    // the live sources (empty for a dataset)
  bool start_pose_from_pnp = false;
  std::optional<double> realtime_max_lateness_ms;  // --realtime
  // --realtime: the steady clock minus the dataset's clock as paced [ns], so that a robot's
  // steady-clock log (mimic_robot_sim --state_csv) can be compared with the dataset's truth.
  std::optional<double> realtime_steady_minus_sensor_ns;
  // --smoother: the smoother's and its feed's counts.
  std::optional<backend::smoother::BackgroundSmootherStats> smoother;
  SmootherTapStats smoother_feed;
  std::vector<LiveSourceStats> live;  // the live sources' counts
  // The operator view: its sink (none, window, headless), error and counts.
  std::string view_sink = "none";
  std::string view_error;
  std::optional<OperatorViewStats> view;
  // --record: the recorder's counts, or why the recording failed.
  std::optional<RecorderStats> recorder;
  std::string recorder_error;
  std::int64_t recorded_sequence_gaps = 0;  // --replay_timing recorded
};

// Fills run->summary; run->map, run->consistency and run->smoother_updates must be in place.
void BuildRunSummary(const TeleopConfig& config, const TeleopOutcome& outcome,
                     const SummaryInputs& inputs, RunFolder* run);

// The final log line: frames, time per frame, commands by kind, frame -> command latency.
std::string OutcomeLine(const TeleopOutcome& outcome, const RunFolder& run);

}  // namespace mimic::tools::teleop
