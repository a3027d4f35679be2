// mimic_montecarlo: the table and plots of a Monte-Carlo set (scripts/montecarlo.sh,
// docs/montecarlo.md) from its run folders.
//
//   mimic_montecarlo --runs DIR/runs --out DIR [--outlier_m 0.2] [--title TEXT]
//
// --runs holds CONFIG/SCENE/ folders (eval/, eval_refined/, run/, status). Writes
// montecarlo.md, montecarlo.csv and map_error_cdf.png into --out. Exit status 0 on success;
// 2 on bad input (a flag, no run folders), with a message naming it, and nothing written.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/error.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/montecarlo/cdf_plot.h"
#include "tools/montecarlo/run_figures.h"
#include "tools/montecarlo/table.h"

DEFINE_string(runs, "", "folder of CONFIG/SCENE/ run folders (scripts/montecarlo.sh's OUT/runs)");
DEFINE_string(out, "", "folder to write montecarlo.md, montecarlo.csv and map_error_cdf.png into");
DEFINE_double(outlier_m, 0.2, "map error [m] above which a feature counts as an outlier");
DEFINE_string(title, "# Monte-Carlo set", "markdown lines heading montecarlo.md");

namespace {

namespace fs = std::filesystem;

// Sub-folders sorted by name, with a trailing number compared as a number (random_2 before
// random_10).
std::vector<std::string> SortedFolders(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_directory()) names.push_back(entry.path().filename().string());
  }
  const auto split = [](const std::string& s) {
    const size_t digits = s.find_last_not_of("0123456789") + 1;
    const std::string number = s.substr(digits);
    return std::make_pair(s.substr(0, digits), number.empty() ? -1L : std::stol(number));
  };
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) { return split(a) < split(b); });
  return names;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw mimic::core::Error(path + ": cannot write");
}

int Run() {
  using mimic::tools::kExitBadInput;
  namespace mc = mimic::tools::montecarlo;
  if (FLAGS_runs.empty() || !fs::is_directory(FLAGS_runs)) {
    std::cerr << "--runs: required, a folder of CONFIG/SCENE/ run folders (got '" << FLAGS_runs << "')\n";
    return kExitBadInput;
  }
  if (FLAGS_out.empty()) {
    std::cerr << "--out: required (the folder to write the table and plots into)\n";
    return kExitBadInput;
  }
  if (!(FLAGS_outlier_m > 0.0)) {
    std::cerr << "--outlier_m: must be positive, got " << FLAGS_outlier_m << "\n";
    return kExitBadInput;
  }
  std::vector<mc::RunFigures> runs;
  for (const std::string& config : SortedFolders(FLAGS_runs)) {
    for (const std::string& scene : SortedFolders(FLAGS_runs + "/" + config)) {
      const std::vector<mc::RunFigures> rows =
          mc::ReadRun(FLAGS_runs + "/" + config + "/" + scene, config, scene, FLAGS_outlier_m);
      runs.insert(runs.end(), rows.begin(), rows.end());
    }
  }
  if (runs.empty()) {
    std::cerr << "--runs " << FLAGS_runs << ": no CONFIG/SCENE/ run folders in it\n";
    return kExitBadInput;
  }
  // Filter rows before refined rows within each config, scenes in order.
  std::stable_sort(runs.begin(), runs.end(), [](const mc::RunFigures& a, const mc::RunFigures& b) {
    return std::make_pair(a.config, a.stage) < std::make_pair(b.config, b.stage);
  });
  fs::create_directories(FLAGS_out);
  const std::string md = FLAGS_out + "/montecarlo.md";
  const std::string csv = FLAGS_out + "/montecarlo.csv";
  const std::string png = FLAGS_out + "/map_error_cdf.png";
  WriteText(md, mc::MarkdownTable(runs, FLAGS_outlier_m, FLAGS_title));
  WriteText(csv, mc::CsvTable(runs, FLAGS_outlier_m));
  mc::PlotMapErrorCdf(runs, png);
  LOG(INFO) << "wrote " << md << ", " << csv << " and " << png << " (" << runs.size() << " rows)";
  return mimic::tools::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto status = mimic::tools::ParseFlags(
          "mimic_montecarlo --runs DIR/runs --out DIR [--outlier_m 0.2] [--title TEXT]", &argc, &argv)) {
    return *status;
  }
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  return mimic::tools::RunWithExitStatus("mimic_montecarlo", Run);
}
