#pragma once
// commands.csv: every decision of the command policy, sent or suppressed, and why
// (docs/robot.md defines the file). One row per decision:
//
//   #timestamp [ns],kind,x_m,y_m,max_speed_mps,pan_rad,tilt_rad,decision,reason,health
//   1403715273262142976,move,0.2,0.01,0.3,,,sent,moved_longitudinal,tracking
//   1403715273262142976,head,,,,0.12,-0.05,suppressed,rate_limit,tracking
//   1403715274362142976,move,0.4,0.01,0.15,,,sent,moved_longitudinal,doubtful
//   1403715275362142976,stop,,,,,,sent,tracking_lost,tracking_lost
//
// x_m, y_m (the target in WE) and max_speed_mps are filled for move rows with values, pan_rad
// and tilt_rad for head rows with values; every other value field is empty. Values are written
// as the shortest text that reads back as the same double, so a check of the file sees exactly
// what the policy decided. health is the estimator's verdict the decision was made under
// (EstimateHealthName), which the check needs to judge a move's speed and a health stop.

#include <string>
#include <vector>

#include "core/text_table.h"
#include "robot/command_policy.h"

namespace mimic::robot {

inline constexpr char kCommandsCsvHeader[] =
    "#timestamp [ns],kind,x_m,y_m,max_speed_mps,pan_rad,tilt_rad,decision,reason,health";

// One row, without the line break.
std::string FormatCommandRow(const CommandDecision& decision);

// Appends decisions as they are made. The file appears under its name only at Commit() (until
// then it is PATH.part), so a reader never sees a half-written file; rows are buffered, so an
// Append costs the estimator no system call most of the time.
class CommandLogWriter {
 public:
  explicit CommandLogWriter(const std::string& path);  // throws core::Error if unwritable
  void Append(const CommandDecision& decision);
  void Append(const std::vector<CommandDecision>& decisions);
  void Commit();  // throws core::Error if the write failed
  std::int64_t rows() const { return rows_; }

 private:
  core::AtomicFileWriter writer_;
  std::int64_t rows_ = 0;
};

void WriteCommandsCsv(const std::string& path, const std::vector<CommandDecision>& decisions);
// Throws core::Error naming the file and line on any malformed row: wrong field count, unknown
// kind, decision, reason or health, a value that is not a finite number, values missing from a
// sent move or head or present where the kind has none.
std::vector<CommandDecision> ReadCommandsCsv(const std::string& path);

}  // namespace mimic::robot
