#pragma once
// The paper's Table II: at each markers.csv event (the user standing on a floor marker), the
// interface's estimated horizontal position (x^W, z^W) against the marker's.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/markers.h"
#include "core/time.h"
#include "core/trajectory.h"
#include "tools/eval/statistics.h"

namespace mimic::tools::eval {

struct MarkerRow {
  core::Timestamp_ns t_ns = 0;     // of the event
  int marker_id = 0;
  bool has_estimate = false;       // a camera frame within the tolerance of the event
  long frame = -1;                 // index of that frame in the run's trajectory (0-based)
  Eigen::Vector2d true_xz_m = Eigen::Vector2d::Zero();       // (x^W, z^W) of the marker
  Eigen::Vector2d estimated_xz_m = Eigen::Vector2d::Zero();  // (x^W, z^W) of the interface
  Eigen::Vector2d error_xz_m = Eigen::Vector2d::Zero();      // estimated - true
  double horizontal_error_m = 0.0;                           // |error_xz|
};

struct MarkerTable {
  std::vector<MarkerRow> rows;
  ErrorStatistics horizontal_error;  // over the rows with an estimate [m]
};

// `estimate` is the run's trajectory (I in W, after the chosen alignment); each event takes
// the frame nearest in time within `max_difference_ns`. Throws core::Error naming
// `events_file` when an event names a marker `markers` does not define.
MarkerTable ComputeMarkerTable(const std::vector<core::MarkerEvent>& events,
                               const core::MarkerMap& markers, const core::Trajectory& estimate,
                               core::Timestamp_ns max_difference_ns,
                               const std::string& events_file);

}  // namespace mimic::tools::eval
