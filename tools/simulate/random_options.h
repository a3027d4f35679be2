#pragma once
// The ranges a random scene is drawn from (mimic_simulate --random SEED, or a scenario file's
// `random:` section; docs/simulator.md "Random scenes" lists every key). Each range is a
// closed interval [min, max] in the key's unit; every draw is uniform in it (integers
// inclusive). The defaults are the issue's: rooms of 5-12 m, a third to one and a half of the
// paper's texture densities, walks of 20-90 s that start facing the screen.

#include <cstdint>

#include "core/camera_calibration.h"
#include "core/config.h"

namespace mimic::tools::simulate {

struct Interval {
  double min = 0.0;
  double max = 0.0;
  bool Contains(double x) const { return x >= min && x <= max; }
};

// The room around the fixed start and screen (the known features of configs/*.yaml): the
// front wall stays at the screen's z, the start at W's origin facing it.
struct RandomRoomRanges {
  Interval width_m{5.0, 12.0};    // along x
  Interval length_m{5.0, 12.0};   // along z, from the front wall back
  Interval height_m{2.5, 3.5};    // floor to ceiling
  Interval start_height_m{1.35, 1.6};  // the interface's start (and the screen centre) above the floor
  // Where the start lies across the width: the left wall (+x) at this fraction of the width
  // from it, the right wall at the rest.
  Interval left_fraction{0.3, 0.7};
};

// Factors on the paper's texture densities (scene.texture defaults), each drawn on its own.
struct RandomTextureRanges {
  Interval rectangles_scale{1.0 / 3.0, 1.5};
  Interval discs_scale{1.0 / 3.0, 1.5};
  Interval checkers_scale{1.0 / 3.0, 1.5};
};

struct RandomLightingRanges {
  Interval ambient{0.5, 0.9};
  Interval diffuse{0.1, 0.5};
  Interval azimuth_rad{-M_PI, M_PI};           // the light's direction about the vertical (0: +z)
  Interval elevation_rad{20.0 * M_PI / 180.0, 90.0 * M_PI / 180.0};  // above the horizon
};

struct RandomRenderRanges {
  Interval noise_sigma_grey{1.0, 4.0};
  Interval exposure_s{0.005, 0.03};
};

// Per axis, uniform in [-max, max] (the paper_markers scenario's biases are 0.001-0.05).
struct RandomSensorRanges {
  Interval gyro_bias_radps{-0.005, 0.005};
  Interval accel_bias_mps2{-0.1, 0.1};
  Interval yaw_offset_O_rad{-M_PI, M_PI};
};

// Furniture stands against a wall (textured); clutter anywhere on the floor (plain grey,
// turned). Neither may hide the screen from the start or stand on the start; a box that
// finds no free place in `max_place_attempts` draws is left out (so counts are "up to").
struct RandomBoxRanges {
  Interval furniture_count{2, 6};
  Interval furniture_width_m{0.4, 1.6};   // along the wall
  Interval furniture_depth_m{0.3, 0.8};   // away from it
  Interval furniture_height_m{0.4, 2.0};
  Interval clutter_count{0, 8};
  Interval clutter_size_m{0.15, 0.6};     // each horizontal side
  Interval clutter_height_m{0.1, 0.6};
  Interval clutter_yaw_rad{-M_PI / 4.0, M_PI / 4.0};
  Interval grey{60.0, 230.0};             // clutter albedo
  double start_keepout_m = 1.0;           // no box within this of the start's body axis
  double screen_view_margin_m = 0.15;     // boxes stay this far from the start's lines of sight to the screen's corners
  int max_place_attempts = 50;
};

// The walk: stand still facing the screen, then actions until duration_s. Each action is a
// head turn in place (look), a walk to a free spot (walk), an excursion turned away from the
// screen (away) or a walk to a floor marker where the user stands still (marker), chosen by
// weight; away and marker actions up to their counts.
struct RandomWalkRanges {
  Interval duration_s{20.0, 90.0};
  Interval bootstrap_hold_s{2.5, 4.0};   // standing still facing the screen at the start
  Interval head_turn_rad{-M_PI / 2.0, M_PI / 2.0};  // yaw from facing the screen's centre
  Interval pitch_rad{-35.0 * M_PI / 180.0, 15.0 * M_PI / 180.0};
  Interval walk_speed_mps{0.3, 0.7};     // mean speed of a walk (peak about 2.2x)
  Interval turn_rate_radps{40.0 * M_PI / 180.0, 90.0 * M_PI / 180.0};  // mean rate of a turn
  Interval pause_s{0.3, 1.5};            // standing still after each action
  double max_distance_m = 7.0;           // the body never farther than this from its start (horizontal)
  double wall_clearance_m = 0.5;         // the body axis this far from walls and boxes
  Interval away_s{5.0, 20.0};            // turned away from the screen, per excursion
  Interval away_count{0, 2};
  Interval away_spread_rad{-M_PI / 4.0, M_PI / 4.0};  // yaw about facing straight away
  Interval marker_count{0, 3};
  Interval marker_hold_s{1.5, 3.0};      // standing still on the marker (the event mid-way)
  double look_weight = 1.0;
  double walk_weight = 2.0;
  double away_weight = 1.0;
  double marker_weight = 1.0;
  double min_move_s = 0.8;               // shortest action (a small turn still takes this long)
  int max_target_attempts = 100;         // draws of a free walk target before the action is dropped
};

struct RandomOptions {
  // The camera of every random scene (the paper's; a scenario file's `camera:` replaces it).
  core::CameraCalibration camera = PaperCamera();
  RandomRoomRanges room;
  RandomTextureRanges texture;
  RandomLightingRanges lighting;
  RandomRenderRanges render;
  RandomSensorRanges sensors;
  RandomBoxRanges boxes;
  RandomWalkRanges walk;

  // The paper's camera: 320x240 at 30 Hz, fu = fv = 195 px, radial-tangential (-0.1, 0.015).
  static core::CameraCalibration PaperCamera();
};

// Reads and validates the `random:` section (every interval min <= max and inside the key's
// hard limits, which keep any draw a valid scenario); throws core::Error naming file and key.
RandomOptions LoadRandomOptions(const core::ConfigNode& node);

}  // namespace mimic::tools::simulate
