#pragma once
// The command prediction's plan for one frame (docs/teleop.md, "Command at send time"): how
// far ahead of the frame's stamp the command acts, and the orientation/inertial samples
// received after the frame (stamped from the frame to the horizon), in the order the estimator
// will get them. The input makes it (SensorInput::PlanSend), the loop predicts with it.

#include <functional>
#include <vector>

#include "core/samples.h"
#include "core/time.h"

namespace mimic::tools::teleop {

struct SendPlan {
  core::Timestamp_ns horizon_ns = 0;
  std::vector<core::SensorSample> ahead;
};

// Fills the plan for `frame`, just estimated, which came out of the source at `arrival_ns`
// (steady clock), with `actuation_ns` added to the send moment; false when there is none.
using SendPlanner = std::function<bool(const core::CameraFrame& frame, core::Timestamp_ns arrival_ns,
                                       core::Timestamp_ns actuation_ns, SendPlan* plan)>;

}  // namespace mimic::tools::teleop
