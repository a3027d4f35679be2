#include "tools/robot_sim/state_log.h"

#include <cerrno>
#include <cstring>

#include <glog/logging.h>

#include "core/error.h"
#include "core/number_format.h"

namespace mimic::tools::robot_sim {

namespace {
constexpr char kHeader[] =
    "#timestamp [ns],x_m,y_m,yaw_rad,v_mps,omega_radps,pan_rad,tilt_rad,moving,mode,"
    "target_x_m,target_y_m,client";
}  // namespace

StateLog::StateLog(const std::string& path)
    : path_(path), out_(path, std::ios::out | std::ios::trunc) {
  if (!out_.is_open())
    core::ThrowFileError(path, std::string("cannot write file: ") + std::strerror(errno));
  out_ << kHeader << '\n';
}

void StateLog::Append(core::Timestamp_ns t_ns, const robot::RobotModelState& s, bool client) {
  using core::FormatExact;
  out_ << t_ns << ',' << FormatExact(s.p_WE_m.x()) << ',' << FormatExact(s.p_WE_m.y()) << ','
       << FormatExact(s.yaw_rad) << ',' << FormatExact(s.v_mps) << ',' << FormatExact(s.omega_radps)
       << ',' << FormatExact(s.pan_rad) << ',' << FormatExact(s.tilt_rad) << ','
       << (s.moving() ? 1 : 0) << ',' << robot::BaseModeName(s.mode) << ','
       << (s.has_target ? FormatExact(s.target_WE_m.x()) : "") << ','
       << (s.has_target ? FormatExact(s.target_WE_m.y()) : "") << ',' << (client ? 1 : 0) << '\n';
  out_.flush();
  // A full disk must not stop the robot simulation; say so once.
  if (!out_.good()) {
    LOG_FIRST_N(ERROR, 1) << path_ << ": cannot write the state log";
  }
}

}  // namespace mimic::tools::robot_sim
