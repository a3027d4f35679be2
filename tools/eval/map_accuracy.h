#pragma once
// Map accuracy of a simulated run (mimic_eval --scenario): the true position of each mapped
// feature, from the scenario's scene. A feature's true point is where the ray through the
// pixel it was detected at (map.csv's u0, v0), from the true pose of I at that frame (the
// dataset's ground truth, interpolated), first meets the scene:
//   p_true^W = p_WI + t · R_WI · camera.Unproject(uv0),  t from Scene::CastRay.
// The detected corner is not exactly at that pixel: the patch is centred on an integer pixel
// (0.5 px of rounding) and the sub-pixel corner it was rounded from is itself off by up to
// about a pixel where other texture borders the corner. So the corner's footprint, the square
// of ±kCornerFootprintPx around the pixel, is probed too, by rays every half pixel. When they
// all meet the surface the centre ray meets, the centre hit is the truth. When they meet more
// than one surface, the pixel lies on a surface boundary. The nearest hit names the
// foreground surface; when the centre ray meets it, or when its plane does not lie in front of
// the centre hit along the centre ray (coplanar surfaces such as the screen on the front wall,
// a crease), the centre hit is still the truth; otherwise the corner is the foreground's
// outline (the known box's top corner seen against the floor),
// which the centre ray missed by up to a pixel, finding the floor 5 cm behind it. The truth is
// then the foreground's point on the contour nearest the centre: from the foreground probe
// closest to the centre, bisected toward the centre to the contour.
// Its error is |S_RE(p_est^W) − p_true^W| with the run's final estimate p_est^W. Known features
// define W and are left out.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/alignment.h"
#include "core/camera.h"
#include "core/time.h"
#include "core/trajectory.h"
#include "tools/common/run_folder.h"
#include "tools/eval/statistics.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::eval {

// One non-known feature whose pixel ray met the scene.
struct MapPointError {
  std::int64_t feature_id = 0;
  std::int64_t first_frame = 0;
  core::Timestamp_ns first_t_ns = 0;  // the frame's stamp (trajectory.tum)
  Eigen::Vector2d first_uv_px = Eigen::Vector2d::Zero();
  std::string surface;  // the scene surface of the true point
  bool at_surface_boundary = false;  // the pixel's footprint meets more than one surface
  Eigen::Vector3d p_true_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_estimated_W_m = Eigen::Vector3d::Zero();  // final estimate, aligned
  double error_m = 0.0;
};

struct MapAccuracy {
  std::string scenario_file;
  std::vector<MapPointError> points;  // in map.csv order
  ErrorStatistics error_m;            // of points[i].error_m
  std::size_t features = 0;           // map.csv rows
  std::size_t known_excluded = 0;     // known features, not estimates
  std::size_t no_pixel = 0;           // no u0, v0 (a map.csv written before they existed)
  std::size_t no_ground_truth = 0;    // the frame is outside the ground truth's time span
  std::size_t no_hit = 0;             // the pixel's ray meets no surface
  std::size_t at_surface_boundary = 0;  // measured points whose pixel straddles surfaces
};

// The first hit of the ray through `uv_px` from the interface pose T_WI (p_RB = p_WI,
// q_RB = q_WI): direction R_WI · camera.Unproject(uv_px) from p_WI. nullopt when it meets
// nothing.
std::optional<simulate::RayHit> CastPixelRay(const simulate::Scene& scene, const core::CameraModel& camera,
                                             const core::StampedPose& T_WI, const Eigen::Vector2d& uv_px);

// Half the side of the probed square [px] (paper_markers: the known box's corners are detected
// 0.2 px and 1.3 px from their true projection).
inline constexpr double kCornerFootprintPx = 1.5;

// The true point of a feature detected at uv_px (the rule above): the centre ray's hit, or the
// foreground's contour point when the footprint straddles surfaces and the centre ray missed
// the foreground (*at_surface_boundary, optional, says whether it straddles). nullopt when the centre ray meets nothing.
std::optional<simulate::RayHit> TrueFeaturePoint(const simulate::Scene& scene, const core::CameraModel& camera,
                                                 const core::StampedPose& T_WI, const Eigen::Vector2d& uv_px,
                                                 bool* at_surface_boundary = nullptr);

// `ground_truth`: the true pose of I in W (sorted by time); `run_trajectory`: the run's
// trajectory.tum, which gives each frame's stamp by index; `map`: map.csv; `S_RE`: the
// alignment of the estimate onto W (identity for "none"). Throws core::Error naming
// `map_source` when a feature's first_frame is not a frame of the trajectory.
MapAccuracy ComputeMapAccuracy(const simulate::Scene& scene, const core::CameraModel& camera,
                               const core::Trajectory& ground_truth,
                               const core::Trajectory& run_trajectory, const std::vector<MapFeature>& map,
                               const core::Similarity3& S_RE, const std::string& map_source);

}  // namespace mimic::tools::eval
