#include "tools/simulate/marker_options.h"

#include <set>

#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

using core::ConfigNode;
using core::Range;

MarkerOptions LoadMarkerOptions(const ConfigNode& node) {
  MarkerOptions m;
  m.max_offset_m = node.GetDouble("max_offset_m", m.max_offset_m, Range::Positive());
  if (node.Has("floor_markers")) {
    std::set<int> ids;
    for (const ConfigNode& marker : node.Sequence("floor_markers")) {
      core::FloorMarker f;
      f.id = marker.RequireInt("id", Range::AtLeast(0));
      f.x_W_m = marker.RequireDouble("x_m");
      f.z_W_m = marker.RequireDouble("z_m");
      if (!ids.insert(f.id).second) marker.Fail("id", "marker " + std::to_string(f.id) + " appears twice");
      m.map.floor_markers.push_back(f);
    }
  }
  if (node.Has("known_objects")) {
    std::set<std::string> names;
    for (const ConfigNode& object : node.Sequence("known_objects")) {
      core::KnownObject k;
      k.name = object.RequireString("name");
      if (k.name.empty()) object.Fail("name", "must not be empty");
      k.p_W_m = RequireVector3(object, "position_m");
      if (!names.insert(k.name).second) object.Fail("name", "object '" + k.name + "' appears twice");
      m.map.objects.push_back(k);
    }
  }
  if (node.Has("events")) {
    for (const ConfigNode& event : node.Sequence("events")) {
      MarkerEventOptions e;
      e.frame = event.RequireInt("frame", Range::AtLeast(0));
      e.marker_id = event.RequireInt("marker_id");
      if (m.map.FindMarker(e.marker_id) == nullptr) {
        event.Fail("marker_id", "marker " + std::to_string(e.marker_id) + " is not in markers.floor_markers");
      }
      if (!m.events.empty() && e.frame <= m.events.back().frame) {
        event.Fail("frame", "event frames must increase strictly");
      }
      m.events.push_back(e);
    }
  }
  return m;
}

}  // namespace mimic::tools::simulate
