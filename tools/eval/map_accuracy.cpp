#include "tools/eval/map_accuracy.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace mimic::tools::eval {

namespace {

// The pixel's ray in W, scaled as camera.Unproject scales it (z = 1 in I): a hit's t along it
// is the depth along the optical axis.
Eigen::Vector3d PixelRay_W(const core::CameraModel& camera, const core::StampedPose& T_WI,
                           const Eigen::Vector2d& uv_px) {
  return T_WI.q_RB.normalized() * camera.Unproject(uv_px);
}

// The foreground's point on the contour between the background pixel background_px and the
// foreground probe (its hit on foreground_id), by bisection of the segment between them.
simulate::RayHit ContourPoint(const simulate::Scene& scene, const core::CameraModel& camera,
                              const core::StampedPose& T_WI, Eigen::Vector2d background_px,
                              Eigen::Vector2d foreground_px, simulate::RayHit foreground_hit) {
  // 10 halvings of a segment of at most 2 px: the contour to 1/500 px.
  constexpr int kBisections = 10;
  for (int i = 0; i < kBisections; ++i) {
    const Eigen::Vector2d middle_px = 0.5 * (background_px + foreground_px);
    const std::optional<simulate::RayHit> hit = CastPixelRay(scene, camera, T_WI, middle_px);
    if (hit && hit->surface_id == foreground_hit.surface_id) {
      foreground_px = middle_px;
      foreground_hit = *hit;
    } else {
      background_px = middle_px;
    }
  }
  return foreground_hit;
}

}  // namespace

std::optional<simulate::RayHit> CastPixelRay(const simulate::Scene& scene, const core::CameraModel& camera,
                                             const core::StampedPose& T_WI, const Eigen::Vector2d& uv_px) {
  return scene.CastRay(T_WI.p_RB, PixelRay_W(camera, T_WI, uv_px));
}

std::optional<simulate::RayHit> TrueFeaturePoint(const simulate::Scene& scene, const core::CameraModel& camera,
                                                 const core::StampedPose& T_WI, const Eigen::Vector2d& uv_px,
                                                 bool* at_surface_boundary) {
  // Probes every half pixel across the footprint.
  constexpr double kProbeStepPx = 0.5;
  // Surfaces closer than this along the centre ray are one surface (the screen on its wall).
  constexpr double kOcclusionGap_m = 1e-3;
  const int steps = static_cast<int>(std::lround(kCornerFootprintPx / kProbeStepPx));
  if (at_surface_boundary) *at_surface_boundary = false;
  const std::optional<simulate::RayHit> centre = CastPixelRay(scene, camera, T_WI, uv_px);
  if (!centre) return std::nullopt;
  // The footprint's nearest hit names the foreground surface; of that surface's probes, the
  // one closest to the centre (in pixels) is where the contour passes nearest the corner.
  struct Probe {
    Eigen::Vector2d uv_px;
    simulate::RayHit hit;
  };
  std::vector<Probe> probes;
  const simulate::RayHit* nearest = &*centre;
  bool boundary = false;
  for (int dv = -steps; dv <= steps; ++dv) {
    for (int du = -steps; du <= steps; ++du) {
      if (du == 0 && dv == 0) continue;
      const Eigen::Vector2d probe_px = uv_px + kProbeStepPx * Eigen::Vector2d(du, dv);
      const std::optional<simulate::RayHit> hit = CastPixelRay(scene, camera, T_WI, probe_px);
      if (!hit) continue;  // a probe past the scene's edge says nothing about the corner
      if (hit->surface_id != centre->surface_id) boundary = true;
      probes.push_back({probe_px, *hit});
    }
  }
  for (const Probe& probe : probes) {
    // Unproject scales rays to z = 1, so t is the depth along the optical axis for all probes.
    if (probe.hit.t < nearest->t) nearest = &probe.hit;
  }
  if (at_surface_boundary) *at_surface_boundary = boundary;
  const int foreground_id = nearest->surface_id;
  if (!boundary || centre->surface_id == foreground_id) return *centre;
  // The foreground occludes the centre ray's surface only if its plane lies clearly in front
  // along that ray. The screen lies on the front wall (coplanar, different ids), and at a
  // crease the other surface's plane is met behind the centre hit: no contour there.
  const Eigen::Vector3d& n_W = scene.surface_normal_W(foreground_id);
  const Eigen::Vector3d d_W = PixelRay_W(camera, T_WI, uv_px);
  const double t_plane = n_W.dot(nearest->p_W_m - T_WI.p_RB) / n_W.dot(d_W);
  if (!(t_plane > 0.0 && (centre->t - t_plane) * d_W.norm() > kOcclusionGap_m)) return *centre;
  const Probe* closest = nullptr;
  for (const Probe& probe : probes) {
    if (probe.hit.surface_id != foreground_id) continue;
    if (!closest || (probe.uv_px - uv_px).norm() < (closest->uv_px - uv_px).norm()) closest = &probe;
  }
  // The contour between the centre (background) and that probe (foreground); the truth is its
  // foreground side.
  return ContourPoint(scene, camera, T_WI, uv_px, closest->uv_px, closest->hit);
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
    bool at_surface_boundary = false;
    const std::optional<simulate::RayHit> hit =
        TrueFeaturePoint(scene, camera, *T_WI, feature.first_uv_px, &at_surface_boundary);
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
    point.at_surface_boundary = at_surface_boundary;
    if (at_surface_boundary) ++result.at_surface_boundary;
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
