#pragma once
// A scenario written back as a scenario file (the keys LoadScenario reads, docs/simulator.md),
// so a drawn scenario (random_scenario.h) can be kept with its dataset, read back and edited.
// Numbers are written with the digits that read back to the same double; angles in degrees
// as the file's keys are (so they read back to within a rounding of the conversion).

#include <string>

#include "tools/simulate/scenario.h"

namespace mimic::tools::simulate {

// The scenario's YAML text; `header` is written as comment lines at the top.
std::string ScenarioYaml(const Scenario& scenario, const std::string& header);

// Writes ScenarioYaml to `path`; throws core::Error naming the file when it cannot be written.
void WriteScenarioFile(const Scenario& scenario, const std::string& header, const std::string& path);

}  // namespace mimic::tools::simulate
