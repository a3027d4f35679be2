#pragma once
// mimic's JSON files (summary.json in a run folder, report.json of mimic_eval and
// mimic_refine): nlohmann-json documents, written in one way.

#include <string>

#include <nlohmann/json.hpp>

namespace mimic::tools {

// A JSON document whose object keys stay in the order they were added.
using Json = nlohmann::ordered_json;

// Writes `document` to `path`, indented two spaces, through a temporary file renamed into
// place (core::AtomicFileWriter); throws core::Error naming the file. A double that holds an
// integer is written as one ("1900", not "1900.0", as these files always had it); NaN and the
// infinities, which JSON cannot hold, as null; invalid UTF-8 in a string as U+FFFD.
void WriteJsonFile(const std::string& path, Json document);

// Parses the JSON file at `path`; throws core::Error naming the file (and the byte where the
// text stops being JSON).
Json ReadJsonFile(const std::string& path);

}  // namespace mimic::tools
