// DrawScene: the room, its look and its boxes (random_scenario.h).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "tools/simulate/random.h"
#include "tools/simulate/random_scenario.h"

namespace mimic::tools::simulate {

namespace {

// Sight lines to the screen are tested at points this far apart.
constexpr double kSightStep_m = 0.05;
// Boxes keep this much floor between them (so none touches another's face).
constexpr double kBoxGap_m = 0.05;
// And this much from the walls they do not stand against, and below the ceiling.
constexpr double kWallGap_m = 0.02;



// Half extents along x and z of the box's footprint after its yaw, and its centre.
struct Footprint {
  Eigen::Vector2d center;
  Eigen::Vector2d half_extent;
};
Footprint FootprintOf(const BoxOptions& b) {
  const Eigen::Vector3d c = 0.5 * (b.min_W_m + b.max_W_m);
  const Eigen::Vector3d h = 0.5 * (b.max_W_m - b.min_W_m);
  const double co = std::abs(std::cos(b.yaw_rad)), si = std::abs(std::sin(b.yaw_rad));
  return {{c.x(), c.z()}, {co * h.x() + si * h.z(), si * h.x() + co * h.z()}};
}

bool InsideBoxGrown(const BoxOptions& box, const Eigen::Vector3d& p_W, double margin) {
  const Eigen::Vector3d center = 0.5 * (box.min_W_m + box.max_W_m);
  const Eigen::Vector3d half = 0.5 * (box.max_W_m - box.min_W_m);
  const Eigen::Vector3d p_L =
      Eigen::AngleAxisd(-box.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() * (p_W - center);
  return (p_L.cwiseAbs().array() < (half.array() + margin)).all();
}

// The start's lines of sight to the screen's corners, its bezel's and its centre.
std::vector<Eigen::Vector3d> SightTargets(const ScreenOptions& s) {
  std::vector<Eigen::Vector3d> targets{s.center_W_m};
  for (const double grow : {0.0, s.bezel_m}) {
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        targets.push_back(s.center_W_m + Eigen::Vector3d(sx * (0.5 * s.width_m + grow),
                                                         sy * (0.5 * s.height_m + grow), 0.0));
      }
    }
  }
  return targets;
}

// True when `box` may stand in the scene: inside the room, clear of the other boxes, the
// start and the start's view of the screen.
bool Fits(const BoxOptions& box, const SceneOptions& scene, const RandomBoxRanges& ranges,
          const Eigen::Vector2d& start_xz) {
  const Footprint f = FootprintOf(box);
  const RoomOptions& room = scene.room;
  if (f.center.x() - f.half_extent.x() < room.min_W_m.x() || f.center.x() + f.half_extent.x() > room.max_W_m.x() ||
      f.center.y() - f.half_extent.y() < room.min_W_m.z() || f.center.y() + f.half_extent.y() > room.max_W_m.z() ||
      box.max_W_m.y() > room.max_W_m.y() - kWallGap_m) {
    return false;
  }
  for (const BoxOptions& other : scene.boxes) {
    const Footprint g = FootprintOf(other);
    if (((f.center - g.center).cwiseAbs().array() < (f.half_extent + g.half_extent).array() + kBoxGap_m).all()) {
      return false;
    }
  }
  const Eigen::Vector2d d = ((start_xz - f.center).cwiseAbs() - f.half_extent).cwiseMax(0.0);
  if (d.norm() < ranges.start_keepout_m) return false;
  for (const Eigen::Vector3d& target : SightTargets(scene.screen)) {
    const int steps = static_cast<int>(std::ceil(target.norm() / kSightStep_m));
    for (int i = 0; i <= steps; ++i) {
      if (InsideBoxGrown(box, target * (static_cast<double>(i) / steps), ranges.screen_view_margin_m)) return false;
    }
  }
  return true;
}

RoomOptions DrawRoom(const RandomRoomRanges& r, const ScreenOptions& screen, Rng& rng) {
  const double width = DrawIn(rng, r.width_m);
  const double length = DrawIn(rng, r.length_m);
  const double height = DrawIn(rng, r.height_m);
  const double start_height = DrawIn(rng, r.start_height_m);
  const double left = DrawIn(rng, r.left_fraction) * width;
  RoomOptions room;
  room.min_W_m = Eigen::Vector3d(left - width, -start_height, screen.center_W_m.z() - length);
  room.max_W_m = Eigen::Vector3d(left, height - start_height, screen.center_W_m.z());
  return room;
}

// A piece of furniture against one of the four walls, facing into the room.
BoxOptions DrawFurniture(const RandomBoxRanges& r, const RoomOptions& room, Rng& rng) {
  const double width = DrawIn(rng, r.furniture_width_m);
  const double depth = DrawIn(rng, r.furniture_depth_m);
  const double height = std::min(DrawIn(rng, r.furniture_height_m), room.max_W_m.y() - room.min_W_m.y() - 2.0 * kWallGap_m);
  const int wall = static_cast<int>(rng.UniformInt(0, 3));  // +x, -x, +z, -z
  const bool along_x = wall >= 2;  // the wall runs along x
  const double size_x = along_x ? width : depth;
  const double size_z = along_x ? depth : width;
  Eigen::Vector2d lo;
  if (along_x) {
    lo.x() = rng.Uniform(room.min_W_m.x() + kWallGap_m, room.max_W_m.x() - kWallGap_m - size_x);
    lo.y() = wall == 2 ? room.max_W_m.z() - kWallGap_m - size_z : room.min_W_m.z() + kWallGap_m;
  } else {
    lo.x() = wall == 0 ? room.max_W_m.x() - kWallGap_m - size_x : room.min_W_m.x() + kWallGap_m;
    lo.y() = rng.Uniform(room.min_W_m.z() + kWallGap_m, room.max_W_m.z() - kWallGap_m - size_z);
  }
  BoxOptions b;
  b.min_W_m = Eigen::Vector3d(lo.x(), room.min_W_m.y(), lo.y());
  b.max_W_m = Eigen::Vector3d(lo.x() + size_x, room.min_W_m.y() + height, lo.y() + size_z);
  b.textured = true;
  return b;
}

// A small box anywhere on the floor, turned.
BoxOptions DrawClutter(const RandomBoxRanges& r, const RoomOptions& room, Rng& rng) {
  const double sx = DrawIn(rng, r.clutter_size_m);
  const double sz = DrawIn(rng, r.clutter_size_m);
  const double height = std::min(DrawIn(rng, r.clutter_height_m), room.max_W_m.y() - room.min_W_m.y() - 2.0 * kWallGap_m);
  const double x = rng.Uniform(room.min_W_m.x(), room.max_W_m.x());
  const double z = rng.Uniform(room.min_W_m.z(), room.max_W_m.z());
  BoxOptions b;
  b.min_W_m = Eigen::Vector3d(x - 0.5 * sx, room.min_W_m.y(), z - 0.5 * sz);
  b.max_W_m = Eigen::Vector3d(x + 0.5 * sx, room.min_W_m.y() + height, z + 0.5 * sz);
  b.yaw_rad = DrawIn(rng, r.clutter_yaw_rad);
  b.textured = false;
  b.grey = DrawIn(rng, r.grey);
  return b;
}

}  // namespace

SceneOptions DrawScene(const RandomOptions& options, std::uint64_t seed) {
  SceneOptions scene;  // the default screen: the known features of configs/*.yaml
  Rng room_rng(PartSeed(seed, RandomScenarioPart::kRoom));
  scene.room = DrawRoom(options.room, scene.screen, room_rng);

  Rng look_rng(PartSeed(seed, RandomScenarioPart::kLook));
  const TextureOptions paper_texture;
  scene.texture.rectangles_per_m2 = paper_texture.rectangles_per_m2 * DrawIn(look_rng, options.texture.rectangles_scale);
  scene.texture.discs_per_m2 = paper_texture.discs_per_m2 * DrawIn(look_rng, options.texture.discs_scale);
  scene.texture.checkers_per_m2 = paper_texture.checkers_per_m2 * DrawIn(look_rng, options.texture.checkers_scale);
  scene.lighting.ambient = DrawIn(look_rng, options.lighting.ambient);
  scene.lighting.diffuse = DrawIn(look_rng, options.lighting.diffuse);
  const double azimuth = DrawIn(look_rng, options.lighting.azimuth_rad);
  const double elevation = DrawIn(look_rng, options.lighting.elevation_rad);
  scene.lighting.direction_W = Eigen::Vector3d(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                                               std::cos(elevation) * std::cos(azimuth));

  // The start's body axis (the interface at W's origin, worn at the default shoulder offset).
  const MotionOptions motion;
  const Eigen::Vector2d start_xz(-motion.p_BI_m.x(), -motion.p_BI_m.z());
  Rng box_rng(PartSeed(seed, RandomScenarioPart::kBoxes));
  const RandomBoxRanges& r = options.boxes;
  const int furniture = DrawCount(box_rng, r.furniture_count);
  const int clutter = DrawCount(box_rng, r.clutter_count);
  for (int i = 0; i < furniture + clutter; ++i) {
    const bool is_furniture = i < furniture;
    for (int attempt = 0; attempt < r.max_place_attempts; ++attempt) {
      BoxOptions b = is_furniture ? DrawFurniture(r, scene.room, box_rng) : DrawClutter(r, scene.room, box_rng);
      if (!Fits(b, scene, r, start_xz)) continue;
      b.name = is_furniture ? "furniture_" + std::to_string(i + 1) : "clutter_" + std::to_string(i - furniture + 1);
      scene.boxes.push_back(b);
      break;
    }
  }
  return scene;
}

}  // namespace mimic::tools::simulate
