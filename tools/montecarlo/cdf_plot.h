#pragma once
// The CDF of map-point error over the whole set, one curve per config and stage: the fraction
// of all non-known mapped features whose error is at most x.

#include <string>
#include <vector>

#include "tools/montecarlo/run_figures.h"

namespace mimic::tools::montecarlo {

// Writes the PNG; throws core::Error naming the file when it cannot be written.
void PlotMapErrorCdf(const std::vector<RunFigures>& runs, const std::string& path);

}  // namespace mimic::tools::montecarlo
