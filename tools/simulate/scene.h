#pragma once
// The simulated environment as analytic geometry: the inside of the room (six textured
// faces), the screen painted on the front wall, and boxes (six textured faces each, possibly
// turned about the vertical). Answers "which surface does this ray hit first, where, and how
// bright is it there" — the renderer's inner loop and the map ground truth of later tools.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/simulate/scene_options.h"
#include "tools/simulate/texture.h"

namespace mimic::tools::simulate {

// The first surface a ray meets.
struct RayHit {
  double t = 0.0;          // along the ray: p_W = origin + t * direction (direction not unit)
  int surface_id = -1;     // Scene::surface_name(surface_id)
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
};

// The two axes spanning a face perpendicular to `axis` (0 x, 1 y, 2 z): its texture coordinates
// are (p[FaceAxisU(axis)], p[FaceAxisV(axis)]) from the face's corner, for the room's, the boxes'
// and the occluder's faces alike.
int FaceAxisU(int axis);
int FaceAxisV(int axis);

// The fixed diffuse lighting factor of a planar surface with unit normal n (into free space):
// ambient + diffuse * max(0, n . direction).
float SurfaceShade(const LightingOptions& lighting, const Eigen::Vector3d& normal_W);

class Scene {
 public:
  // Builds the geometry and paints every textured surface from its own random stream of
  // `seed` (RandomStream::kTexture, index = surface id), so the same options and seed give the
  // same scene.
  Scene(const SceneOptions& options, std::uint64_t seed);

  // The first surface hit by the ray origin + t * direction, t > 0. nullopt when the origin is
  // not strictly inside the room (the room's faces enclose every other ray) or the direction
  // is zero or not finite.
  std::optional<RayHit> CastRay(const Eigen::Vector3d& origin_W,
                                const Eigen::Vector3d& direction_W) const;

  // Radiance (grey level, albedo times lighting) at a hit.
  float Radiance(const RayHit& hit) const;

  // The renderer's inner loop: radiance along n rays from origin_W with directions
  // R_WI * (x_I[i], y_I[i], z_I[i]) (the pixel rays of a camera at pose (R_WI, origin_W)), in
  // single precision and in packets the compiler vectorizes (scene_trace.cpp); the same
  // geometry as CastRay and Radiance to float rounding. The origin must be inside the room
  // (CHECKed). With `t_hit`, each ray's hit distance t (along the unnormalized direction, as
  // RayHit::t) is stored there too, for compositing a moving occluder (occluder.h).
  void TraceRadiance(const Eigen::Matrix3d& R_WI, const Eigen::Vector3d& origin_W, const float* x_I,
                     const float* y_I, const float* z_I, int n, float* radiance,
                     float* t_hit = nullptr) const;

  int num_surfaces() const { return static_cast<int>(surfaces_.size()); }
  // "room.floor", "room.ceiling", "room.wall_left" (+x), "room.wall_right" (-x),
  // "room.wall_front" (+z, the screen's wall), "room.wall_back", "screen" (the screen and its
  // bezel), and "<box>.+x", "<box>.-x", ... for each box face by its outward normal.
  const std::string& surface_name(int surface_id) const { return surfaces_.at(surface_id).name; }
  // The unit normal of a surface, pointing into free space.
  const Eigen::Vector3d& surface_normal_W(int surface_id) const {
    return surfaces_.at(surface_id).normal_W;
  }
  int screen_surface_id() const { return kScreenSurface; }
  int SurfaceId(const std::string& name) const;  // -1 when absent

  // The known features: the screen's corners, in the order of configs/paper.yaml (top left,
  // top right, bottom right, bottom left as the user sees them; left is +x).
  std::vector<Eigen::Vector3d> ScreenCorners_W() const;

  const SceneOptions& options() const { return options_; }

 private:
  struct Surface {
    std::string name;
    Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();
    // The face lies in its owner's local frame at a fixed coordinate of one axis; texture
    // coordinates are (p_L[axis_u] - origin_u, p_L[axis_v] - origin_v).
    int axis_u = 0;
    int axis_v = 1;
    double origin_u_m = 0.0;
    double origin_v_m = 0.0;
    Texture texture;
    float shade = 1.0f;  // lighting factor
  };
  struct Box {
    Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d half_m = Eigen::Vector3d::Zero();  // half extents in the box frame L
    Eigen::Matrix3d R_LW = Eigen::Matrix3d::Identity();
    bool rotated = false;
    int first_surface = 0;  // its faces are first_surface + FaceIndex(axis, side)
  };

  // Room faces are 0..5 = FaceIndex(axis, side), then the screen, then each box's six faces.
  static constexpr int kScreenSurface = 6;
  static constexpr int kFrontWall = 5;  // FaceIndex(z, max side)
  static constexpr int kFacesPerBox = 6;
  static int FaceIndex(int axis, bool max_side) { return 2 * axis + (max_side ? 1 : 0); }

  // The nearest hit along origin + t * direction; returns the surface and sets *t_hit.
  // `inverse_direction` is 1/direction per component.
  int Intersect(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                const Eigen::Vector3d& inverse_direction, double* t_hit) const;
  // Albedo at p_W on surface `surface_id` (a room or box face; the screen is resolved here).
  float Albedo(int surface_id, const Eigen::Vector3d& p_W) const;
  // The same from the point in the surface's owner frame (W for the room, L for a box), in
  // single precision, for the tracer.
  float AlbedoLocal(int surface_id, float x_L, float y_L, float z_L) const;
  float ScreenAlbedo(const Eigen::Vector3d& p_W, float wall_albedo) const;
  bool InsideRoom(const Eigen::Vector3d& p_W) const;
  // Which face of the room a front-wall hit really is: the screen where it covers the wall.
  bool OnScreen(const Eigen::Vector3d& p_W) const;

  void AddFace(const std::string& name, const Eigen::Vector3d& normal_W, int axis_u, int axis_v,
               double origin_u_m, double origin_v_m, double size_u_m, double size_v_m,
               bool textured, float grey, std::uint64_t seed);

  SceneOptions options_;
  std::vector<Surface> surfaces_;
  std::vector<Box> boxes_;
  // The screen in front-wall coordinates.
  double screen_half_w_m_ = 0.0, screen_half_h_m_ = 0.0;
  double screen_outer_half_w_m_ = 0.0, screen_outer_half_h_m_ = 0.0;
};

}  // namespace mimic::tools::simulate
