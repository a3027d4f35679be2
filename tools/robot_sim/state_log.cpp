#include "tools/robot_sim/state_log.h"

#include <cerrno>
#include <cstring>

#include <glog/logging.h>

#include "core/error.h"
#include "core/number_format.h"
#include "core/text_table.h"

namespace mimic::tools::robot_sim {

namespace {
constexpr int kColumns = 14;
constexpr char kHeader[] =
    "#timestamp [ns],x_m,y_m,yaw_rad,v_mps,omega_radps,pan_rad,tilt_rad,moving,mode,"
    "target_x_m,target_y_m,client,since_valid_s";
}  // namespace

StateLog::StateLog(const std::string& path)
    : path_(path), out_(path, std::ios::out | std::ios::trunc) {
  if (!out_.is_open())
    core::ThrowFileError(path, std::string("cannot write file: ") + std::strerror(errno));
  out_ << kHeader << '\n';
}

void StateLog::Append(core::Timestamp_ns t_ns, const robot::RobotModelState& s, bool client,
                      std::optional<double> since_valid_s) {
  using core::FormatExact;
  out_ << t_ns << ',' << FormatExact(s.p_WE_m.x()) << ',' << FormatExact(s.p_WE_m.y()) << ','
       << FormatExact(s.yaw_rad) << ',' << FormatExact(s.v_mps) << ',' << FormatExact(s.omega_radps)
       << ',' << FormatExact(s.pan_rad) << ',' << FormatExact(s.tilt_rad) << ','
       << (s.moving() ? 1 : 0) << ',' << robot::BaseModeName(s.mode) << ','
       << (s.has_target ? FormatExact(s.target_WE_m.x()) : "") << ','
       << (s.has_target ? FormatExact(s.target_WE_m.y()) : "") << ',' << (client ? 1 : 0) << ','
       << (since_valid_s ? FormatExact(*since_valid_s) : "") << '\n';
  out_.flush();
  // A full disk must not stop the robot simulation; say so once.
  if (!out_.good()) {
    LOG_FIRST_N(ERROR, 1) << path_ << ": cannot write the state log";
  }
}

std::vector<StateLogRow> ReadStateLog(const std::string& path) {
  core::TableReader reader(path, ',');
  std::vector<StateLogRow> rows;
  while (reader.Next()) {
    reader.RequireFields(kColumns);
    StateLogRow r;
    r.t_ns = reader.Int64(0);
    r.p_WE_m = Eigen::Vector2d(reader.Double(1), reader.Double(2));
    r.yaw_rad = reader.Double(3);
    r.v_mps = reader.Double(4);
    r.omega_radps = reader.Double(5);
    r.pan_rad = reader.Double(6);
    r.tilt_rad = reader.Double(7);
    r.moving = reader.Int64(8) != 0;
    r.mode = reader.String(9);
    r.client = reader.Int64(12) != 0;
    if (!reader.String(13).empty()) r.since_valid_s = reader.Double(13);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace mimic::tools::robot_sim
