#pragma once
// What mimic_eval's flags need beyond gflags (tools/common/flags.h parses and checks them).

#include <string>
#include <vector>

namespace mimic::tools::eval {

// "1,2,5" -> {1, 2, 5}; throws core::Error naming `flag` on an empty item or a non-number.
std::vector<double> ParseNumberList(const std::string& text, const std::string& flag);

}  // namespace mimic::tools::eval
