#pragma once
// The figures of one Monte-Carlo run (one scene, one config, the filter's or the refined
// estimate), read from the files scripts/montecarlo.sh leaves in the run's folder:
// eval/report.json and eval_refined/report.json (mimic_eval, docs/eval.md), run/summary.json
// and run/timing.csv (mimic_teleop, docs/run-folder.md), and `status` (the script's note of a
// failed stage).

#include <optional>
#include <string>
#include <vector>

namespace mimic::tools::montecarlo {

enum class Stage { kFilter, kRefined };
const char* StageName(Stage stage);

struct RunFigures {
  std::string config;  // the config file's name without .yaml
  std::string scene;   // e.g. random_3, paper_markers_1
  Stage stage = Stage::kFilter;
  std::string failure;  // empty when every stage the row needs ran
  // For a refined row whose solver did not converge (mimic_refine's report.json `solver`), its
  // termination and iterations: the refined estimate may then be the filter's unchanged.
  std::string note;
  std::optional<double> marker_max_m;  // Table II's largest horizontal error (scenes with markers)
  std::optional<double> ate_rmse_m;
  std::optional<double> ate_max_m;
  // The map's non-known features against the scene (mimic_eval --scenario).
  std::vector<double> map_errors_m;
  std::optional<double> map_rmse_m;
  std::optional<double> map_median_m;
  std::optional<double> map_p90_m;
  std::optional<double> map_max_m;
  int features_over = 0;  // map errors above the outlier threshold
  std::optional<double> position_nees_mean;  // the filter's (the refined run has no covariance)
  std::optional<int> lost_frames;            // the filter's run
  std::optional<double> frame_p50_ms;        // the filter's per-frame time (timing.csv total_ms)
  std::optional<double> frame_p99_ms;
};

// The q-quantile (0..1) by linear interpolation between order statistics (numpy's default);
// nullopt for no values.
std::optional<double> Quantile(std::vector<double> values, double q);

// Reads the rows of the run folder `dir` (both stages); a missing or unreadable file leaves its
// figures empty and names the file in `failure`, unless `status` already says which stage
// failed. `outlier_m` is the map error counted in features_over.
std::vector<RunFigures> ReadRun(const std::string& dir, const std::string& config, const std::string& scene,
                                double outlier_m);

}  // namespace mimic::tools::montecarlo
