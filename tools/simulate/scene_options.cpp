#include "tools/simulate/scene_options.h"

#include <cmath>
#include <set>

#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

const Range kGreyRange = Range::Between(0.0, 255.0);
// The screen must lie on the front wall's plane; the scenario writes both numbers, so they
// agree to the printing precision.
constexpr double kOnWallTolerance_m = 1e-9;
constexpr int kMinCheckerCells = 2;
constexpr int kMaxCheckerCells = 32;

// min < max on every axis, else an error on `max_key`.
void RequireOrdered(const ConfigNode& node, const std::string& max_key, const Eigen::Vector3d& min,
                    const Eigen::Vector3d& max) {
  for (int axis = 0; axis < 3; ++axis) {
    if (!(min[axis] < max[axis])) node.Fail(max_key, "must exceed min_m on every axis");
  }
}

RoomOptions LoadRoom(const ConfigNode& node) {
  RoomOptions room;
  room.min_W_m = GetVector3(node, "min_m", room.min_W_m);
  room.max_W_m = GetVector3(node, "max_m", room.max_W_m);
  RequireOrdered(node, "max_m", room.min_W_m, room.max_W_m);
  if (!(room.min_W_m.array() < 0.0).all() || !(room.max_W_m.array() > 0.0).all()) {
    node.Fail("min_m", "the room must contain the origin (the interface's start)");
  }
  return room;
}

TextureOptions LoadTexture(const ConfigNode& node) {
  TextureOptions t;
  t.texel_m = node.GetDouble("texel_m", t.texel_m, Range::Between(1e-3, 0.1));
  t.background_grey_min = node.GetDouble("background_grey_min", t.background_grey_min, kGreyRange);
  t.background_grey_max = node.GetDouble("background_grey_max", t.background_grey_max, kGreyRange);
  if (t.background_grey_max < t.background_grey_min) {
    node.Fail("background_grey_max", "must be at least background_grey_min");
  }
  t.grey_min = node.GetDouble("grey_min", t.grey_min, kGreyRange);
  t.grey_max = node.GetDouble("grey_max", t.grey_max, kGreyRange);
  if (t.grey_max < t.grey_min) node.Fail("grey_max", "must be at least grey_min");
  t.rectangles_per_m2 = node.GetDouble("rectangles_per_m2", t.rectangles_per_m2, Range::AtLeast(0.0));
  t.rectangle_min_m = node.GetDouble("rectangle_min_m", t.rectangle_min_m, Range::Positive());
  t.rectangle_max_m = node.GetDouble("rectangle_max_m", t.rectangle_max_m, Range::Positive());
  if (t.rectangle_max_m < t.rectangle_min_m) node.Fail("rectangle_max_m", "must be at least rectangle_min_m");
  t.discs_per_m2 = node.GetDouble("discs_per_m2", t.discs_per_m2, Range::AtLeast(0.0));
  t.disc_min_radius_m = node.GetDouble("disc_min_radius_m", t.disc_min_radius_m, Range::Positive());
  t.disc_max_radius_m = node.GetDouble("disc_max_radius_m", t.disc_max_radius_m, Range::Positive());
  if (t.disc_max_radius_m < t.disc_min_radius_m) {
    node.Fail("disc_max_radius_m", "must be at least disc_min_radius_m");
  }
  t.checkers_per_m2 = node.GetDouble("checkers_per_m2", t.checkers_per_m2, Range::AtLeast(0.0));
  t.checker_cells = node.GetInt("checker_cells", t.checker_cells,
                                Range::Between(kMinCheckerCells, kMaxCheckerCells));
  t.checker_cell_min_m = node.GetDouble("checker_cell_min_m", t.checker_cell_min_m, Range::Positive());
  t.checker_cell_max_m = node.GetDouble("checker_cell_max_m", t.checker_cell_max_m, Range::Positive());
  if (t.checker_cell_max_m < t.checker_cell_min_m) {
    node.Fail("checker_cell_max_m", "must be at least checker_cell_min_m");
  }
  return t;
}

LightingOptions LoadLighting(const ConfigNode& node) {
  LightingOptions l;
  l.ambient = node.GetDouble("ambient", l.ambient, Range::AtLeast(0.0));
  l.diffuse = node.GetDouble("diffuse", l.diffuse, Range::AtLeast(0.0));
  l.direction_W = GetVector3(node, "direction_W", l.direction_W);
  if (l.direction_W.norm() == 0.0) node.Fail("direction_W", "must not be zero");
  l.direction_W.normalize();
  return l;
}

// The screen must lie on the front wall and fit on it; errors name `key` of `node`.
void CheckScreenOnWall(const ConfigNode& node, const std::string& key, const ScreenOptions& s,
                       const RoomOptions& room) {
  if (std::abs(s.center_W_m.z() - room.max_W_m.z()) > kOnWallTolerance_m) {
    node.Fail(key, "the screen's z must equal the front wall's z (scene.room.max_m[2]): it is on that wall");
  }
  const double half_w = 0.5 * s.width_m + s.bezel_m;
  const double half_h = 0.5 * s.height_m + s.bezel_m;
  if (s.center_W_m.x() - half_w < room.min_W_m.x() || s.center_W_m.x() + half_w > room.max_W_m.x() ||
      s.center_W_m.y() - half_h < room.min_W_m.y() || s.center_W_m.y() + half_h > room.max_W_m.y()) {
    node.Fail(key, "the screen with its bezel does not fit on the front wall");
  }
}

ScreenOptions LoadScreen(const ConfigNode& node, const RoomOptions& room) {
  ScreenOptions s;
  s.center_W_m = GetVector3(node, "center_m", s.center_W_m);
  s.width_m = node.GetDouble("width_m", s.width_m, Range::Positive());
  s.height_m = node.GetDouble("height_m", s.height_m, Range::Positive());
  s.bezel_m = node.GetDouble("bezel_m", s.bezel_m, Range::AtLeast(0.0));
  s.screen_grey = node.GetDouble("screen_grey", s.screen_grey, kGreyRange);
  s.bezel_grey = node.GetDouble("bezel_grey", s.bezel_grey, kGreyRange);
  s.edge_softness_m = node.GetDouble("edge_softness_m", s.edge_softness_m, Range::AtLeast(0.0));
  CheckScreenOnWall(node, "center_m", s, room);
  return s;
}

BoxOptions LoadBox(const ConfigNode& node, const RoomOptions& room) {
  BoxOptions b;
  b.name = node.RequireString("name");
  if (b.name.empty()) node.Fail("name", "must not be empty");
  b.min_W_m = RequireVector3(node, "min_m");
  b.max_W_m = RequireVector3(node, "max_m");
  RequireOrdered(node, "max_m", b.min_W_m, b.max_W_m);
  b.yaw_rad = GetDegreesAsRadians(node, "yaw_deg", 0.0, Range::Between(-360.0, 360.0));
  b.textured = node.GetBool("textured", b.textured);
  b.grey = node.GetDouble("grey", b.grey, kGreyRange);
  // The box's corners after the yaw, which must stay inside the room.
  const Eigen::Vector3d center = 0.5 * (b.min_W_m + b.max_W_m);
  const Eigen::Vector3d half = 0.5 * (b.max_W_m - b.min_W_m);
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const double extent_x = std::abs(c) * half.x() + std::abs(s) * half.z();
  const double extent_z = std::abs(s) * half.x() + std::abs(c) * half.z();
  if (center.x() - extent_x < room.min_W_m.x() || center.x() + extent_x > room.max_W_m.x() ||
      b.min_W_m.y() < room.min_W_m.y() || b.max_W_m.y() > room.max_W_m.y() ||
      center.z() - extent_z < room.min_W_m.z() || center.z() + extent_z > room.max_W_m.z()) {
    node.Fail("min_m", "box '" + b.name + "' does not fit inside the room");
  }
  return b;
}

}  // namespace

SceneOptions LoadSceneOptions(const ConfigNode& node) {
  SceneOptions scene;
  if (node.Has("room")) scene.room = LoadRoom(node.Section("room"));
  if (node.Has("texture")) scene.texture = LoadTexture(node.Section("texture"));
  if (node.Has("lighting")) scene.lighting = LoadLighting(node.Section("lighting"));
  if (node.Has("screen")) {
    scene.screen = LoadScreen(node.Section("screen"), scene.room);
  } else {
    CheckScreenOnWall(node, "screen", scene.screen, scene.room);  // the default screen
  }
  if (node.Has("boxes")) {
    std::set<std::string> names;
    const std::vector<ConfigNode> boxes = node.Sequence("boxes");
    for (const ConfigNode& box_node : boxes) {
      scene.boxes.push_back(LoadBox(box_node, scene.room));
      if (!names.insert(scene.boxes.back().name).second) {
        box_node.Fail("name", "box '" + scene.boxes.back().name + "' appears twice");
      }
    }
  }
  return scene;
}

}  // namespace mimic::tools::simulate
