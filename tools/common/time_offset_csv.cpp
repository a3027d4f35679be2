#include "tools/common/time_offset_csv.h"

#include <fstream>

#include "core/number_format.h"
#include "core/text_table.h"

namespace mimic::tools {

void WriteTimeOffsetCsv(const std::string& path, const std::vector<TimeOffsetRow>& rows) {
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << "#timestamp [ns],t_d [s],sigma_t_d [s]\n";
  for (const TimeOffsetRow& r : rows) {
    out << r.t_ns << ',' << core::FormatExact(r.t_d_s) << ',' << core::FormatExact(r.sigma_s) << '\n';
  }
  writer.Commit();
}

}  // namespace mimic::tools
