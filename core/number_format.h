#pragma once
// Numbers written to mimic's text files: the shortest decimal text that reads back as the
// very same double, so that a dataset written and re-read compares equal bit for bit.

#include <string>

namespace mimic::core {

// Shortest round-trip text ("0.1", "9.0874956666666655", "1e-300"); "nan"/"inf" as is.
std::string FormatExact(double value);

// FormatExact, plus ".0" where the text would otherwise look like an integer, because
// cv::FileStorage types "20" as an int and "20.0" as a real, and EuRoC readers expect reals.
std::string FormatYamlReal(double value);

}  // namespace mimic::core
