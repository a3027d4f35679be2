#include "tools/teleop/sensor_input.h"

#include <algorithm>

#include "robot/clock.h"

namespace mimic::tools::teleop {

std::unique_ptr<SensorInput> SensorInput::Open(const TeleopConfig& config,
                                               const std::atomic<bool>* stop) {
  std::unique_ptr<SensorInput> input(new SensorInput());
  if (config.flags.live()) {
    input->OpenLive(config, stop);
  } else {
    input->OpenDataset(config, stop);
  }
  return input;
}

std::vector<LiveSourceStats> SensorInput::LiveStats() const {
  return live_ ? live_->Stats() : std::vector<LiveSourceStats>{};
}

void SensorInput::Stop() {
  if (live_) live_->Stop();
}

bool SensorInput::PlanSend(const core::CameraFrame& frame, core::Timestamp_ns arrival_ns,
                           core::Timestamp_ns actuation_ns, SendPlan* plan) const {
  plan->ahead.clear();
  if (recorded_) {
    const SendRecord* send = recorded_->SendOf(frame.t_ns);
    if (send == nullptr) return false;
    plan->horizon_ns = send->horizon_ns;
    plan->ahead = recorded_->Ahead(send->ahead_samples);
    return true;
  }
  const core::Timestamp_ns now_ns = robot::SteadyNow_ns();
  core::Timestamp_ns sensor_now_ns = frame.t_ns;  // as fast as possible: no real time
  if (paced_) {
    sensor_now_ns = paced_->SensorNow(now_ns);
  } else if (live_) {
    // Arrival stamps are the steady clock less the latency; sender stamps are the sender's
    // clock, whose offset is not known: the frame counts as exposed when it arrived.
    sensor_now_ns = live_sender_stamps_ ? frame.t_ns + (now_ns - arrival_ns) : now_ns;
  }
  plan->horizon_ns = std::max<core::Timestamp_ns>(0, sensor_now_ns - frame.t_ns) + actuation_ns;
  const core::Timestamp_ns to_ns = frame.t_ns + plan->horizon_ns;
  if (paced_) paced_->ReceivedAhead(frame.t_ns, to_ns, &plan->ahead);
  if (live_) live_->ReceivedAhead(frame.t_ns, to_ns, &plan->ahead);
  return true;
}

}  // namespace mimic::tools::teleop
