#pragma once
// Floor markers and known objects, the ground truth of the paper's experiments (Sec. V):
// markers.csv records when the user stood on which floor marker, markers.yaml where the
// markers and the known objects are in W. markers.yaml:
//
//   %YAML:1.0
//   markers:                      # floor markers, on the floor plane (y^W = -1.5 m)
//     - id: 1
//       x: -1.0                   # x^W [m]
//       z: 0.5                    # z^W [m]
//   objects:                      # known objects (e.g. the corner of a box)
//     - name: "box_corner"
//       position: [0.0, -1.45, 1.0]   # (x, y, z)^W [m]
//
// Both lists are optional; ids and names are unique; unknown keys are an error.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/time.h"

namespace mimic::core {

// The user stood on floor marker `marker_id` at t_ns.
struct MarkerEvent {
  Timestamp_ns t_ns = 0;
  int marker_id = 0;
};

struct FloorMarker {
  int id = 0;
  double x_W_m = 0.0;
  double z_W_m = 0.0;
};

struct KnownObject {
  std::string name;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
};

struct MarkerMap {
  std::vector<FloorMarker> floor_markers;
  std::vector<KnownObject> objects;

  const FloorMarker* FindMarker(int id) const;  // nullptr when absent
  bool empty() const { return floor_markers.empty() && objects.empty(); }
};

// markers.csv: "#timestamp [ns],marker_id", timestamps strictly increasing. Throws core::Error
// naming file and line.
std::vector<MarkerEvent> ReadMarkerEvents(const std::string& path);
void WriteMarkerEvents(const std::string& path, const std::vector<MarkerEvent>& events);

// markers.yaml as above. Throws core::Error naming file and key.
MarkerMap LoadMarkerMap(const std::string& path);
void WriteMarkerMap(const std::string& path, const MarkerMap& map);

}  // namespace mimic::core
