#pragma once
// The ground truth of the paper's evaluation (Sec. IV.B): floor markers the user stands on at
// given camera frames (Table II), and known objects (the box corner of Fig. 6). Read from the
// scenario's `markers:` section; written to markers.csv and markers.yaml.
//
// A marker event's position is the interface's horizontal position (x^W, z^W) at that frame.
// (The paper measured the user's right toe under the shoulder-worn interface; in simulation
// the scenario places the interface right over the marker, and the loader checks that it does
// to within max_offset_m.)

#include <vector>

#include "core/config.h"
#include "core/markers.h"

namespace mimic::tools::simulate {

struct MarkerEventOptions {
  int frame = 0;  // camera frame index; the event's timestamp is that frame's
  int marker_id = 0;
};

struct MarkerOptions {
  double max_offset_m = 0.02;
  core::MarkerMap map;  // floor markers and known objects
  std::vector<MarkerEventOptions> events;  // strictly increasing frames
};

// Reads and checks the keys (ids unique and non-negative, events naming listed markers, frames
// increasing); the relation to the motion is checked by LoadScenario.
MarkerOptions LoadMarkerOptions(const core::ConfigNode& node);

}  // namespace mimic::tools::simulate
