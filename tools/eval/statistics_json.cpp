#include "tools/eval/statistics_json.h"

namespace mimic::tools::eval {

void WriteStatistics(JsonWriter& json, const std::string& key, const ErrorStatistics& s) {
  json.Key(key);
  json.BeginObject();
  json.Field("count", s.count);
  json.Field("rmse", s.rmse);
  json.Field("mean", s.mean);
  json.Field("median", s.median);
  json.Field("std", s.std);
  json.Field("min", s.min);
  json.Field("max", s.max);
  json.EndObject();
}

}  // namespace mimic::tools::eval
