#include "tools/montecarlo/cdf_plot.h"

#include <algorithm>
#include <map>

#include "tools/eval/plot_canvas.h"

namespace mimic::tools::montecarlo {

namespace {

// One colour per config (BGR), the refined stage drawn thinner in the same colour.
const cv::Scalar kPalette[] = {{200, 90, 20}, {30, 30, 220}, {40, 160, 40}, {0, 140, 255},
                               {160, 40, 160}, {120, 120, 0}, {60, 60, 60}};
constexpr int kFilterThickness_px = 2;
constexpr int kRefinedThickness_px = 1;

}  // namespace

void PlotMapErrorCdf(const std::vector<RunFigures>& runs, const std::string& path) {
  eval::Plot plot("map-point error over the set (CDF)", "error [m]", "fraction of mapped features");
  std::vector<std::string> configs;
  std::map<std::pair<std::string, Stage>, std::vector<double>> errors;
  for (const RunFigures& r : runs) {
    if (std::find(configs.begin(), configs.end(), r.config) == configs.end()) configs.push_back(r.config);
    auto& e = errors[{r.config, r.stage}];
    e.insert(e.end(), r.map_errors_m.begin(), r.map_errors_m.end());
  }
  for (size_t i = 0; i < configs.size(); ++i) {
    for (const Stage stage : {Stage::kFilter, Stage::kRefined}) {
      std::vector<double> e = errors[{configs[i], stage}];
      if (e.empty()) continue;
      std::sort(e.begin(), e.end());
      // A step curve: at each error the fraction jumps by 1/n.
      std::vector<double> x{0.0}, y{0.0};
      for (size_t k = 0; k < e.size(); ++k) {
        x.push_back(e[k]);
        y.push_back(static_cast<double>(k) / e.size());
        x.push_back(e[k]);
        y.push_back(static_cast<double>(k + 1) / e.size());
      }
      plot.AddLine(x, y, kPalette[i % std::size(kPalette)],
                   configs[i] + " " + StageName(stage) + " (" + std::to_string(e.size()) + " features)",
                   stage == Stage::kFilter ? kFilterThickness_px : kRefinedThickness_px);
    }
  }
  plot.AddHorizontalLine(1.0, eval::plot_colors::kBound, "all features");
  plot.Save(path);
}

}  // namespace mimic::tools::montecarlo
