// The whole per-frame pipeline (frontend and filter: predict, select, measure, update, manage
// the map) against the size of the map: the paper's Table III extended to 4, 10, 20, 30, 50
// and 100 map features, on one core, 320x240 frames.
//
// The frames are map_growth's (a slow pan that keeps bringing new corners into view), rendered
// once at start-up into a temporary folder. For a map of N features the estimator is run from
// the start until it holds N point features, with the selection's min_visible_features raised
// to N so the map grows that far (and no further: filter.map.max_point_features = N); each benchmark iteration then processes the next camera
// frame (and the inertial samples before it, which are not timed). Counters report the map
// size actually seen and the features measured per frame (MonoSLAM's rule: at most 10).
//   build/bench/backend_bench_estimator [--benchmark_filter=...]

#include <benchmark/benchmark.h>
#include <glog/logging.h>

#include <memory>

#include "backend/estimator.h"
#include "core/camera.h"
#include "core/dataset.h"
#include "core/sensor_stream.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"

namespace mimic {
namespace {

constexpr char kScenario[] = "configs/scenarios/map_growth.yaml";
constexpr char kConfig[] = "configs/paper.yaml";
// While growing: up to 8 rays at once (MonoSLAM: 2) and 40x30 px detection boxes (80x60),
// since an 80x60 box free of features is rare once 30 are in view, and the map would stop
// near 65 features.
constexpr int kInitializingWhileGrowing = 8;
constexpr int kGrowingBoxWidth_px = 40;
constexpr int kGrowingBoxHeight_px = 30;

const core::Dataset& MapGrowth() {
  static test::ScopedTempDir* temp = new test::ScopedTempDir("bench_estimator");
  static core::Dataset* dataset = [] {
    const tools::simulate::Scenario scenario = tools::simulate::LoadScenario(kScenario);
    tools::simulate::WriteSimulatedDataset(scenario, scenario.seed, temp->Join("data"));
    return new core::Dataset(core::LoadDataset(temp->Join("data")));
  }();
  return *dataset;
}

// Feeds samples until the next camera frame is in `frame`; false at the end of the data.
bool NextFrame(core::SensorStream* stream, backend::Estimator* estimator, core::SensorSample* frame) {
  while (stream->Next(frame)) {
    if (std::holds_alternative<core::CameraFrame>(*frame)) return true;
    estimator->AddSample(*frame);
  }
  return false;
}

void BM_EstimatorFrame(benchmark::State& state) {
  const int map_size = static_cast<int>(state.range(0));
  const core::Dataset& dataset = MapGrowth();
  tools::AppConfig config = tools::LoadAppConfig(kConfig);
  // Grow the map to the size asked for, and then no further, as fast as the scene allows:
  // more rays at once than MonoSLAM's 2, and detection only while the map is smaller.
  config.frontend.selection.min_visible_features =
      std::max(config.frontend.selection.min_visible_features, map_size);
  config.frontend.detection.max_initializing_features =
      std::max(config.frontend.detection.max_initializing_features, kInitializingWhileGrowing);
  config.frontend.detection.search_box_width_px = kGrowingBoxWidth_px;
  config.frontend.detection.search_box_height_px = kGrowingBoxHeight_px;
  config.filter.map.max_point_features = map_size;
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(dataset.camera);
  backend::Estimator estimator(config.filter, config.frontend, *camera, config.filter.q_IS);
  core::SensorStream stream = core::SensorStream::FromDataset(dataset);
  core::SensorSample sample;
  int in_map = 0;
  while (in_map < map_size) {
    if (!NextFrame(&stream, &estimator, &sample)) {
      state.SkipWithError("map_growth ended before the map reached the size");
      return;
    }
    in_map = estimator.AddSample(sample)->features_in_map;
  }
  double map_sum = 0.0, measured_sum = 0.0;
  int64_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const bool more = NextFrame(&stream, &estimator, &sample);
    state.ResumeTiming();
    if (!more) {
      state.SkipWithError("map_growth ended during the measurement");
      break;
    }
    const backend::FrameResult r = *estimator.AddSample(sample);
    map_sum += r.features_in_map;
    measured_sum += r.features_measured;
    ++frames;
  }
  if (frames > 0) {
    state.counters["map"] = map_sum / frames;
    state.counters["measured"] = measured_sum / frames;
  }
}
// 200 frames each: map_growth has 1351, and the largest map needs most of them to grow.
BENCHMARK(BM_EstimatorFrame)->Arg(4)->Arg(10)->Arg(20)->Arg(30)->Arg(50)->Arg(100)
    ->Iterations(200)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mimic
