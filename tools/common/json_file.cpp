#include "tools/common/json_file.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/text_table.h"

namespace mimic::tools {

namespace {

constexpr int kIndent = 2;
// Integers up to 2^53 are exact in a double; beyond, an integral double is written as a double.
constexpr double kLargestExactInteger = 9007199254740992.0;

void IntegralDoublesAsIntegers(Json* value) {
  if (value->is_number_float()) {
    const double x = value->get<double>();
    if (std::isfinite(x) && std::floor(x) == x && std::abs(x) <= kLargestExactInteger) {
      *value = static_cast<std::int64_t>(x);
    }
    return;
  }
  for (Json& element : *value) {
    if (element.is_structured() || element.is_number_float()) IntegralDoublesAsIntegers(&element);
  }
}

}  // namespace

void WriteJsonFile(const std::string& path, Json document) {
  IntegralDoublesAsIntegers(&document);
  core::AtomicFileWriter writer(path);
  writer.stream() << document.dump(kIndent, ' ', /*ensure_ascii=*/false,
                                   Json::error_handler_t::replace)
                  << '\n';
  writer.Commit();
}

Json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) core::ThrowFileError(path, "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return Json::parse(text.str());
  } catch (const Json::parse_error& e) {
    core::ThrowFileError(path, std::string("not JSON: ") + e.what());
  }
}

}  // namespace mimic::tools
