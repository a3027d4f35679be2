#pragma once
// The smoother's two files in a run folder (docs/run-folder.md), written when mimic_teleop ran
// with --smoother:
//   consistency.csv  one row per keyframe the smoother settled: the consistency monitor's
//                    statistics, bounds and verdict
//   smoother.csv     one row per window solve: its keyframe, time, iterations, queue length

#include <string>
#include <vector>

#include "backend/smoother/background_smoother.h"
#include "backend/smoother/consistency_monitor.h"

namespace mimic::tools {

void WriteConsistencyCsv(const std::string& path,
                         const std::vector<backend::smoother::ConsistencyReport>& reports);
void WriteSmootherCsv(const std::string& path,
                      const std::vector<backend::smoother::SmootherUpdate>& updates);

}  // namespace mimic::tools
