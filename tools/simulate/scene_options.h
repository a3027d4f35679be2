#pragma once
// The scene of a scenario (paper Sec. IV.A, Figs. 3-4): a room with procedurally textured
// surfaces, the screen on its front wall, and boxes. Read from the scenario's `scene:` section;
// docs/simulator.md lists every key. Defaults are the paper's environment.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/config.h"

namespace mimic::tools::simulate {

// The room is the inside of an axis-aligned box in W: floor at min.y, ceiling at max.y, the
// front wall (the screen's) at max.z.
struct RoomOptions {
  Eigen::Vector3d min_W_m{-3.5, -1.5, -5.0};
  Eigen::Vector3d max_W_m{3.5, 1.5, 2.0};
};

// Procedural texture painted on every textured surface: a background grey, then random
// axis-aligned rectangles, discs and small checkerboards (all rich in corners), each surface
// from its own random stream of the seed. Grey levels are albedos in [0, 255].
struct TextureOptions {
  double texel_m = 0.01;  // texture resolution; sampled bilinearly
  double background_grey_min = 70.0;
  double background_grey_max = 180.0;
  double grey_min = 15.0;  // grey of each painted shape, uniform in [grey_min, grey_max]
  double grey_max = 240.0;
  double rectangles_per_m2 = 16.0;
  double rectangle_min_m = 0.03;  // side lengths, log-uniform in [min, max]
  double rectangle_max_m = 0.35;
  double discs_per_m2 = 2.0;
  double disc_min_radius_m = 0.015;
  double disc_max_radius_m = 0.08;
  double checkers_per_m2 = 0.4;
  int checker_cells = 4;  // cells per side of a checkerboard
  double checker_cell_min_m = 0.02;
  double checker_cell_max_m = 0.06;
};

// Fixed diffuse lighting: a surface with unit normal n (pointing into the room) and albedo a
// has radiance a * (ambient + diffuse * max(0, n . direction)). Constant per planar surface;
// its only purpose is that adjacent faces of a box differ in brightness.
struct LightingOptions {
  double ambient = 0.75;
  double diffuse = 0.25;
  Eigen::Vector3d direction_W{0.3, 1.0, -0.4};  // toward the light; normalized on loading
};

// The screen: a dark rectangle (the known corners are its four corners) framed by a bright
// bezel, painted on the front wall, facing the user (-z). Edges are drawn with a linear ramp
// of edge_softness_m (an analytic prefilter) so their position survives rendering at sub-pixel
// accuracy.
struct ScreenOptions {
  Eigen::Vector3d center_W_m{0.0, 0.0, 2.0};
  double width_m = 1.22;
  double height_m = 0.91;
  double bezel_m = 0.15;  // width of the bright frame around the dark screen
  double screen_grey = 30.0;
  double bezel_grey = 235.0;
  double edge_softness_m = 0.006;
};

// A box standing in the room: the axis-aligned box [min, max] rotated by yaw about the
// vertical axis through its centre.
struct BoxOptions {
  std::string name;
  Eigen::Vector3d min_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  bool textured = false;  // procedural texture, or a plain albedo `grey`
  double grey = 200.0;
};

struct SceneOptions {
  RoomOptions room;
  TextureOptions texture;
  LightingOptions lighting;
  ScreenOptions screen;
  std::vector<BoxOptions> boxes;
};

// Reads and validates the `scene:` section; throws core::Error naming file and key.
SceneOptions LoadSceneOptions(const core::ConfigNode& node);

}  // namespace mimic::tools::simulate
