#pragma once
// mimic_teleop's teleoperation pipeline (docs/teleop.md, "The pipeline"): one type that owns
// its parts and is assembled in one place from one resolved configuration (teleop_config.h):
//
//   SensorInput ──samples──> Estimator ──FrameResult──> RobotCommander ──commands──> RobotLink
//   (dataset,                (the EKF)       │           (policy, commands.csv)     (TCP robot
//    paced, live)                            │                                       or record)
//                                            ├──samples, results──> SmootherTap ──keyframes──>
//                                            │                      BackgroundSmoother (thread)
//                                            │                      <──verdict (lock-free)──┘
//                                            ├──frame──> ViewTap ──> AsyncOperatorView (thread)
//                                            ├──frame──> WebTap ──> WebFeed (thread) ──> WebServer
//                                            │   (threads; its stop ──> RobotCommander)
//                                            └──frame──> RunFolder (trajectory, map, tracks, ...)
//   (--record: every sample, as it leaves SensorInput, also to SessionRecorder (thread))
//
// Construction opens everything that can fail on bad input (the input, the robot link, the
// operator page's address, the view, which creates files), before anything runs, so that a bad flag leaves nothing behind.
// Run() runs the per-frame loop (teleop_loop.h) until the input ends or the stop flag is set,
// stops the robot, and returns the run folder (written by the caller: run_output.h).

#include <atomic>
#include <memory>

#include "backend/estimator.h"
#include "core/camera.h"
#include "robot/robot_commander.h"
#include "robot/robot_link.h"
#include "tools/common/run_folder.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/sensor_input.h"
#include "tools/teleop/session_recorder.h"
#include "tools/teleop/smoother_tap.h"
#include "tools/teleop/teleop_config.h"
#include "tools/teleop/teleop_loop.h"
#include "tools/teleop/view_tap.h"
#include "tools/teleop/web_tap.h"

namespace mimic::tools::teleop {

class TeleopPipeline {
 public:
  // Assembles the parts `config` names. `stop` (may be null) ends the run when set. Throws
  // core::Error naming the file or flag on bad input.
  TeleopPipeline(TeleopConfig config, const std::atomic<bool>* stop);
  ~TeleopPipeline();
  TeleopPipeline(const TeleopPipeline&) = delete;
  TeleopPipeline& operator=(const TeleopPipeline&) = delete;

  // Runs the whole input; `observer` (may be empty) sees every camera frame, after the
  // operator's view. The robot is stopped at the end either way. Call once.
  RunFolder Run(const FrameObserver& observer, TeleopOutcome* outcome);

  const TeleopConfig& config() const { return config_; }

 private:
  void OpenRobot();
  void OpenRecorder();
  RunFolder Finish(const TeleopOutcome& outcome, RunFolder run);

  const TeleopConfig config_;
  const std::atomic<bool>* stop_;
  std::unique_ptr<SensorInput> input_;
  std::unique_ptr<core::CameraModel> camera_;
  std::unique_ptr<robot::RobotLink> link_;
  std::unique_ptr<robot::RobotCommander> commander_;
  std::unique_ptr<backend::Estimator> estimator_;
  std::unique_ptr<ViewTap> view_;
  std::unique_ptr<WebTap> web_;  // after the commander: the page's stop goes to it
  std::unique_ptr<SmootherTap> smoother_;
  std::unique_ptr<SessionRecorder> recorder_;       // --record
  std::unique_ptr<RecordingSource> recording_source_;
};

// ResolveTeleopConfig(options), then a TeleopPipeline's Run: the whole of mimic_teleop but the
// command line and the writing of the run folder. Throws core::Error as both do.
RunFolder RunTeleop(const TeleopOptions& options, const std::atomic<bool>* stop,
                    const FrameObserver& observer, TeleopOutcome* outcome);

}  // namespace mimic::tools::teleop
