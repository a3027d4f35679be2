// Speed of the operator view (tools/teleop/operator_view.h) per camera frame: a 320x240 frame
// shown at 2x with 30 features and their ellipses, 30 map points, a trajectory growing by one
// segment per frame, the robot; render only, render + MJPG video, render + video + a PNG
// snapshot every 30 frames. Run:
//   build/bench/tools_bench_operator_view  (docs/teleop.md, "Operator view", has the figures)

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/test_data.h"
#include "tools/teleop/operator_view.h"

namespace mimic::tools::teleop {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kFeatures = 30;
constexpr int kMapPoints = 30;

OperatorViewFrame SceneFrame(int i) {
  OperatorViewFrame f;
  f.image = cv::Mat(kHeight, kWidth, CV_8UC1);
  // A camera-like image: smooth shading with texture, not white noise (which JPEG hates).
  cv::Mat noise(kHeight, kWidth, CV_8UC1);
  cv::randu(noise, 0, 256);
  cv::GaussianBlur(noise, f.image, cv::Size(0, 0), 2.0);
  cv::normalize(f.image, f.image, 0, 255, cv::NORM_MINMAX);
  f.result.bootstrapped = true;
  f.result.t_ns = i * 33333333LL;
  const double t = i / 30.0;
  f.result.p_WI_m = Eigen::Vector3d(std::sin(0.3 * t), 0.0, 0.5 * std::cos(0.2 * t));
  f.result.q_WI = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d::UnitY()));
  f.result.features_in_map = kMapPoints;
  for (int k = 0; k < kFeatures; ++k) {
    backend::FeatureReport r;
    r.id = k;
    r.status = static_cast<backend::FeatureTrackStatus>(k % 4);
    r.predicted_uv_px = Eigen::Vector2d(10.0 + (k * 37) % 300, 10.0 + (k * 53) % 220);
    const double sigma = 3.0 + k % 6;
    r.S_px2 << sigma * sigma, 0.3 * sigma * sigma, 0.3 * sigma * sigma, 0.6 * sigma * sigma;
    if (r.status == backend::FeatureTrackStatus::kMeasured) r.matched_uv_px = r.predicted_uv_px + Eigen::Vector2d(1, -1);
    f.result.features.push_back(r);
  }
  for (int k = 0; k < kMapPoints; ++k) {
    backend::MapPointReport m;
    m.id = k;
    m.p_W_m = Eigen::Vector3d(-3.0 + 0.2 * k, 0.5, 2.0 - 0.1 * k);
    m.P_p_W_m2 = Eigen::Vector3d(0.01, 0.01, 0.04).asDiagonal();
    m.known = k < 4;
    f.map_points.push_back(m);
  }
  f.p_W_robot_m = Eigen::Vector3d(-1.5 + 0.5 * std::sin(0.1 * t), -1.5, 0.3 * t);
  return f;
}

void BM_Render(benchmark::State& state) {
  OperatorViewRenderer renderer(OperatorViewOptions(), cv::Size(kWidth, kHeight));
  OperatorViewFrame frame = SceneFrame(0);
  int i = 0;
  for (auto _ : state) {
    frame.result.p_WI_m.x() = std::sin(0.01 * ++i);
    benchmark::DoNotOptimize(renderer.Render(frame).data);
  }
}
BENCHMARK(BM_Render)->Unit(benchmark::kMillisecond);

void BM_RenderAndWrite(benchmark::State& state) {
  test::ScopedTempDir dir("bench_operator_view");
  OperatorViewOptions o;
  o.sink = ViewSink::kHeadless;
  o.video_file = dir.Join("operator.avi");
  if (state.range(1) == 1) o.video_fourcc = "XVID";
  if (state.range(0) > 0) {
    o.snapshot_dir = dir.Join("snapshots");
    o.snapshot_every_frames = static_cast<int>(state.range(0));
  }
  OperatorView view(o, cv::Size(kWidth, kHeight));
  OperatorViewFrame frame = SceneFrame(0);
  int i = 0;
  for (auto _ : state) {
    frame.result.p_WI_m.x() = std::sin(0.01 * ++i);
    view.Show(frame);
  }
  view.Close();
}
// Args: snapshot every N frames (0: none), codec (0: MJPG, 1: XVID).
BENCHMARK(BM_RenderAndWrite)->Args({0, 0})->Args({30, 0})->Args({0, 1})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mimic::tools::teleop
