// faults_occluder (issue 18): the walking box is rendered where its ground truth in the dataset
// (mav0/occluder0) says it is, hides the room there and changes nothing anywhere else, and that
// ground truth is the scenario's path. The expected pixels are computed here from the dataset's
// files alone (the interface's and the occluder's ground-truth poses, the box's size) by ray
// casting each pixel's centre, not from the renderer.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/error.h"
#include "tests/test_data.h"
#include "tests/tools/simulate_fault_scenes.h"
#include "tools/simulate/occluder_truth.h"
#include "tools/simulate/scene.h"
#include "tools/simulate/simulation.h"

namespace mimic::tools::simulate {
namespace {

constexpr double kDegree = M_PI / 180.0;
// The cheap run's camera rate: every frame (0.1 s apart) then falls on a ground-truth row
// (5 ms apart), so the poses need no interpolation.
constexpr double kFrameRate_hz = 10.0;
// The walk is 5-10 s (faults_occluder.yaml); the run stops just after it.
constexpr double kRunEnd_s = 10.2;
constexpr std::uint64_t kSeed = 1;

// The distance along origin + t * direction to the box (centre p, rotation R_WO, half extents
// h), by the slab method, if it is hit ahead of the origin.
std::optional<double> BoxHit(const Eigen::Vector3d& p_WO, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& half,
                             const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W) {
  const Eigen::Vector3d o = R_WO.transpose() * (origin_W - p_WO), d = R_WO.transpose() * direction_W;
  double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double t1 = (-half[a] - o[a]) / d[a], t2 = (half[a] - o[a]) / d[a];
    t_near = std::max(t_near, std::min(t1, t2));
    t_far = std::min(t_far, std::max(t1, t2));
  }
  if (t_near <= t_far && t_near > 0.0) return t_near;
  return std::nullopt;
}

// faults_occluder, cheaply, at kFrameRate_hz, to kRunEnd_s.
Scenario OccluderRun() {
  Scenario s = test::CheapRun(test::kFaultsOccluder);
  s.camera.rate_hz = kFrameRate_hz;
  s.duration_s = kRunEnd_s;
  return s;
}

TEST(SimulateOccluder, ItsGroundTruthIsTheScenariosPath) {
  test::ScopedTempDir temp("simulate_occluder_truth");
  const Scenario occluded = OccluderRun();
  Simulate(occluded, kSeed, temp.Join("occluded"));
  Simulate(test::WithoutSceneFaults(occluded), kSeed, temp.Join("clean"));
  const OccluderOptions& o = occluded.faults.occluder;
  const OccluderTruth truth = ReadOccluderTruth(temp.Join("occluded"));
  EXPECT_TRUE(truth.size_m == o.size_m);
  // At the ground truth's 200 Hz from the first waypoint to the last, both included.
  const double rate_hz = occluded.ground_truth.rate_hz;
  ASSERT_EQ(truth.samples.size(), static_cast<size_t>(std::llround((o.last_s() - o.first_s()) * rate_hz)) + 1);
  EXPECT_EQ(truth.samples.front().t_ns, core::SecondsToNanoseconds(o.first_s()));
  EXPECT_EQ(truth.samples.back().t_ns, core::SecondsToNanoseconds(o.last_s()));
  // The box stands on the floor, at each waypoint at its time, turned by its yaw.
  const double center_y_m = occluded.scene.room.min_W_m.y() + 0.5 * o.size_m.y();
  std::map<core::Timestamp_ns, OccluderTruthSample> by_time;
  for (const OccluderTruthSample& s : truth.samples) by_time[s.t_ns] = s;
  for (const OccluderWaypointOptions& w : o.waypoints) {
    SCOPED_TRACE(w.t_s);
    const auto it = by_time.find(core::SecondsToNanoseconds(w.t_s));
    ASSERT_NE(it, by_time.end());
    EXPECT_NEAR((it->second.p_WO_m - Eigen::Vector3d(w.x_m, center_y_m, w.z_m)).norm(), 0.0, 1e-12);
    const Eigen::Quaterniond q_yaw(Eigen::AngleAxisd(w.yaw_rad, Eigen::Vector3d::UnitY()));
    EXPECT_LT(it->second.q_WO.angularDistance(q_yaw), 1e-12);
  }
  for (const OccluderTruthSample& s : truth.samples) EXPECT_NEAR(s.p_WO_m.y(), center_y_m, 1e-12);
  // Without the section the dataset has no occluder folder.
  EXPECT_THROW(ReadOccluderTruth(temp.Join("clean")), core::Error);
}

// Each frame against the same frame without the box (the same seed, so the same noise): where
// a pixel's centre ray meets the box before the room's surfaces, the pixel is the box's; every
// other pixel is byte-identical. One ray per pixel is rendered (CheapRun), at the pixel's
// centre, so the expected silhouette is exact up to float against double rounding: a 1 px band
// around it is left out of both counts.
TEST(SimulateOccluder, ItHidesTheRoomWhereItsGroundTruthPoseProjectsAndNowhereElse) {
  test::ScopedTempDir temp("simulate_occluder_pixels");
  const Scenario occluded_s = OccluderRun();
  Simulate(occluded_s, kSeed, temp.Join("occluded"));
  Simulate(test::WithoutSceneFaults(occluded_s), kSeed, temp.Join("clean"));
  const core::Dataset occluded = core::LoadDataset(temp.Join("occluded"));
  const core::Dataset clean = core::LoadDataset(temp.Join("clean"));
  const OccluderTruth truth = ReadOccluderTruth(temp.Join("occluded"));
  std::map<core::Timestamp_ns, OccluderTruthSample> occluder_at;
  for (const OccluderTruthSample& s : truth.samples) occluder_at[s.t_ns] = s;
  std::map<core::Timestamp_ns, core::StampedPose> interface_at;
  for (const core::EurocGroundTruthSample& g : occluded.ground_truth) interface_at[g.pose.t_ns] = g.pose;
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(occluded.camera);
  const Scene room(occluded_s.scene, kSeed);  // the static room, for the distance to its surfaces
  const cv::Mat band_kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));

  ASSERT_EQ(occluded.frames.size(), clean.frames.size());
  int frames_with_occluder = 0, frames_checked = 0;
  long long expected_pixels = 0, changed_inside = 0, changed_outside = 0;
  size_t largest_silhouette_px = 0;
  for (size_t k = 0; k < occluded.frames.size(); ++k) {
    const core::Timestamp_ns t_ns = occluded.frames[k].t_ns;
    ASSERT_EQ(clean.frames[k].t_ns, t_ns);
    const cv::Mat image = cv::imread(occluded.frames[k].path, cv::IMREAD_GRAYSCALE);
    const cv::Mat reference = cv::imread(clean.frames[k].path, cv::IMREAD_GRAYSCALE);
    cv::Mat expected = cv::Mat::zeros(image.size(), CV_8UC1);
    const auto occluder = occluder_at.find(t_ns);
    if (occluder != occluder_at.end()) {
      ASSERT_TRUE(interface_at.count(t_ns)) << "frame " << k;
      const core::StampedPose& g = interface_at.at(t_ns);
      const Eigen::Matrix3d R_WO = occluder->second.q_WO.toRotationMatrix();
      for (int v = 0; v < image.rows; ++v) {
        for (int u = 0; u < image.cols; ++u) {
          const Eigen::Vector3d direction_W = g.q_RB * camera->Unproject(Eigen::Vector2d(u, v));
          const std::optional<double> t_box = BoxHit(occluder->second.p_WO_m, R_WO, 0.5 * truth.size_m, g.p_RB,
                                                     direction_W);
          if (!t_box) continue;
          const std::optional<RayHit> wall = room.CastRay(g.p_RB, direction_W);
          if (!wall || *t_box < wall->t) expected.at<uchar>(v, u) = 1;
        }
      }
    }
    cv::Mat inside, outside_band;
    cv::erode(expected, inside, band_kernel);
    cv::dilate(expected, outside_band, band_kernel);
    cv::Mat changed;
    cv::compare(image, reference, changed, cv::CMP_NE);
    const size_t silhouette = static_cast<size_t>(cv::countNonZero(expected));
    largest_silhouette_px = std::max(largest_silhouette_px, silhouette);
    if (silhouette > 0) ++frames_with_occluder;
    ++frames_checked;
    expected_pixels += cv::countNonZero(inside);
    changed_inside += cv::countNonZero(changed & inside);
    const long long outside_changes = cv::countNonZero(changed & (outside_band == 0));
    changed_outside += outside_changes;
    EXPECT_EQ(outside_changes, 0) << "frame " << k << " at " << t_ns << " ns";
  }
  std::cout << "[ figures  ] " << frames_with_occluder << " of " << frames_checked
            << " frames show the occluder (up to " << largest_silhouette_px << " px); " << changed_inside << " of "
            << expected_pixels << " pixels inside its silhouettes differ from the clean run, " << changed_outside
            << " outside\n";
  // It walks through the view: seen for over 2 s of its 5 s walk (it walks against the user's
  // turn, which soon leaves it behind), a person's silhouette of thousands of pixels.
  EXPECT_GE(frames_with_occluder, 20);
  EXPECT_GT(largest_silhouette_px, 3000u);
  EXPECT_EQ(changed_outside, 0);
  // Inside, the box's texture replaces the room's: a pixel keeps its grey only where the two
  // albedos happen to agree to within half a grey level.
  EXPECT_GT(static_cast<double>(changed_inside), 0.9 * static_cast<double>(expected_pixels));
}

}  // namespace
}  // namespace mimic::tools::simulate
