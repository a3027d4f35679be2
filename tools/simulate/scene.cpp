#include "tools/simulate/scene.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/simulate/random.h"

namespace mimic::tools::simulate {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kX = 0, kY = 1, kZ = 2;
constexpr int kAxes = 3;
constexpr double kHalf = 0.5;

// A ray must advance at least this far to count as a hit (rays start in free space, so this
// only rejects a hit at the origin itself).
constexpr double kMinHitT = 1e-9;

// Fraction of a linear ramp of width `softness` that lies on the inside, for a point at signed
// distance `inside_distance` (> 0 inside) from an edge.
float RampCover(double inside_distance, double softness) {
  if (softness <= 0.0) return inside_distance >= 0.0 ? 1.0f : 0.0f;
  return static_cast<float>(std::clamp(inside_distance / softness + kHalf, 0.0, 1.0));
}

}  // namespace

int FaceAxisU(int axis) { return axis == kX ? kZ : kX; }
int FaceAxisV(int axis) { return axis == kY ? kZ : kY; }

float SurfaceShade(const LightingOptions& lighting, const Eigen::Vector3d& normal_W) {
  return static_cast<float>(lighting.ambient +
                            lighting.diffuse * std::max(0.0, normal_W.dot(lighting.direction_W)));
}

Scene::Scene(const SceneOptions& options, std::uint64_t seed) : options_(options) {
  const RoomOptions& room = options_.room;
  const Eigen::Vector3d size = room.max_W_m - room.min_W_m;
  const char* const kRoomFaceNames[kAxes][2] = {{"room.wall_right", "room.wall_left"},
                                                 {"room.floor", "room.ceiling"},
                                                 {"room.wall_back", "room.wall_front"}};
  for (int axis = 0; axis < kAxes; ++axis) {
    for (const bool max_side : {false, true}) {
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      normal[axis] = max_side ? -1.0 : 1.0;  // into the room
      const int u = FaceAxisU(axis), v = FaceAxisV(axis);
      AddFace(kRoomFaceNames[axis][max_side ? 1 : 0], normal, u, v, room.min_W_m[u],
              room.min_W_m[v], size[u], size[v], /*textured=*/true, 0.0f, seed);
    }
  }

  // The screen: its own surface id, geometrically part of the front wall (normal -z).
  const ScreenOptions& screen = options_.screen;
  Surface screen_surface;
  screen_surface.name = "screen";
  screen_surface.normal_W = -Eigen::Vector3d::UnitZ();
  screen_surface.shade = SurfaceShade(options_.lighting, screen_surface.normal_W);
  surfaces_.push_back(std::move(screen_surface));
  screen_half_w_m_ = kHalf * screen.width_m;
  screen_half_h_m_ = kHalf * screen.height_m;
  screen_outer_half_w_m_ = screen_half_w_m_ + screen.bezel_m;
  screen_outer_half_h_m_ = screen_half_h_m_ + screen.bezel_m;

  for (const BoxOptions& b : options_.boxes) {
    Box box;
    box.center_W = kHalf * (b.min_W_m + b.max_W_m);
    box.half_m = kHalf * (b.max_W_m - b.min_W_m);
    box.rotated = b.yaw_rad != 0.0;
    // L is W turned by the yaw about the vertical: R_WL = R_y(yaw).
    box.R_LW = Eigen::AngleAxisd(b.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
    box.first_surface = num_surfaces();
    const char* const kSideNames[2] = {"-", "+"};
    const char* const kAxisNames[kAxes] = {"x", "y", "z"};
    for (int axis = 0; axis < kAxes; ++axis) {
      for (const bool max_side : {false, true}) {
        Eigen::Vector3d normal_L = Eigen::Vector3d::Zero();
        normal_L[axis] = max_side ? 1.0 : -1.0;  // out of the box
        const int u = FaceAxisU(axis), v = FaceAxisV(axis);
        AddFace(b.name + "." + kSideNames[max_side ? 1 : 0] + kAxisNames[axis],
                box.R_LW.transpose() * normal_L, u, v, -box.half_m[u], -box.half_m[v],
                2.0 * box.half_m[u], 2.0 * box.half_m[v], b.textured, static_cast<float>(b.grey),
                seed);
      }
    }
    boxes_.push_back(box);
  }
  CHECK_EQ(surfaces_.size(), static_cast<size_t>(kScreenSurface + 1 + kFacesPerBox * boxes_.size()));
}

void Scene::AddFace(const std::string& name, const Eigen::Vector3d& normal_W, int axis_u,
                    int axis_v, double origin_u_m, double origin_v_m, double size_u_m,
                    double size_v_m, bool textured, float grey, std::uint64_t seed) {
  Surface s;
  s.name = name;
  s.normal_W = normal_W;
  s.axis_u = axis_u;
  s.axis_v = axis_v;
  s.origin_u_m = origin_u_m;
  s.origin_v_m = origin_v_m;
  s.shade = SurfaceShade(options_.lighting, normal_W);
  if (textured) {
    Rng rng(StreamSeed(seed, RandomStream::kTexture, surfaces_.size()));
    s.texture = GenerateTexture(size_u_m, size_v_m, options_.texture, &rng);
  } else {
    s.texture = Texture::Plain(options_.texture.texel_m, grey);
  }
  surfaces_.push_back(std::move(s));
}

int Scene::SurfaceId(const std::string& name) const {
  for (int i = 0; i < num_surfaces(); ++i) {
    if (surfaces_[i].name == name) return i;
  }
  return -1;
}

std::vector<Eigen::Vector3d> Scene::ScreenCorners_W() const {
  const Eigen::Vector3d& c = options_.screen.center_W_m;
  const double w = screen_half_w_m_, h = screen_half_h_m_;
  return {c + Eigen::Vector3d(w, h, 0.0), c + Eigen::Vector3d(-w, h, 0.0),
          c + Eigen::Vector3d(-w, -h, 0.0), c + Eigen::Vector3d(w, -h, 0.0)};
}

bool Scene::InsideRoom(const Eigen::Vector3d& p_W) const {
  return (p_W.array() > options_.room.min_W_m.array()).all() &&
         (p_W.array() < options_.room.max_W_m.array()).all();
}

bool Scene::OnScreen(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d& c = options_.screen.center_W_m;
  return std::abs(p_W.x() - c.x()) <= screen_outer_half_w_m_ &&
         std::abs(p_W.y() - c.y()) <= screen_outer_half_h_m_;
}

int Scene::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& inv, double* t_hit) const {
  // The room: the origin is inside, so the ray leaves through the face it meets first.
  const Eigen::Vector3d& room_min = options_.room.min_W_m;
  const Eigen::Vector3d& room_max = options_.room.max_W_m;
  double best_t = kInfinity;
  int best = -1;
  for (int axis = 0; axis < kAxes; ++axis) {
    if (d[axis] == 0.0) continue;
    const bool max_side = d[axis] > 0.0;
    const double t = ((max_side ? room_max[axis] : room_min[axis]) - o[axis]) * inv[axis];
    if (t < best_t) {
      best_t = t;
      best = FaceIndex(axis, max_side);
    }
  }
  // Boxes: the slab method; the entry face is the axis of the largest near distance.
  for (const Box& box : boxes_) {
    Eigen::Vector3d o_L = o - box.center_W;
    Eigen::Vector3d inv_L = inv;
    Eigen::Vector3d d_L = d;
    if (box.rotated) {
      o_L = box.R_LW * o_L;
      d_L = box.R_LW * d;
      inv_L = d_L.cwiseInverse();
    }
    double t_near = -kInfinity, t_far = kInfinity;
    int near_axis = 0;
    for (int axis = 0; axis < kAxes; ++axis) {
      const double t1 = (-box.half_m[axis] - o_L[axis]) * inv_L[axis];
      const double t2 = (box.half_m[axis] - o_L[axis]) * inv_L[axis];
      const double lo = std::min(t1, t2), hi = std::max(t1, t2);
      if (lo > t_near) {
        t_near = lo;
        near_axis = axis;
      }
      t_far = std::min(t_far, hi);
    }
    if (t_near <= t_far && t_near > kMinHitT && t_near < best_t) {
      best_t = t_near;
      // Entering along +axis crosses the box's min face.
      best = box.first_surface + FaceIndex(near_axis, d_L[near_axis] < 0.0);
    }
  }
  *t_hit = best_t;
  return best;
}

float Scene::ScreenAlbedo(const Eigen::Vector3d& p_W, float wall_albedo) const {
  const ScreenOptions& screen = options_.screen;
  const double dx = std::abs(p_W.x() - screen.center_W_m.x());
  const double dy = std::abs(p_W.y() - screen.center_W_m.y());
  const double soft = screen.edge_softness_m;
  // Coverage of the dark screen and of the whole (screen + bezel), each the product of the
  // ramps of its vertical and horizontal edges.
  const float inner = RampCover(screen_half_w_m_ - dx, soft) * RampCover(screen_half_h_m_ - dy, soft);
  const float outer = RampCover(screen_outer_half_w_m_ - dx, soft) *
                      RampCover(screen_outer_half_h_m_ - dy, soft);
  const float bezel = static_cast<float>(screen.bezel_grey);
  const float face = bezel + inner * (static_cast<float>(screen.screen_grey) - bezel);
  return wall_albedo + outer * (face - wall_albedo);
}

float Scene::Albedo(int surface_id, const Eigen::Vector3d& p_W) const {
  Eigen::Vector3d p_L = p_W;
  if (surface_id > kScreenSurface) {
    const Box& box = boxes_[(surface_id - kScreenSurface - 1) / kFacesPerBox];
    p_L = p_W - box.center_W;
    if (box.rotated) p_L = box.R_LW * p_L;
  }
  return AlbedoLocal(surface_id, static_cast<float>(p_L.x()), static_cast<float>(p_L.y()),
                     static_cast<float>(p_L.z()));
}

float Scene::AlbedoLocal(int surface_id, float x_L, float y_L, float z_L) const {
  const Surface& s = surfaces_[surface_id];
  const float p_L[kAxes] = {x_L, y_L, z_L};
  const float albedo = s.texture.Sample(p_L[s.axis_u] - static_cast<float>(s.origin_u_m),
                                        p_L[s.axis_v] - static_cast<float>(s.origin_v_m));
  // On the front wall (whose local frame is W) the screen covers the texture; its ramps reach
  // soft/2 beyond its outline, so it is evaluated a little beyond.
  if (surface_id == kFrontWall) {
    const ScreenOptions& screen = options_.screen;
    const double margin = kHalf * screen.edge_softness_m;
    if (std::abs(x_L - screen.center_W_m.x()) < screen_outer_half_w_m_ + margin &&
        std::abs(y_L - screen.center_W_m.y()) < screen_outer_half_h_m_ + margin) {
      return ScreenAlbedo(Eigen::Vector3d(x_L, y_L, z_L), albedo);
    }
  }
  return albedo;
}

std::optional<RayHit> Scene::CastRay(const Eigen::Vector3d& origin_W,
                                     const Eigen::Vector3d& direction_W) const {
  if (!InsideRoom(origin_W) || !direction_W.allFinite() || direction_W.squaredNorm() == 0.0) {
    return std::nullopt;
  }
  RayHit hit;
  hit.surface_id = Intersect(origin_W, direction_W, direction_W.cwiseInverse(), &hit.t);
  if (hit.surface_id < 0) return std::nullopt;
  hit.p_W_m = origin_W + hit.t * direction_W;
  if (hit.surface_id == kFrontWall && OnScreen(hit.p_W_m)) hit.surface_id = kScreenSurface;
  return hit;
}

float Scene::Radiance(const RayHit& hit) const {
  // The screen is shaded as part of the front wall (the same plane and lighting).
  const int geometric = hit.surface_id == kScreenSurface ? kFrontWall : hit.surface_id;
  return surfaces_[hit.surface_id].shade * Albedo(geometric, hit.p_W_m);
}

}  // namespace mimic::tools::simulate
