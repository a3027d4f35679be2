#include "tools/teleop/sensor_input.h"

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

}  // namespace mimic::tools::teleop
