#pragma once
// The occluder of faults.occluder as it is rendered: the box of OccluderPath with a procedural
// texture on each of its six faces (each from its own random stream, RandomStream::
// kOccluderTexture, index = face) and the scene's lighting on its turning faces. The renderer
// traces the static scene first, then lets the occluder take every ray sample it meets before
// the scene's surface (Trace), so it hides the room and is hidden by what stands before it.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "tools/simulate/occluder_path.h"
#include "tools/simulate/scene_options.h"
#include "tools/simulate/texture.h"

namespace mimic::tools::simulate {

class Occluder {
 public:
  // options.enabled() must hold; the box stands on scene.room's floor and is painted with
  // scene.texture's patterns.
  Occluder(const OccluderOptions& options, const SceneOptions& scene, std::uint64_t seed);

  const OccluderPath& path() const { return path_; }

  // For the n pixel rays R_WI * (x_I, y_I, z_I) from p_WI at time t_s: where a ray meets the box
  // before t_scene (its distance to the scene's surface, Scene::TraceRadiance's t_hit), its
  // radiance is replaced by the box's. Nothing when the occluder is not in the room at t_s.
  // Single precision, as the scene's tracer.
  void Trace(const Eigen::Matrix3d& R_WI, const Eigen::Vector3d& p_WI, double t_s, const float* x_I,
             const float* y_I, const float* z_I, int n, const float* t_scene, float* radiance) const;

 private:
  static constexpr int kFaces = 6;  // face 2 axis + (max side), as the scene's boxes

  OccluderPath path_;
  LightingOptions lighting_;
  std::array<Texture, kFaces> textures_;
};

}  // namespace mimic::tools::simulate
