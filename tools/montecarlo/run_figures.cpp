#include "tools/montecarlo/run_figures.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mimic::tools::montecarlo {

namespace {

using nlohmann::json;
using nlohmann::literals::operator""_json_pointer;

constexpr double kMedian = 0.5;
constexpr double kP90 = 0.9;
constexpr double kP99 = 0.99;

// The parsed file, or nullopt (with `why` set) when it is missing or not JSON.
std::optional<json> ReadJson(const std::string& path, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    *why = path + ": missing";
    return std::nullopt;
  }
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    *why = path + ": " + e.what();
    return std::nullopt;
  }
}

// The number at a path of keys, or nullopt.
std::optional<double> Number(const json& j, std::initializer_list<const char*> path) {
  const json* node = &j;
  for (const char* key : path) {
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

// mimic_eval's report: Table II, the trajectory, the map and the NEES.
void ReadReport(const json& report, double outlier_m, RunFigures* f) {
  if (report.contains("markers") && report["markers"].is_object()) {
    const json& rows = report["markers"]["rows"];
    if (rows.is_array() && !rows.empty()) f->marker_max_m = Number(report, {"markers", "horizontal_error_m", "max"});
  }
  f->ate_rmse_m = Number(report, {"trajectory", "ape", "translation_m", "rmse"});
  f->ate_max_m = Number(report, {"trajectory", "ape", "translation_m", "max"});
  if (report.contains("map_accuracy") && report["map_accuracy"].contains("per_feature")) {
    for (const json& feature : report["map_accuracy"]["per_feature"]) {
      if (feature.contains("error_m") && feature["error_m"].is_number()) {
        f->map_errors_m.push_back(feature["error_m"].get<double>());
      }
    }
  }
  if (!f->map_errors_m.empty()) {
    f->map_rmse_m = Number(report, {"map_accuracy", "error_m", "rmse"});
    f->map_median_m = Quantile(f->map_errors_m, kMedian);
    f->map_p90_m = Quantile(f->map_errors_m, kP90);
    f->map_max_m = *std::max_element(f->map_errors_m.begin(), f->map_errors_m.end());
    f->features_over = static_cast<int>(
        std::count_if(f->map_errors_m.begin(), f->map_errors_m.end(), [&](double e) { return e > outlier_m; }));
  }
  f->position_nees_mean = Number(report, {"consistency", "position_nees", "mean"});
}

// The total_ms column of timing.csv (header line starting with '#').
std::optional<std::vector<double>> ReadFrameTimes(const std::string& path, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    *why = path + ": missing";
    return std::nullopt;
  }
  std::string line;
  if (!std::getline(in, line)) {
    *why = path + ": empty";
    return std::nullopt;
  }
  std::vector<std::string> header;
  std::stringstream hs(line.substr(line.rfind('#', 0) == 0 ? 1 : 0));
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  const auto column = std::find(header.begin(), header.end(), "total_ms");
  if (column == header.end()) {
    *why = path + ": no total_ms column";
    return std::nullopt;
  }
  const size_t index = static_cast<size_t>(column - header.begin());
  std::vector<double> times;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (size_t i = 0; i <= index && std::getline(ls, cell, ','); ++i) {
    }
    try {
      times.push_back(std::stod(cell));
    } catch (const std::exception&) {
      *why = path + ": a row without a number in total_ms: " + line;
      return std::nullopt;
    }
  }
  return times;
}

std::string ReadStatus(const std::string& dir) {
  std::ifstream in(dir + "/status");
  std::string status;
  std::getline(in, status);
  return status == "ok" ? "" : status;
}

}  // namespace

const char* StageName(Stage stage) { return stage == Stage::kFilter ? "filter" : "refined"; }

std::optional<double> Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(position));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (position - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::vector<RunFigures> ReadRun(const std::string& dir, const std::string& config, const std::string& scene,
                                double outlier_m) {
  const std::string status = ReadStatus(dir);
  RunFigures filter;
  filter.config = config;
  filter.scene = scene;
  RunFigures refined = filter;
  refined.stage = Stage::kRefined;
  std::string why;
  if (const auto report = ReadJson(dir + "/eval/report.json", &why)) {
    ReadReport(*report, outlier_m, &filter);
  } else {
    filter.failure = why;
  }
  if (const auto summary = ReadJson(dir + "/run/summary.json", &why)) {
    if (const auto lost = Number(*summary, {"lost_frames"})) filter.lost_frames = static_cast<int>(*lost);
  } else if (filter.failure.empty()) {
    filter.failure = why;
  }
  if (const auto times = ReadFrameTimes(dir + "/run/timing.csv", &why)) {
    filter.frame_p50_ms = Quantile(*times, kMedian);
    filter.frame_p99_ms = Quantile(*times, kP99);
  } else if (filter.failure.empty()) {
    filter.failure = why;
  }
  if (const auto report = ReadJson(dir + "/eval_refined/report.json", &why)) {
    ReadReport(*report, outlier_m, &refined);
  } else {
    refined.failure = why;
  }
  if (const auto report = ReadJson(dir + "/refine/report.json", &why)) {
    const std::string termination = report->value("/solver/termination"_json_pointer, std::string());
    if (!termination.empty() && termination != "CONVERGENCE") {
      const auto iterations = Number(*report, {"solver", "iterations"});
      refined.note = "refine: " + termination + " after " + std::to_string(iterations ? static_cast<int>(*iterations) : 0) +
                     " iterations";
    }
  }
  // The script's note names the stage that failed, which says more than a missing file.
  if (!status.empty()) {
    if (!filter.failure.empty()) filter.failure = status;
    if (!refined.failure.empty()) refined.failure = status;
  }
  return {filter, refined};
}

}  // namespace mimic::tools::montecarlo
