#pragma once
// The checks of the `faults:` section that need the whole scenario (LoadScenario runs them
// after every section is read): each timed fault lies inside the run, no camera gap swallows a
// marker event's frame, and the occluder walks inside the room, clear of the walls, the boxes
// and the user.

#include "core/config.h"
#include "tools/simulate/motion.h"

namespace mimic::tools::simulate {

struct Scenario;

// Throws core::Error naming the file and the key. The occluder is checked at `check_rate_hz`
// while it is in the room, with the interface and the walls `clearance_m` away at least.
void CheckFaultsInRun(const core::ConfigNode& root, const Scenario& scenario, const MotionModel& motion,
                      double check_rate_hz, double clearance_m);

}  // namespace mimic::tools::simulate
