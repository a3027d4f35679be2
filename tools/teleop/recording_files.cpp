#include "tools/teleop/recording_files.h"

#include "core/text_table.h"

namespace mimic::tools::teleop {

namespace {
constexpr int kArrivalColumns = 3;
constexpr int kSendColumns = 3;

void RequireColumns(const core::TableReader& reader, int n) {
  if (reader.size() != n) {
    reader.Fail("has " + std::to_string(reader.size()) + " fields, expected " + std::to_string(n));
  }
}

std::int64_t NonNegative(const core::TableReader& reader, int column, const char* what) {
  const std::int64_t value = reader.Int64(column);
  if (value < 0) reader.Fail(std::string(what) + " " + std::to_string(value) + " is negative");
  return value;
}
}  // namespace

std::vector<RecordedArrival> ReadArrivalCsv(const std::string& path) {
  core::TableReader reader(path, ',');
  std::vector<RecordedArrival> rows;
  while (reader.Next()) {
    RequireColumns(reader, kArrivalColumns);
    RecordedArrival row;
    row.t_ns = reader.Int64(0);
    row.arrival_ns = reader.Int64(1);
    row.sequence = NonNegative(reader, 2, "sequence");
    rows.push_back(row);
  }
  return rows;
}

std::vector<SendRecord> ReadSendCsv(const std::string& path) {
  core::TableReader reader(path, ',');
  std::vector<SendRecord> rows;
  while (reader.Next()) {
    RequireColumns(reader, kSendColumns);
    SendRecord row;
    row.frame_t_ns = reader.Int64(0);
    row.horizon_ns = NonNegative(reader, 1, "horizon");
    row.ahead_samples = static_cast<int>(NonNegative(reader, 2, "ahead_samples"));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace mimic::tools::teleop
