#include "tools/simulate/occluder.h"

#include <algorithm>
#include <cmath>

#include "tools/simulate/random.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {

namespace {

constexpr int kAxes = 3;
// As scene_trace.cpp: direction components of exactly 0 get this, so 1/d stays finite with a
// sign that picks the right face; and a hit must lie ahead of the ray's origin.
constexpr float kTinyComponent = 1e-30f;
constexpr float kMinHitT = 1e-9f;

int FaceIndex(int axis, bool max_side) { return 2 * axis + (max_side ? 1 : 0); }

}  // namespace

Occluder::Occluder(const OccluderOptions& options, const SceneOptions& scene, std::uint64_t seed)
    : path_(options, scene.room.min_W_m.y()), lighting_(scene.lighting) {
  for (int axis = 0; axis < kAxes; ++axis) {
    for (const bool max_side : {false, true}) {
      const int face = FaceIndex(axis, max_side);
      Rng rng(StreamSeed(seed, RandomStream::kOccluderTexture, static_cast<std::uint64_t>(face)));
      textures_[face] = GenerateTexture(options.size_m[FaceAxisU(axis)], options.size_m[FaceAxisV(axis)],
                                        scene.texture, &rng);
    }
  }
}

void Occluder::Trace(const Eigen::Matrix3d& R_WI, const Eigen::Vector3d& p_WI, double t_s, const float* x_I,
                     const float* y_I, const float* z_I, int n, const float* t_scene, float* radiance) const {
  if (!path_.PresentAt(t_s)) return;
  const OccluderPose pose = path_.PoseAt(t_s);
  // The rays in O: d_O = R_OW R_WI d_I from o_O. The hit distance along d_O is the one along
  // d_W, so it compares with the scene's directly.
  const Eigen::Matrix3f M = (pose.R_WO.transpose() * R_WI).cast<float>();
  const Eigen::Vector3f o_O = (pose.R_WO.transpose() * (p_WI - pose.p_WO_m)).cast<float>();
  const Eigen::Vector3f half = path_.half_extents_m().cast<float>();
  std::array<float, kFaces> shade;
  for (int axis = 0; axis < kAxes; ++axis) {
    for (const bool max_side : {false, true}) {
      const Eigen::Vector3d normal_O = (max_side ? 1.0 : -1.0) * Eigen::Vector3d::Unit(axis);
      shade[FaceIndex(axis, max_side)] = SurfaceShade(lighting_, pose.R_WO * normal_O);
    }
  }
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3f d = M * Eigen::Vector3f(x_I[i], y_I[i], z_I[i]);
    // The slab method; the entry face is on the axis of the largest near distance.
    float t_near = -INFINITY, t_far = INFINITY;
    int near_axis = 0;
    for (int axis = 0; axis < kAxes; ++axis) {
      if (d[axis] == 0.0f) d[axis] = kTinyComponent;
      const float inverse = 1.0f / d[axis];
      const float t1 = (-half[axis] - o_O[axis]) * inverse;
      const float t2 = (half[axis] - o_O[axis]) * inverse;
      const float lo = std::min(t1, t2);
      if (lo > t_near) {
        t_near = lo;
        near_axis = axis;
      }
      t_far = std::min(t_far, std::max(t1, t2));
    }
    if (!(t_near <= t_far && t_near > kMinHitT && t_near < t_scene[i])) continue;
    // Entering along +axis crosses the min face.
    const int face = FaceIndex(near_axis, d[near_axis] < 0.0f);
    const Eigen::Vector3f p_O = o_O + t_near * d;
    const int u = FaceAxisU(near_axis), v = FaceAxisV(near_axis);
    radiance[i] = shade[face] * textures_[face].Sample(p_O[u] + half[u], p_O[v] + half[v]);
  }
}

}  // namespace mimic::tools::simulate
