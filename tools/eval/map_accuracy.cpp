#include "tools/eval/map_accuracy.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "core/error.h"

namespace mimic::tools::eval {

std::optional<simulate::RayHit> CastPixelRay(const simulate::Scene& scene, const core::CameraModel& camera,
                                             const core::StampedPose& T_WI, const Eigen::Vector2d& uv_px) {
  const Eigen::Vector3d ray_I = camera.Unproject(uv_px);
  return scene.CastRay(T_WI.p_RB, T_WI.q_RB.normalized() * ray_I);
}

MapAccuracy ComputeMapAccuracy(const simulate::Scene& scene, const core::CameraModel& camera,
                               const core::Trajectory& ground_truth,
                               const core::Trajectory& run_trajectory, const std::vector<MapFeature>& map,
                               const core::Similarity3& S_RE, const std::string& map_source) {
  MapAccuracy result;
  result.features = map.size();
  std::vector<double> errors_m;
  for (const MapFeature& feature : map) {
    if (feature.known) {
      ++result.known_excluded;
      continue;
    }
    if (!feature.first_uv_px.allFinite()) {
      ++result.no_pixel;
      continue;
    }
    if (feature.first_frame < 0 || feature.first_frame >= static_cast<std::int64_t>(run_trajectory.size())) {
      throw core::Error(map_source + ": feature " + std::to_string(feature.id) + ": first_frame " +
                        std::to_string(feature.first_frame) + " is not a frame of the run (" +
                        std::to_string(run_trajectory.size()) + " frames in trajectory.tum)");
    }
    const core::Timestamp_ns t_ns = run_trajectory[static_cast<std::size_t>(feature.first_frame)].t_ns;
    const std::optional<core::StampedPose> T_WI = core::InterpolatePose(ground_truth, t_ns);
    if (!T_WI) {
      ++result.no_ground_truth;
      continue;
    }
    const std::optional<simulate::RayHit> hit = CastPixelRay(scene, camera, *T_WI, feature.first_uv_px);
    if (!hit) {
      ++result.no_hit;
      continue;
    }
    MapPointError point;
    point.feature_id = feature.id;
    point.first_frame = feature.first_frame;
    point.first_t_ns = t_ns;
    point.first_uv_px = feature.first_uv_px;
    point.surface = scene.surface_name(hit->surface_id);
    point.p_true_W_m = hit->p_W_m;
    point.p_estimated_W_m = S_RE.Apply(feature.p_W_m);
    point.error_m = (point.p_estimated_W_m - point.p_true_W_m).norm();
    errors_m.push_back(point.error_m);
    result.points.push_back(point);
  }
  result.error_m = Summarize(errors_m);
  return result;
}

}  // namespace mimic::tools::eval
