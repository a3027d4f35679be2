// The filter's cost per camera frame: predict (1/30 s) + the update with 10 measured features
// (plus the orientation and acceleration rows), at map sizes 4 .. 100 features. Also the parts
// on their own, and the frontend's per-feature innovation covariance for every map feature.
// Run: build/bench/backend_bench_ekf  (numbers recorded in docs/filter.md).

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "backend/accel_measurement.h"
#include "backend/ekf_predict.h"
#include "backend/ekf_update.h"
#include "backend/image_measurement.h"
#include "backend/orientation_measurement.h"
#include "core/camera.h"
#include "core/camera_calibration.h"
#include "core/rotation.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

using test::DavisonCamera;

constexpr double kCameraPeriod_s = 1.0 / 30.0;
constexpr int kMeasuredPerFrame = 10;  // MonoSLAM measures about 10 features per frame
constexpr double kSigmaPixel_px = 1.0;
constexpr double kSigmaOrientation = 3e-3;
constexpr double kSigmaAccel_mps2 = 0.5;

struct Fixture {
  std::unique_ptr<core::CameraModel> camera = DavisonCamera();
  std::unique_ptr<EkfState> state;
  std::vector<std::shared_ptr<PointFeature>> features;
  ProcessNoiseOptions noise;

  explicit Fixture(int num_features) {
    InterfaceState x;
    InterfaceSigmas sigmas;
    sigmas.position_m = 0.01;
    sigmas.orientation_rad = 0.01;
    sigmas.velocity_mps = sigmas.angular_velocity_radps = 0.1;
    sigmas.accel_mps2 = 1.0;
    sigmas.bias_mps2 = 0.1;
    state = std::make_unique<EkfState>(x, InterfaceCovariance(x.q_WI, sigmas));
    // Features in view, correlated with the pose (a dense P, as in a running filter).
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(30.0, 290.0), v(30.0, 210.0), depth(1.0, 4.0);
    for (int i = 0; i < num_features; ++i) {
      const Eigen::Vector3d y_W = depth(rng) * camera->Unproject({u(rng), v(rng)});
      features.push_back(state->AddPointFeature(
          y_W, {{&state->p_WI(), Eigen::MatrixXd::Identity(3, 3)}}, 0.01 * Eigen::Matrix3d::Identity()));
    }
  }

  // Orientation + acceleration + up to 10 features, measured where predicted (ν = 0, so the
  // state stays put and every iteration does the same work).
  MeasurementStack Measure() const {
    MeasurementStack stack;
    AppendOrientationMeasurement(*state, state->interface_state().q_WI, kSigmaOrientation, &stack);
    AppendAccelerationMeasurement(*state, Eigen::Vector3d::Zero(), kSigmaAccel_mps2, &stack);
    const int measured = std::min<int>(kMeasuredPerFrame, features.size());
    for (int i = 0; i < measured; ++i) {
      const auto pred = PredictPointFeature(*state, *camera, *features[i], kSigmaPixel_px);
      if (pred) AppendImageMeasurement(*pred, pred->uv_px, &stack);
    }
    return stack;
  }
};

void BM_PredictAndUpdate(benchmark::State& bench) {
  Fixture f(static_cast<int>(bench.range(0)));
  for (auto _ : bench) {
    Predict(f.noise, kCameraPeriod_s, f.state.get());
    const MeasurementStack stack = f.Measure();
    const UpdateResult r = Update(stack, f.state.get());
    benchmark::DoNotOptimize(r.nis);
  }
  bench.counters["state_dim"] = f.state->dim();
}

void BM_Predict(benchmark::State& bench) {
  Fixture f(static_cast<int>(bench.range(0)));
  for (auto _ : bench) {
    Predict(f.noise, kCameraPeriod_s, f.state.get());
    benchmark::ClobberMemory();
  }
}

void BM_Update(benchmark::State& bench) {
  Fixture f(static_cast<int>(bench.range(0)));
  for (auto _ : bench) {
    bench.PauseTiming();
    const MeasurementStack stack = f.Measure();
    bench.ResumeTiming();
    const UpdateResult r = Update(stack, f.state.get());
    benchmark::DoNotOptimize(r.nis);
  }
}

// What active search needs before matching: uv and S (2x2) of every feature in the map.
void BM_InnovationCovarianceOfEveryFeature(benchmark::State& bench) {
  Fixture f(static_cast<int>(bench.range(0)));
  for (auto _ : bench) {
    for (const auto& feature : f.features) {
      const auto pred = PredictPointFeature(*f.state, *f.camera, *feature, kSigmaPixel_px);
      benchmark::DoNotOptimize(pred);
    }
  }
}

#define MAP_SIZES Arg(4)->Arg(10)->Arg(20)->Arg(30)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_PredictAndUpdate)->MAP_SIZES;
BENCHMARK(BM_Predict)->MAP_SIZES;
BENCHMARK(BM_Update)->MAP_SIZES;
BENCHMARK(BM_InnovationCovarianceOfEveryFeature)->MAP_SIZES;

}  // namespace
}  // namespace mimic::backend
