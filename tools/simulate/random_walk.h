#pragma once
// The walk of a random scenario (random_scenario.h): the user stands still facing the screen
// (the start the filter bootstraps from: the interface at W's origin, I = W), then acts as a
// person teaching a path would until the drawn duration: head turns in place, walks to free
// spots, excursions turned away from the screen and back, walks onto floor markers where they
// stand still. Every move is point-to-point (each waypoint a stop), so the body axis goes
// straight between waypoints and the walk is checked against walls and boxes exactly.

#include <cstdint>

#include "tools/simulate/marker_options.h"
#include "tools/simulate/motion_options.h"
#include "tools/simulate/random_options.h"
#include "tools/simulate/scene_options.h"

namespace mimic::tools::simulate {

struct RandomWalk {
  double duration_s = 0.0;
  MotionOptions motion;  // the default gait and shoulder mount, the drawn waypoints
  MarkerOptions markers;  // a floor marker under the interface at each event
};

// Draws the walk through `scene` from `rng_seed`; `camera_rate_hz` numbers the marker events'
// frames.
RandomWalk DrawWalk(const RandomWalkRanges& ranges, const SceneOptions& scene, double camera_rate_hz,
                    std::uint64_t rng_seed);

}  // namespace mimic::tools::simulate
