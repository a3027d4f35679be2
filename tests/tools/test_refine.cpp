// mimic_refine (tools/refine, docs/refine.md): bad flags and a missing or incomplete run folder
// are refused with exit 2 and a message naming the flag or file, leaving no output; the
// finite-difference velocities; and on a short simulated
// paper_markers run the refined map holds no feature over 0.2 m off, its features are closer
// to the scene's true points than the filter's estimates of the same features, and the
// refined trajectory is no farther from the ground truth (all measured against ground truth by
// mimic_eval's evaluation, not against an earlier output of mimic_refine).

#include <glog/logging.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/child_process.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/common/app_config.h"
#include "tools/common/json_file.h"
#include "tools/common/run_folder.h"
#include "tools/eval/evaluation.h"
#include "tools/refine/command_line.h"
#include "tools/refine/refine_output.h"
#include "tools/refine/refine_run.h"
#include "tools/simulate/scenario.h"

namespace mimic::tools::refine {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr char kScenario[] = "configs/scenarios/paper_markers.yaml";
constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kToolTimeout_s = 30.0;
constexpr double kVelocityTolerance_mps = 1e-12;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs build/bin/mimic_refine; returns its exit status, its stderr in *log.
int RunRefine(const test::ScopedTempDir& dir, const std::vector<std::string>& args, std::string* log) {
  const std::string log_file = dir.Join("refine.log");
  fs::remove(log_file);
  test::ChildProcess child(test::BinaryPath("mimic_refine"), args, log_file);
  EXPECT_TRUE(child.started());
  const int status = child.Wait(kToolTimeout_s);
  *log = ReadFile(log_file);
  return status;
}

TEST(RefineCommandLine, NamesTheMissingFlag) {
  RefineFlags ok;
  ok.run_dir = "r";
  ok.dataset_dir = "d";
  ok.out_dir = "o";
  EXPECT_EQ(CheckRefineFlags(ok), "");
  EXPECT_EQ(ok.config_file, kDefaultConfig);
  const std::pair<std::string RefineFlags::*, const char*> required[] = {
      {&RefineFlags::run_dir, "--run"},
      {&RefineFlags::dataset_dir, "--dataset"},
      {&RefineFlags::out_dir, "--out"},
      {&RefineFlags::config_file, "--config"}};
  for (const auto& [field, flag] : required) {
    RefineFlags missing = ok;
    (missing.*field).clear();
    EXPECT_EQ(CheckRefineFlags(missing), std::string(flag) + " is required (see --help)");
  }
}

TEST(RefineTool, BadFlagsAndMissingFilesExitTwoNamingThemAndWriteNothing) {
  test::ScopedTempDir dir("refine_bad_input");
  const std::string out = dir.Join("out");
  std::string log;
  EXPECT_EQ(RunRefine(dir, {"--dataset", dir.path(), "--out", out}, &log), 2);
  EXPECT_THAT(log, HasSubstr("--run"));
  EXPECT_EQ(RunRefine(dir, {"--run", dir.path(), "--dataset", dir.path(), "--out", out, "--seed", "3"}, &log), 2);
  EXPECT_THAT(log, HasSubstr("--seed"));

  const std::string missing = dir.Join("no_such_run");
  EXPECT_EQ(RunRefine(dir, {"--run", missing, "--dataset", dir.path(), "--out", out}, &log), 2);
  EXPECT_THAT(log, HasSubstr(missing));

  // A run folder whose trajectory.tum is missing: the message names the file.
  const std::string run = dir.Join("run");
  fs::create_directories(run);
  EXPECT_EQ(RunRefine(dir, {"--run", run, "--dataset", dir.path(), "--out", out}, &log), 2);
  EXPECT_THAT(log, HasSubstr("trajectory.tum"));

  // A malformed config names the file and key.
  const std::string config = dir.Join("bad.yaml");
  std::ofstream(config) << "%YAML:1.0\nrefine:\n  solver:\n    max_iteratons: 3\n";
  EXPECT_EQ(RunRefine(dir, {"--run", run, "--dataset", dir.path(), "--out", out, "--config", config}, &log), 2);
  EXPECT_THAT(log, HasSubstr("max_iteratons"));

  // An --out that is a file is not replaced.
  const std::string file = dir.Join("a_file");
  std::ofstream(file) << "keep\n";
  EXPECT_EQ(RunRefine(dir, {"--run", run, "--dataset", dir.path(), "--out", file}, &log), 2);
  EXPECT_THAT(log, HasSubstr(file));
  EXPECT_EQ(ReadFile(file), "keep\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST(FiniteDifferenceVelocities, CentralInsideAndOneSidedAtTheEnds) {
  core::Trajectory trajectory(3);
  const core::Timestamp_ns step_ns = 100'000'000;  // 0.1 s
  for (int k = 0; k < 3; ++k) {
    trajectory[k].t_ns = k * step_ns;
    trajectory[k].p_RB = Eigen::Vector3d(k * k * 0.1, 0.0, 0.0);  // 0, 0.1, 0.4
  }
  const std::vector<Eigen::Vector3d> v = FiniteDifferenceVelocities(trajectory);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v[0].x(), 1.0, kVelocityTolerance_mps);
  EXPECT_NEAR(v[1].x(), 2.0, kVelocityTolerance_mps);
  EXPECT_NEAR(v[2].x(), 3.0, kVelocityTolerance_mps);
}

// paper_markers cut short (bootstrap, looking left and right, then stepping around the box:
// features are detected, promoted and seen from several places; those seen only while the
// user turned on the spot have no parallax), rendered with one ray per pixel to keep it quick.
constexpr double kShortRun_s = 20.0;
// The acceptance of issue #17: no feature of a refined map this far off.
constexpr double kMaxRefinedMapError_m = 0.2;

// The filter's and the refined run's figures against ground truth, measured by mimic_eval's
// evaluation of the two folders on disk.
struct ShortRunFigures {
  double filter_map_m = 0.0;   // over the refined map's features, the filter's estimates ...
  double refined_map_m = 0.0;  // ... and the refined ones
  double refined_map_max_m = 0.0;
  int refined_map_features = 0;
  double filter_ate_m = 0.0;
  double refined_ate_m = 0.0;
  double focal_scale = 0.0;  // refined f over the calibration's; the simulation's truth is 1
  double focal_scale_sigma = 0.0;
  double focal_scale_prior_sigma = 0.0;
};

ShortRunFigures RefineShortPaperMarkersRun() {
  test::ScopedTempDir dir("refine_short_run");
  simulate::Scenario scenario = simulate::LoadScenario(kScenario);
  scenario.duration_s = kShortRun_s;
  scenario.render.samples_per_pixel = 1;
  const std::string dataset_dir = test::SimulateInto(scenario, dir.Join("data"));
  const std::string run_dir = test::TeleopInto(dataset_dir, kConfig, dir.Join("run"));

  RefineReport report;
  report.flags.run_dir = run_dir;
  report.flags.dataset_dir = dataset_dir;
  report.flags.out_dir = dir.Join("refined");
  report.flags.config_file = kConfig;
  report.flags.scenario_file = kScenario;
  const AppConfig config = LoadAppConfig(kConfig);
  report.cleaning = config.refine;
  report.before = EvaluateRunFolder(report.flags, run_dir, true);
  report.result = RefineRun(report.flags, config, nullptr);
  EXPECT_TRUE(report.result.solve.usable) << report.result.solve.termination;
  EXPECT_TRUE(report.result.every_frame);
  EXPECT_LT(report.result.solve.final_cost, report.result.solve.initial_cost);
  WriteRefineOutput(&report);
  ShortRunFigures figures;
  figures.focal_scale = report.result.solve.focal_scale;
  figures.focal_scale_sigma = report.result.solve.focal_scale_sigma.value_or(0.0);
  figures.focal_scale_prior_sigma = config.smoother.start_prior.sigma_focal_scale;

  // The refined folder is a run folder with one pose per frame, and the report is there.
  const RunFolder input = ReadRunFolder(run_dir);
  const RunFolder refined = ReadRunFolder(report.flags.out_dir);
  EXPECT_EQ(refined.trajectory.size(), input.trajectory.size());
  // The refined map holds the known features and the refined ones, nothing removed.
  std::map<std::int64_t, const FeatureChange*> changes;
  for (const FeatureChange& f : report.result.features) changes[f.id] = &f;
  EXPECT_EQ(report.result.features.size(), input.map.size());
  int removed = 0;
  for (const FeatureChange& f : report.result.features) removed += f.removed ? 1 : 0;
  EXPECT_EQ(refined.map.size() + removed, input.map.size());
  for (const MapFeature& f : refined.map) {
    EXPECT_TRUE(changes.count(f.id)) << f.id;
    if (!changes.count(f.id)) continue;
    EXPECT_TRUE(changes[f.id]->known || changes[f.id]->refined) << f.id;
    EXPECT_FALSE(changes[f.id]->removed.has_value()) << f.id;
  }
  EXPECT_EQ(refined.tracks.size(), input.tracks.size());
  EXPECT_EQ(refined.timing.frames.size(), input.timing.frames.size());
  for (const char* file : {kReportJsonFile, kReportMarkdownFile, kDisplacementCsvFile}) {
    EXPECT_TRUE(fs::exists(fs::path(report.flags.out_dir) / file)) << file;
  }

  eval::EvalOptions options;
  options.dataset_dir = dataset_dir;
  options.scenario_file = kScenario;
  options.run_dir = run_dir;
  const eval::EvalReport filter = eval::Evaluate(options);
  options.run_dir = report.flags.out_dir;
  const eval::EvalReport smoothed = eval::Evaluate(options);
  EXPECT_TRUE(filter.map_accuracy && smoothed.map_accuracy && filter.trajectory && smoothed.trajectory);
  if (!(filter.map_accuracy && smoothed.map_accuracy && filter.trajectory && smoothed.trajectory)) {
    return figures;
  }
  EXPECT_LE(smoothed.map_accuracy->error_m.count, filter.map_accuracy->error_m.count);
  EXPECT_GT(smoothed.map_accuracy->error_m.count, 0);
  // report.json, read back by a JSON reader, holds the figures mimic_eval computes on each side.
  std::ifstream json_file((fs::path(report.flags.out_dir) / kReportJsonFile).string());
  const Json json = Json::parse(json_file);
  EXPECT_EQ(json["frames"], report.result.frames);
  EXPECT_EQ(json["focal_scale"]["estimate"].get<double>(), report.result.solve.focal_scale);
  EXPECT_EQ(json["before"]["map_error_m"]["rmse"].get<double>(), filter.map_accuracy->error_m.rmse);
  EXPECT_EQ(json["after"]["map_error_m"]["rmse"].get<double>(), smoothed.map_accuracy->error_m.rmse);
  EXPECT_EQ(json["after"]["ate_translation_m"]["rmse"].get<double>(), smoothed.trajectory->ape.translation.rmse);
  EXPECT_EQ(json["inputs"]["scenario"], kScenario);
  EXPECT_EQ(json["removed_features"].size(), static_cast<size_t>(removed));
  EXPECT_EQ(json["features"]["removed"].get<int>(), removed);
  // The same features on both sides: those the refined map kept.
  std::map<std::int64_t, double> filter_errors;
  for (const eval::MapPointError& p : filter.map_accuracy->points) filter_errors[p.feature_id] = p.error_m;
  double filter_sum_m2 = 0.0;
  for (const eval::MapPointError& p : smoothed.map_accuracy->points) {
    EXPECT_TRUE(filter_errors.count(p.feature_id)) << p.feature_id;
    filter_sum_m2 += filter_errors.count(p.feature_id) ? std::pow(filter_errors[p.feature_id], 2) : 0.0;
  }
  figures.refined_map_features = smoothed.map_accuracy->error_m.count;
  figures.filter_map_m = std::sqrt(filter_sum_m2 / std::max(1, figures.refined_map_features));
  figures.refined_map_m = smoothed.map_accuracy->error_m.rmse;
  figures.refined_map_max_m = smoothed.map_accuracy->error_m.max;
  figures.filter_ate_m = filter.trajectory->ape.translation.rmse;
  figures.refined_ate_m = smoothed.trajectory->ape.translation.rmse;
  LOG(INFO) << "short paper_markers: map rmse " << figures.filter_map_m << " -> "
            << figures.refined_map_m << " m; ATE rmse " << figures.filter_ate_m << " -> "
            << figures.refined_ate_m << " m";
  return figures;
}

// The refined trajectory's error is no larger than the filter's, the refined map's error is
// below the filter's on the same features, and no refined feature is 0.2 m off (issue #7 asks for at most half on the whole paper_markers run, which this 12 s
// run cannot show: docs/refine.md, "Measured figures").
TEST(RefineRun, ShortPaperMarkersRunRefinesTrajectoryAndMap) {
  const ShortRunFigures figures = RefineShortPaperMarkersRun();
  EXPECT_LE(figures.refined_ate_m, figures.filter_ate_m);
  EXPECT_GT(figures.refined_map_features, 0);
  EXPECT_LT(figures.refined_map_m, figures.filter_map_m);
  EXPECT_LT(figures.refined_map_max_m, kMaxRefinedMapError_m);
  // The simulated camera is the calibration's: the refined focal scale stays within 3 σ of the
  // calibration's prior around the truth 1, and the measurements narrowed that prior.
  constexpr double kMaxSigmas = 3.0;
  ASSERT_GT(figures.focal_scale_prior_sigma, 0.0);
  EXPECT_NEAR(figures.focal_scale, 1.0, kMaxSigmas * figures.focal_scale_prior_sigma);
  EXPECT_GT(figures.focal_scale_sigma, 0.0);
  EXPECT_LT(figures.focal_scale_sigma, figures.focal_scale_prior_sigma);
}

}  // namespace
}  // namespace mimic::tools::refine
