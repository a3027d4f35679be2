#pragma once
// What the teleoperation pipeline reads: a replayed dataset (as fast as possible, or paced in
// real time with --realtime; tools/teleop/replay_input.cpp) or the live sources (a camera and an
// inertial line stream, docs/live-sources.md; tools/teleop/live_input.cpp), behind one
// core::SensorSource. Opening checks everything that can fail on bad input (the dataset, a
// missing orient0 with no inertial data, a camera or --imu that does not open, a --camera_yaml
// that does not load) before the run, naming the flag or file.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/camera_calibration.h"
#include "core/sensor_calibration.h"
#include "core/sensor_stream.h"
#include "tools/teleop/live_source.h"
#include "tools/teleop/paced_source.h"
#include "tools/teleop/recorded_source.h"
#include "tools/teleop/send_plan.h"
#include "tools/teleop/teleop_config.h"

namespace mimic::tools::teleop {

class SensorInput {
 public:
  // Opens the dataset (--dataset) or the live sources (--camera [--imu]) that `config` names;
  // `stop` (may be null) ends a paced or live wait. Throws core::Error naming the flag or file.
  static std::unique_ptr<SensorInput> Open(const TeleopConfig& config, const std::atomic<bool>* stop);

  // The samples, in time order.
  core::SensorSource* source() { return source_; }
  const core::CameraCalibration& camera() const { return camera_; }
  bool live() const { return live_ != nullptr; }
  std::int64_t expected_frames() const { return expected_frames_; }  // 0: unknown (live)
  const std::string& orientation_source() const { return orientation_source_; }  // orient0, ahrs, live, none
  const std::string& description() const { return description_; }  // the dataset, or the live sources
  int udp_port() const { return udp_port_; }  // live UDP: the port bound
  // --realtime: the largest delay of a release behind its due time [ns] (0 otherwise).
  core::Timestamp_ns max_lateness_ns() const { return paced_ ? paced_->max_lateness_ns() : 0; }
  const PacedSource* paced() const { return paced_.get(); }
  // The live sources' counts (received, delivered, dropped, late, malformed); empty for a
  // dataset.
  std::vector<LiveSourceStats> LiveStats() const;
  // Stops the live sources' threads (nothing for a dataset). Idempotent.
  void Stop();

  // The command prediction for `frame`, just estimated, which came out of source() at
  // `arrival_ns` (steady clock): the send moment is now, on the sensors' clock, plus
  // `actuation_ns`. Live with arrival stamps the sensors' clock is the steady clock; paced
  // (--realtime) it is the dataset's clock as paced; live with sender stamps the frame's
  // latency before its arrival is not known and counts as 0; a replay as fast as possible has
  // no real time (only actuation_ns, no samples ahead); a recording replayed with
  // --replay_timing recorded repeats the recorded run's plan. False when there is none (a
  // recorded frame without one).
  bool PlanSend(const core::CameraFrame& frame, core::Timestamp_ns arrival_ns, core::Timestamp_ns actuation_ns,
                SendPlan* plan) const;

  // The sensors' calibrations as the input knows them, for a recording (--record): the
  // dataset's; live, the inertial unit's is unknown (zeros) and the orientation sensor's
  // default.
  const core::InertialCalibration& inertial_calibration() const { return inertial_calibration_; }
  const std::optional<core::OrientationCalibration>& orientation_calibration() const {
    return orientation_calibration_;
  }
  // --replay_timing recorded: samples missing from the recorded order (0 otherwise).
  std::int64_t recorded_sequence_gaps() const { return recorded_ ? recorded_->sequence_gaps() : 0; }

 private:
  SensorInput() = default;
  void OpenDataset(const TeleopConfig& config, const std::atomic<bool>* stop);
  void OpenLive(const TeleopConfig& config, const std::atomic<bool>* stop);

  core::CameraCalibration camera_;
  std::optional<core::SensorStream> stream_;  // --dataset
  std::unique_ptr<PacedSource> paced_;        // --dataset --realtime
  std::unique_ptr<RecordedSource> recorded_;  // --dataset --replay_timing recorded
  std::unique_ptr<LiveSensorSource> live_;    // --camera [--imu]
  std::unique_ptr<core::SensorSource> live_loop_;  // the live source, waiting in slices
  core::SensorSource* source_ = nullptr;
  std::int64_t expected_frames_ = 0;
  std::string orientation_source_;
  std::string description_;
  int udp_port_ = 0;
  bool live_sender_stamps_ = false;
  core::InertialCalibration inertial_calibration_;
  std::optional<core::OrientationCalibration> orientation_calibration_;
};

}  // namespace mimic::tools::teleop
