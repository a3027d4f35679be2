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
// Every row of the table at `path`, each with `columns` fields, parsed by `parse`.
template <typename Row, typename Parse>
std::vector<Row> ReadRows(const std::string& path, int columns, const Parse& parse) {
  core::TableReader reader(path, ',');
  std::vector<Row> rows;
  while (reader.Next()) {
    RequireColumns(reader, columns);
    rows.push_back(parse(reader));
  }
  return rows;
}
}  // namespace

std::vector<RecordedArrival> ReadArrivalCsv(const std::string& path) {
  return ReadRows<RecordedArrival>(path, kArrivalColumns, [](const core::TableReader& reader) {
    return RecordedArrival{reader.Int64(0), reader.Int64(1), NonNegative(reader, 2, "sequence")};
  });
}

std::vector<SendRecord> ReadSendCsv(const std::string& path) {
  return ReadRows<SendRecord>(path, kSendColumns, [](const core::TableReader& reader) {
    return SendRecord{reader.Int64(0), NonNegative(reader, 1, "horizon"),
                      static_cast<int>(NonNegative(reader, 2, "ahead_samples"))};
  });
}

}  // namespace mimic::tools::teleop
