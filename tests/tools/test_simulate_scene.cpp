// The scene's ray casting and the renderer: what a ray hits, how the image looks where the
// geometry is known, and that the same seed paints the same textures.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/camera.h"
#include "tools/simulate/renderer.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {
namespace {

SceneOptions PaperScene() { return LoadScenario("configs/scenarios/paper_rapid.yaml").scene; }

TEST(SimulateScene, RaysHitTheSurfacesWhereTheGeometrySays) {
  const Scene scene(PaperScene(), 1);
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const RayHit screen = scene.CastRay(o, Eigen::Vector3d(0.1, 0.1, 1.0)).value();
  EXPECT_EQ(scene.surface_name(screen.surface_id), "screen");
  EXPECT_TRUE(screen.p_W_m.isApprox(Eigen::Vector3d(0.2, 0.2, 2.0), 1e-12));
  const RayHit floor = scene.CastRay(o, Eigen::Vector3d(0.0, -1.0, -0.5)).value();
  EXPECT_EQ(scene.surface_name(floor.surface_id), "room.floor");
  EXPECT_NEAR(floor.p_W_m.y(), -1.5, 1e-12);
  EXPECT_EQ(scene.surface_name(scene.CastRay(o, Eigen::Vector3d(1, 0, -0.6)).value().surface_id), "room.wall_left");
  EXPECT_EQ(scene.surface_name(scene.CastRay(o, Eigen::Vector3d(0, 0, -1)).value().surface_id), "room.wall_back");
  EXPECT_EQ(scene.surface_name(scene.CastRay(o, Eigen::Vector3d(1.5, 0.3, 1)).value().surface_id), "room.wall_front");
  // The known box: its top near the known corner (its far edge at z = 1.0), its near face
  // (z = 0.75) just below its near edge.
  EXPECT_EQ(scene.surface_name(scene.CastRay(o, Eigen::Vector3d(0.05, -1.45, 0.95)).value().surface_id), "known_box.+y");
  EXPECT_EQ(scene.surface_name(scene.CastRay(o, Eigen::Vector3d(0.05, -1.47, 0.75)).value().surface_id), "known_box.-z");
  // Just beyond the far edge, the floor.
  EXPECT_EQ(scene.surface_name(scene.CastRay(o, Eigen::Vector3d(0.05, -1.5, 1.05)).value().surface_id), "room.floor");
  // The turned crate: a ray at its centre hits one of its faces.
  const RayHit crate = scene.CastRay(o, Eigen::Vector3d(-1.0, -1.2, 1.45)).value();
  EXPECT_EQ(scene.surface_name(crate.surface_id).rfind("crate.", 0), 0u) << scene.surface_name(crate.surface_id);
  // Outside the room there is nothing to cast from.
  EXPECT_FALSE(scene.CastRay(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(0, 0, -1)).has_value());
}

TEST(SimulateScene, TheSameSeedPaintsTheSameTextures) {
  const SceneOptions options = PaperScene();
  const Scene a(options, 3), b(options, 3), c(options, 4);
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d d(std::cos(i * 0.1), -0.5 + 0.005 * i, std::sin(i * 0.1));
    const RayHit h = a.CastRay(o, d).value();
    EXPECT_EQ(a.Radiance(h), b.Radiance(b.CastRay(o, d).value()));
    if (a.Radiance(h) != c.Radiance(c.CastRay(o, d).value())) ++differ;
  }
  EXPECT_GT(differ, 100);
}

TEST(SimulateRenderer, TheScreenRendersDarkInsideItsBrightBezel) {
  const Scenario s = LoadScenario("configs/scenarios/paper_rapid.yaml");
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
  const Scene scene(s.scene, 1);
  const Renderer renderer(scene, *camera, s.render);
  const cv::Mat image = renderer.RenderInstant(Pose{});
  const double shade = scene.Radiance(scene.CastRay(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1)).value()) /
                       s.scene.screen.screen_grey;
  // The principal point looks at the screen's centre.
  EXPECT_NEAR(image.at<float>(125, 162), shade * s.scene.screen.screen_grey, 1e-3);
  // The bezel, 0.67 m left of the centre at 2 m: u = 162 - 195 * 0.335 (undistorted; the
  // distortion moves it inward a little).
  Eigen::Vector2d uv;
  ASSERT_TRUE(camera->Project(Eigen::Vector3d(0.67, 0.0, 2.0), &uv));
  EXPECT_NEAR(image.at<float>(static_cast<int>(uv.y()), static_cast<int>(std::lround(uv.x()))),
              shade * s.scene.screen.bezel_grey, 1e-3);
}

// The renderer's single-precision packet tracer and the double-precision CastRay agree.
TEST(SimulateRenderer, TracerAgreesWithCastRay) {
  Scenario s = LoadScenario("configs/scenarios/paper_markers.yaml");
  s.render.samples_per_pixel = 1;
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
  const Scene scene(s.scene, 1);
  const Renderer renderer(scene, *camera, s.render);
  Pose pose;  // looking down at the boxes, turned, away from the origin
  pose.R_WI = (Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()))
                  .toRotationMatrix();
  pose.p_WI_m = Eigen::Vector3d(0.2, -0.1, -0.3);
  const cv::Mat image = renderer.RenderInstant(pose);
  int agree = 0, total = 0;
  for (int v = 3; v < image.rows; v += 7) {
    for (int u = 2; u < image.cols; u += 7, ++total) {
      const Eigen::Vector3d ray = pose.R_WI * camera->Unproject(Eigen::Vector2d(u, v));
      const float expected = scene.Radiance(scene.CastRay(pose.p_WI_m, ray).value());
      if (std::abs(image.at<float>(v, u) - expected) < 0.05f) ++agree;
    }
  }
  // All but the rare pixel whose ray grazes a box's silhouette or a painted edge.
  EXPECT_GE(agree, total * 99 / 100) << agree << " of " << total;
}

// The screen's edges lie where the camera model projects them, to a small fraction of a pixel:
// the renderer's geometry (pixel rays through the distortion, ray casting, anti-aliasing) is
// exact. Each edge is located along an image column (or row) by the area method — the covered
// fraction summed over a window of pixels, exact for a box-filtered edge — and compared with
// the column's crossing of the projected edge curve.
TEST(SimulateRenderer, ScreenEdgesLieWhereTheCameraModelProjectsThem) {
  Scenario s = LoadScenario("configs/scenarios/paper_rapid.yaml");
  s.render.samples_per_pixel = 16;
  s.render.noise_sigma_grey = 0.0;
  s.render.exposure_s = 0.0;
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
  const Scene scene(s.scene, 1);
  const Renderer renderer(scene, *camera, s.render);
  const ScreenOptions& screen = s.scene.screen;
  const float shade = scene.Radiance(scene.CastRay(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1)).value()) /
                      static_cast<float>(screen.screen_grey);
  const double dark = shade * screen.screen_grey, bright = shade * screen.bezel_grey;
  constexpr int kWindow = 4;  // px on each side of the edge, inside the bezel and the screen
  Pose turned;
  turned.R_WI = (Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitX()) *
                 Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  turned.p_WI_m = Eigen::Vector3d(0.3, 0.1, 0.4);
  double worst_px = 0.0;
  int edges = 0;
  for (const Pose& pose : {Pose{}, turned}) {
    const cv::Mat image = renderer.RenderInstant(pose);
    auto project = [&](const Eigen::Vector3d& p_W) {
      Eigen::Vector2d uv;
      EXPECT_TRUE(camera->Project(pose.R_WI.transpose() * (p_W - pose.p_WI_m), &uv));
      return uv;
    };
    const double w = 0.5 * screen.width_m, h = 0.5 * screen.height_m, z = screen.center_W_m.z();
    // Horizontal edges (top, bottom) scanned along columns; vertical ones (left, right) along rows.
    struct Edge {
      Eigen::Vector3d a, b;
      bool horizontal;
    };
    const Edge all[] = {{{w, h, z}, {-w, h, z}, true}, {{w, -h, z}, {-w, -h, z}, true},
                        {{w, h, z}, {w, -h, z}, false}, {{-w, h, z}, {-w, -h, z}, false}};
    for (const Edge& e : all) {
      for (const double f : {0.25, 0.5, 0.75}) {
        // The edge point whose projection falls on an integer column (row): bisection along it.
        const int scan = e.horizontal ? 0 : 1;
        const int line = static_cast<int>(std::lround(project(e.a + f * (e.b - e.a))[scan]));
        double lo = 0.0, hi = 1.0;
        const bool increasing = project(e.b)[scan] > project(e.a)[scan];
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          ((project(e.a + mid * (e.b - e.a))[scan] < line) == increasing ? lo : hi) = mid;
        }
        const double expected = project(e.a + lo * (e.b - e.a))[1 - scan];
        const int first = static_cast<int>(std::floor(expected)) - kWindow;
        const int across = e.horizontal ? image.rows : image.cols, along = e.horizontal ? image.cols : image.rows;
        if (first < 0 || first + 2 * kWindow + 1 >= across || line < 0 || line >= along) continue;  // not in view
        // Which side is bright: the bezel lies outside the screen.
        const Eigen::Vector2d inside = project(screen.center_W_m);
        const bool bright_first = inside[1 - scan] > expected;
        double covered = 0.0;
        for (int k = first; k <= first + 2 * kWindow + 1; ++k) {
          const float value = e.horizontal ? image.at<float>(k, line) : image.at<float>(line, k);
          const double fraction = (value - dark) / (bright - dark);
          covered += bright_first ? fraction : 1.0 - fraction;
        }
        // The pixels before the edge are covered by their side's colour up to the edge:
        // sum of that coverage = edge - (first - 0.5).
        const double measured = first - 0.5 + covered;
        EXPECT_NEAR(measured, expected, 0.05) << "edge from " << e.a.transpose() << " at " << f;
        worst_px = std::max(worst_px, std::abs(measured - expected));
        ++edges;
      }
    }
  }
  EXPECT_GE(edges, 18);
  std::cout << "screen edges: " << edges << " measured, worst error " << worst_px << " px\n";
}

}  // namespace
}  // namespace mimic::tools::simulate
