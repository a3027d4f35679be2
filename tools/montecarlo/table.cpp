#include "tools/montecarlo/table.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

namespace mimic::tools::montecarlo {

namespace {

struct Column {
  std::string name;  // with its unit
  std::function<std::optional<double>(const RunFigures&)> value;
  int decimals;
};

std::vector<Column> Columns() {
  return {
      {"marker_max_m", [](const RunFigures& r) { return r.marker_max_m; }, 3},
      {"ate_rmse_m", [](const RunFigures& r) { return r.ate_rmse_m; }, 3},
      {"ate_max_m", [](const RunFigures& r) { return r.ate_max_m; }, 3},
      {"map_rmse_m", [](const RunFigures& r) { return r.map_rmse_m; }, 3},
      {"map_median_m", [](const RunFigures& r) { return r.map_median_m; }, 3},
      {"map_p90_m", [](const RunFigures& r) { return r.map_p90_m; }, 3},
      {"map_max_m", [](const RunFigures& r) { return r.map_max_m; }, 3},
      {"position_nees_mean", [](const RunFigures& r) { return r.position_nees_mean; }, 2},
      {"lost_frames",
       [](const RunFigures& r) {
         return r.lost_frames ? std::optional<double>(*r.lost_frames) : std::nullopt;
       },
       0},
      {"frame_p50_ms", [](const RunFigures& r) { return r.frame_p50_ms; }, 3},
      {"frame_p99_ms", [](const RunFigures& r) { return r.frame_p99_ms; }, 3},
  };
}

std::string Format(std::optional<double> v, int decimals, const std::string& missing) {
  if (!v) return missing;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, *v);
  return buffer;
}

std::string OverName(double outlier_m) {
  std::ostringstream s;
  s << "features_over_" << outlier_m << "_m";
  return s.str();
}

// "n of N" for one run (N the features scored against the scene).
std::string OverCell(const RunFigures& r) {
  if (r.map_errors_m.empty()) return "-";
  return std::to_string(r.features_over) + " of " + std::to_string(r.map_errors_m.size());
}

// The runs of each (config, stage), in the order first seen.
std::vector<std::pair<std::string, std::vector<const RunFigures*>>> Groups(const std::vector<RunFigures>& runs) {
  std::vector<std::pair<std::string, std::vector<const RunFigures*>>> groups;
  for (const RunFigures& r : runs) {
    const std::string key = r.config + " " + StageName(r.stage);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == key; });
    if (it == groups.end()) {
      groups.push_back({key, {}});
      it = groups.end() - 1;
    }
    it->second.push_back(&r);
  }
  return groups;
}

struct Aggregate {
  std::optional<double> median;
  std::optional<double> worst;
};

Aggregate Over(const std::vector<const RunFigures*>& runs, const Column& c) {
  std::vector<double> values;
  for (const RunFigures* r : runs) {
    if (const auto v = c.value(*r)) values.push_back(*v);
  }
  if (values.empty()) return {};
  return {Quantile(values, 0.5), *std::max_element(values.begin(), values.end())};
}

// Over the set: the features over the threshold of all scored, and the runs that failed.
struct SetCounts {
  int over = 0;
  int scored = 0;
  int failed = 0;
};
SetCounts CountsOf(const std::vector<const RunFigures*>& runs) {
  SetCounts c;
  for (const RunFigures* r : runs) {
    c.over += r->features_over;
    c.scored += static_cast<int>(r->map_errors_m.size());
    if (!r->failure.empty()) ++c.failed;
  }
  return c;
}

std::string Percent(int n, int of) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f %%", of > 0 ? 100.0 * n / of : 0.0);
  return buffer;
}

}  // namespace

std::string MarkdownTable(const std::vector<RunFigures>& runs, double outlier_m, const std::string& title) {
  const std::vector<Column> columns = Columns();
  std::ostringstream md;
  md << title << "\n\n## Over the set\n\n| config | stage | runs | failed | " << OverName(outlier_m)
     << " (all runs) |";
  for (const Column& c : columns) md << " " << c.name << " median / worst |";
  md << "\n|---|---|---|---|---|";
  for (size_t i = 0; i < columns.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [key, group] : Groups(runs)) {
    const SetCounts counts = CountsOf(group);
    md << "| " << group.front()->config << " | " << StageName(group.front()->stage) << " | " << group.size()
       << " | " << counts.failed << " | " << counts.over << " of " << counts.scored << " ("
       << Percent(counts.over, counts.scored) << ") |";
    for (const Column& c : columns) {
      const Aggregate a = Over(group, c);
      md << " " << Format(a.median, c.decimals, "-") << " / " << Format(a.worst, c.decimals, "-") << " |";
    }
    md << "\n";
  }
  md << "\n## Per run\n\n| config | scene | stage | " << OverName(outlier_m) << " |";
  for (const Column& c : columns) md << " " << c.name << " |";
  md << " failure or note |\n|---|---|---|---|";
  for (size_t i = 0; i < columns.size(); ++i) md << "---|";
  md << "---|\n";
  for (const RunFigures& r : runs) {
    md << "| " << r.config << " | " << r.scene << " | " << StageName(r.stage) << " | " << OverCell(r) << " |";
    for (const Column& c : columns) md << " " << Format(c.value(r), c.decimals, "-") << " |";
    md << " " << (r.failure.empty() ? r.note : r.failure) << " |\n";
  }
  return md.str();
}

std::string CsvTable(const std::vector<RunFigures>& runs, double outlier_m) {
  const std::vector<Column> columns = Columns();
  std::ostringstream csv;
  csv << "config,scene,stage,features_scored," << OverName(outlier_m);
  for (const Column& c : columns) csv << "," << c.name;
  csv << ",failure,note\n";
  const auto cell = [](std::optional<double> v) { return Format(v, 9, ""); };
  for (const RunFigures& r : runs) {
    csv << r.config << "," << r.scene << "," << StageName(r.stage) << "," << r.map_errors_m.size() << ","
        << r.features_over;
    for (const Column& c : columns) csv << "," << cell(c.value(r));
    std::string failure = r.failure;
    std::replace(failure.begin(), failure.end(), ',', ';');
    csv << "," << failure << "," << r.note << "\n";
  }
  // The set's rows: scene "median" and "worst", features summed.
  for (const auto& [key, group] : Groups(runs)) {
    const SetCounts counts = CountsOf(group);
    for (const bool worst : {false, true}) {
      csv << group.front()->config << "," << (worst ? "worst" : "median") << "," << StageName(group.front()->stage)
          << "," << counts.scored << "," << counts.over;
      for (const Column& c : columns) {
        const Aggregate a = Over(group, c);
        csv << "," << cell(worst ? a.worst : a.median);
      }
      csv << "," << counts.failed << " failed,\n";
    }
  }
  return csv.str();
}

}  // namespace mimic::tools::montecarlo
