// Speed of the frontend on Davison's sequence (320x240): active search of 10 / 30 / 100 map
// features with typical innovation ellipses (sigma 3-8 px), one detection in an 80x60 box,
// the depth-particle search and update, and a whole frontend frame. Run:
//   build/bench/frontend_bench_frontend  (docs/frontend.md records the figures)

#include <benchmark/benchmark.h>

#include <glog/logging.h>

#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include "frontend/active_search.h"
#include "frontend/corner_detector.h"
#include "frontend/depth_particles.h"
#include "frontend/feature_selection.h"
#include "frontend/patch_store.h"
#include "tests/test_data.h"

namespace mimic::frontend {
namespace {

constexpr double kMinSigmaPx = 3.0;
constexpr double kMaxSigmaPx = 8.0;

struct Scene {
  cv::Mat frame0, frame1;
  std::vector<Eigen::Vector2d> uv0_px;  // features detected in frame 0
  PatchStore patches;
};

cv::Mat ReadFrame(int k) {
  char name[64];
  std::snprintf(name, sizeof name, "davison_testseq/frames/rawoutput%04d.pgm", k);
  cv::Mat image = cv::imread(test::DataPath(name), cv::IMREAD_GRAYSCALE);
  CHECK(!image.empty()) << "cannot read " << name << " (set MIMIC_DATA_DIR)";
  return image;
}

// `count` corners of frame 0, the best of each cell of a grid of boxes, so that they spread
// over the image as a map's features would. Built outside the timed loops.
Scene MakeScene(int count) {
  Scene s;
  s.frame0 = ReadFrame(0);
  s.frame1 = ReadFrame(1);
  DetectionOptions options;
  options.min_eigenvalue_grey2 = 0.0;  // take the best corner of every cell
  const int cols = count <= 10 ? 5 : (count <= 30 ? 6 : 12);
  const int rows = (count + cols - 1) / cols;
  const int cell_w = (s.frame0.cols - 2 * options.image_margin_px) / cols;
  const int cell_h = (s.frame0.rows - 2 * options.image_margin_px) / rows;
  for (int r = 0; r < rows && static_cast<int>(s.uv0_px.size()) < count; ++r) {
    for (int c = 0; c < cols && static_cast<int>(s.uv0_px.size()) < count; ++c) {
      const cv::Rect cell(options.image_margin_px + c * cell_w, options.image_margin_px + r * cell_h, cell_w, cell_h);
      const auto corner = FindBestCorner(s.frame0, cell, options);
      if (!corner) continue;
      s.patches.Add(static_cast<int>(s.uv0_px.size()), corner->patch);
      s.uv0_px.push_back(corner->uv_px);
    }
  }
  CHECK_EQ(static_cast<int>(s.uv0_px.size()), count);
  return s;
}

// Predictions in frame 1 at the frame-0 positions, sigma spread evenly over 3-8 px.
std::vector<PredictedMeasurement> Predictions(const Scene& s, double min_sigma_px, double max_sigma_px) {
  std::vector<PredictedMeasurement> out;
  const int n = static_cast<int>(s.uv0_px.size());
  for (int i = 0; i < n; ++i) {
    const double sigma = n > 1 ? min_sigma_px + (max_sigma_px - min_sigma_px) * i / (n - 1) : min_sigma_px;
    PredictedMeasurement p;
    p.h_px = s.uv0_px[i];
    p.S_px2 = Eigen::Matrix2d::Identity() * sigma * sigma;
    out.push_back(p);
  }
  return out;
}

// One frame's active search of every feature (argument: feature count).
void BM_ActiveSearch(benchmark::State& state) {
  const Scene s = MakeScene(static_cast<int>(state.range(0)));
  const double sigma_lo = state.range(1) > 0 ? state.range(1) : kMinSigmaPx;
  const double sigma_hi = state.range(2) > 0 ? state.range(2) : kMaxSigmaPx;
  const auto predictions = Predictions(s, sigma_lo, sigma_hi);
  const MatchingOptions options;
  int matched = 0, candidates = 0;
  for (auto _ : state) {
    matched = 0;
    candidates = 0;
    for (size_t i = 0; i < predictions.size(); ++i) {
      const MatchResult r = SearchEllipse(s.frame1, s.patches.Get(static_cast<int>(i)), predictions[i], options);
      matched += r.matched();
      candidates += r.num_candidates;
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["matched"] = matched;
  state.counters["candidates"] = candidates;
  state.counters["ns_per_candidate"] =
      benchmark::Counter(static_cast<double>(candidates), benchmark::Counter::kIsIterationInvariantRate |
                                                              benchmark::Counter::kInvert);
}
// {features, sigma_min, sigma_max}; 0 means the 3-8 px default spread.
BENCHMARK(BM_ActiveSearch)->Args({10, 0, 0})->Args({30, 0, 0})->Args({100, 0, 0})
    ->Args({10, 3, 3})->Args({10, 8, 8})->Unit(benchmark::kMicrosecond);

// The scorer alone at one position: SIMD against the scalar reference.
void BM_ScoreAt(benchmark::State& state) {
  const Scene s = MakeScene(10);
  const PatchTemplate& t = s.patches.Get(0);
  int u = 100;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.ScoreAt(s.frame1, u, 120));
    u = u < 200 ? u + 1 : 100;
  }
}
BENCHMARK(BM_ScoreAt);

void BM_ScoreAtScalar(benchmark::State& state) {
  const Scene s = MakeScene(10);
  const PatchTemplate& t = s.patches.Get(0);
  int u = 100;
  for (auto _ : state) {
    benchmark::DoNotOptimize(t.ScoreAtScalar(s.frame1, u, 120));
    u = u < 200 ? u + 1 : 100;
  }
}
BENCHMARK(BM_ScoreAtScalar);

// One Shi-Tomasi search of an 80x60 box (argument: corner refinement on/off).
void BM_DetectInBox(benchmark::State& state) {
  const Scene s = MakeScene(10);
  DetectionOptions options;
  options.refine_corner = state.range(0) != 0;
  const cv::Rect box(120, 90, options.search_box_width_px, options.search_box_height_px);
  for (auto _ : state) benchmark::DoNotOptimize(FindBestCorner(s.frame1, box, options));
}
BENCHMARK(BM_DetectInBox)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Depth initialization of one feature for one frame: 100 particles along a horizontal
// epipolar segment (2 cm baseline: 0.8-7.8 px of parallax), sigma 2 px, union search + update.
void BM_DepthInitFrame(benchmark::State& state) {
  const Scene s = MakeScene(10);
  const DepthInitOptions depth_options;
  const MatchingOptions matching;
  const PatchTemplate& patch = s.patches.Get(3);
  constexpr double kFocalPx = 195.0;
  constexpr double kBaselineM = 0.02;
  constexpr double kSigmaPx = 2.0;
  int candidates = 0;
  for (auto _ : state) {
    state.PauseTiming();
    DepthParticles particles(depth_options);
    std::vector<std::optional<PredictedMeasurement>> predictions;
    for (double depth_m : particles.depths_m()) {
      PredictedMeasurement p;
      p.h_px = s.uv0_px[3] + Eigen::Vector2d(kFocalPx * kBaselineM / depth_m, 0.0);
      p.S_px2 = Eigen::Matrix2d::Identity() * kSigmaPx * kSigmaPx;
      predictions.push_back(p);
    }
    state.ResumeTiming();
    const MatchResult r = SearchEllipses(s.frame1, patch, predictions, matching);
    if (r.matched()) particles.Update(predictions, r.uv_px);
    candidates = r.num_candidates;
    benchmark::DoNotOptimize(particles);
  }
  state.counters["candidates"] = candidates;
}
BENCHMARK(BM_DepthInitFrame)->Unit(benchmark::kMicrosecond);

// A whole frontend frame with N map features (argument): select (at most 10), search them,
// detect in one box, and run one partially initialized feature's particles.
void BM_FrontendFrame(benchmark::State& state) {
  const Scene s = MakeScene(static_cast<int>(state.range(0)));
  const FrontendOptions options;
  const auto predictions = Predictions(s, kMinSigmaPx, kMaxSigmaPx);
  std::vector<SelectionCandidate> candidates;
  for (const auto& p : predictions) candidates.push_back({p, true});
  FeatureDetector detector(options.detection);
  for (auto _ : state) {
    const FeatureSelection selection = SelectFeaturesToMeasure(
        candidates, s.frame1.size(), options.detection.patch_size_px, options.selection, options.matching);
    for (int i : selection.to_measure) {
      benchmark::DoNotOptimize(SearchEllipse(s.frame1, s.patches.Get(i), predictions[i], options.matching));
    }
    // Boxes avoid the features, as in the estimator (the box may well be taken: then no search).
    benchmark::DoNotOptimize(detector.Detect(s.frame1, s.uv0_px));
    DepthParticles particles(options.depth_init);
    std::vector<std::optional<PredictedMeasurement>> particle_predictions;
    for (double depth_m : particles.depths_m()) {
      PredictedMeasurement p;
      p.h_px = s.uv0_px[0] + Eigen::Vector2d(195.0 * 0.02 / depth_m, 0.0);
      p.S_px2 = Eigen::Matrix2d::Identity() * 4.0;
      particle_predictions.push_back(p);
    }
    const MatchResult r = SearchEllipses(s.frame1, s.patches.Get(0), particle_predictions, options.matching);
    if (r.matched()) particles.Update(particle_predictions, r.uv_px);
    benchmark::DoNotOptimize(particles);
  }
}
BENCHMARK(BM_FrontendFrame)->Arg(30)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mimic::frontend
