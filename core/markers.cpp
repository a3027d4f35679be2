#include "core/markers.h"

#include <cmath>
#include <limits>
#include <ostream>
#include <set>

#include "core/config.h"
#include "core/error.h"
#include "core/number_format.h"
#include "core/text_table.h"

namespace mimic::core {

namespace {

const char* const kEventsHeader = "#timestamp [ns],marker_id";
constexpr int kEventColumns = 2;
constexpr int kTimestampColumn = 0;
constexpr int kMarkerIdColumn = 1;
const char* const kMarkersKey = "markers";
const char* const kObjectsKey = "objects";
constexpr int kPositionSize = 3;

void CheckFinite(const std::string& path, const std::string& what, double value) {
  if (!std::isfinite(value)) ThrowFileError(path, what + " is not finite");
}

// Names are written between double quotes; these characters would need escapes.
bool IsPlainName(const std::string& name) {
  return !name.empty() && name.find_first_of("\"\\\n\r") == std::string::npos;
}

}  // namespace

const FloorMarker* MarkerMap::FindMarker(int id) const {
  for (const FloorMarker& marker : floor_markers) {
    if (marker.id == id) return &marker;
  }
  return nullptr;
}

std::vector<MarkerEvent> ReadMarkerEvents(const std::string& path) {
  TableReader reader(path, ',');
  std::vector<MarkerEvent> events;
  while (reader.Next()) {
    if (reader.size() != kEventColumns) {
      reader.Fail("row has " + std::to_string(reader.size()) + " fields, expected " +
                  std::to_string(kEventColumns));
    }
    MarkerEvent event;
    event.t_ns = reader.Int64(kTimestampColumn);
    const std::int64_t id = reader.Int64(kMarkerIdColumn);
    if (id < 0 || id > std::numeric_limits<int>::max()) {
      reader.Fail("marker id " + std::to_string(id) + " is out of range");
    }
    event.marker_id = static_cast<int>(id);
    if (!events.empty() && event.t_ns <= events.back().t_ns) {
      reader.Fail("timestamp " + std::to_string(event.t_ns) + " is not after the previous row's " +
                  std::to_string(events.back().t_ns) + " (timestamps must increase strictly)");
    }
    events.push_back(event);
  }
  return events;
}

void WriteMarkerEvents(const std::string& path, const std::vector<MarkerEvent>& events) {
  AtomicFileWriter writer(path);
  writer.stream() << kEventsHeader << "\n";
  for (const MarkerEvent& event : events) {
    writer.stream() << event.t_ns << "," << event.marker_id << "\n";
  }
  writer.Commit();
}

MarkerMap LoadMarkerMap(const std::string& path) {
  const ConfigFile file = ConfigFile::Open(path);
  const ConfigNode root = file.Root();
  MarkerMap map;
  if (root.Has(kMarkersKey)) {
    std::set<int> ids;
    for (const ConfigNode& node : root.Sequence(kMarkersKey)) {
      FloorMarker marker;
      marker.id = node.RequireInt("id", Range::AtLeast(0));
      marker.x_W_m = node.RequireDouble("x");
      marker.z_W_m = node.RequireDouble("z");
      if (!ids.insert(marker.id).second) {
        node.Fail("id", "marker id " + std::to_string(marker.id) + " appears twice");
      }
      map.floor_markers.push_back(marker);
    }
  }
  if (root.Has(kObjectsKey)) {
    std::set<std::string> names;
    for (const ConfigNode& node : root.Sequence(kObjectsKey)) {
      KnownObject object;
      object.name = node.RequireString("name");
      if (!IsPlainName(object.name))
        node.Fail("name", "must be non-empty, without quotes or backslashes");
      object.p_W_m = node.RequireVector("position", kPositionSize);
      if (!names.insert(object.name).second) {
        node.Fail("name", "object '" + object.name + "' appears twice");
      }
      map.objects.push_back(object);
    }
  }
  // markers.yaml is mimic's own file: a misspelt key must not silently drop a marker.
  file.CheckAllKeysUsed();
  return map;
}

namespace {

void WriteFloorMarkers(std::ostream& out, const std::string& path,
                       const std::vector<FloorMarker>& markers) {
  out << "# Floor markers: position on the floor plane in W [m].\n"
      << kMarkersKey << ":" << (markers.empty() ? " []" : "") << "\n";
  std::set<int> ids;
  for (const FloorMarker& marker : markers) {
    if (marker.id < 0)
      ThrowFileError(path, "marker id " + std::to_string(marker.id) + " is negative");
    if (!ids.insert(marker.id).second) {
      ThrowFileError(path, "marker id " + std::to_string(marker.id) + " appears twice");
    }
    const std::string what = "marker " + std::to_string(marker.id);
    CheckFinite(path, what + " x", marker.x_W_m);
    CheckFinite(path, what + " z", marker.z_W_m);
    out << "  - id: " << marker.id << "\n"
        << "    x: " << FormatYamlReal(marker.x_W_m) << "\n"
        << "    z: " << FormatYamlReal(marker.z_W_m) << "\n";
  }
}

void WriteObjects(std::ostream& out, const std::string& path,
                  const std::vector<KnownObject>& objects) {
  out << "# Known objects: position in W [m].\n"
      << kObjectsKey << ":" << (objects.empty() ? " []" : "") << "\n";
  std::set<std::string> names;
  for (const KnownObject& object : objects) {
    if (!IsPlainName(object.name)) {
      ThrowFileError(path, "object name '" + object.name +
                               "' must be non-empty, without quotes or backslashes");
    }
    if (!names.insert(object.name).second)
      ThrowFileError(path, "object '" + object.name + "' appears twice");
    out << "  - name: \"" << object.name << "\"\n    position: [";
    for (int i = 0; i < kPositionSize; ++i) {
      CheckFinite(path, "object '" + object.name + "' position", object.p_W_m[i]);
      out << (i == 0 ? "" : ", ") << FormatYamlReal(object.p_W_m[i]);
    }
    out << "]\n";
  }
}

}  // namespace

void WriteMarkerMap(const std::string& path, const MarkerMap& map) {
  AtomicFileWriter writer(path);
  writer.stream() << "%YAML:1.0\n";
  // Both keys always, "[]" when empty: a YAML file without any key is not a map to
  // cv::FileStorage, and the reader could not tell it from a broken file.
  WriteFloorMarkers(writer.stream(), path, map.floor_markers);
  WriteObjects(writer.stream(), path, map.objects);
  writer.Commit();
}

}  // namespace mimic::core
