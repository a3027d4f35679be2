#include "tools/eval/marker_table.h"

#include "core/association.h"
#include "core/error.h"

namespace mimic::tools::eval {

namespace {
// The horizontal components of a W position: x^W and z^W (W is y up).
Eigen::Vector2d HorizontalOf(const Eigen::Vector3d& p_W) { return Eigen::Vector2d(p_W.x(), p_W.z()); }
}  // namespace

MarkerTable ComputeMarkerTable(const std::vector<core::MarkerEvent>& events,
                               const core::MarkerMap& markers, const core::Trajectory& estimate,
                               core::Timestamp_ns max_difference_ns,
                               const std::string& events_file) {
  MarkerTable table;
  std::vector<double> errors_m;
  for (const core::MarkerEvent& event : events) {
    const core::FloorMarker* marker = markers.FindMarker(event.marker_id);
    if (marker == nullptr) {
      core::ThrowFileError(events_file, "event at t=" + std::to_string(event.t_ns) +
                                            " ns names marker " + std::to_string(event.marker_id) +
                                            ", which markers.yaml does not define");
    }
    MarkerRow row;
    row.t_ns = event.t_ns;
    row.marker_id = event.marker_id;
    row.true_xz_m = Eigen::Vector2d(marker->x_W_m, marker->z_W_m);
    row.frame = core::NearestPoseIndex(estimate, event.t_ns, max_difference_ns);
    row.has_estimate = row.frame >= 0;
    if (row.has_estimate) {
      row.estimated_xz_m = HorizontalOf(estimate[row.frame].p_RB);
      row.error_xz_m = row.estimated_xz_m - row.true_xz_m;
      row.horizontal_error_m = row.error_xz_m.norm();
      errors_m.push_back(row.horizontal_error_m);
    }
    table.rows.push_back(row);
  }
  table.horizontal_error = Summarize(errors_m);
  return table;
}

}  // namespace mimic::tools::eval
