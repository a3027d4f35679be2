#pragma once
// The check that a record of decisions (commands.csv) obeys the command policy: replays the
// rows against the rules of docs/robot.md without the poses, so it can judge any file, from
// this policy or from a broken one. Checked, for every row:
// - timestamps never go backwards (except rows with reason time_backwards, which must);
// - sent moves and heads are finite and inside the limits (workspace, head range), and every
//   move carries max_speed_mps, times doubtful_speed_scale when its health is doubtful;
// - a health that calls for a stop (tracking_lost, filter_unhealthy, inconsistent,
//   waiting_for_known_features) gives its reason to every row it covers, and those reasons
//   appear under no other health; verifying_bootstrap holds every move and head (reason
//   bootstrap_hold, nothing sent), and bootstrap_hold appears under no other health;
// - moves are sent at least move_period_s apart, heads head_period_s apart (to within
//   kRateTolerance_ns);
// - a sent move crossed the threshold its reason names, relative to the last target sent (the
//   robot's start, (0, 0), before the first), or is the first move after a stop;
// - a suppressed decision's reason is true: rate_limit only inside the period, below_threshold
//   only when neither threshold was crossed and the period had elapsed;
// - a fault sends exactly one stop before its suppressed rows, nothing is sent during it, and
//   nothing at all after the shutdown stop;
// - after an estimator fault (StartsResumeHold) every move and head is resume_hold, suppressed,
//   until the health has been tracking for resume_after_fault_s without a break, and
//   resume_hold appears nowhere else.

#include <string>
#include <vector>

#include "robot/command_policy.h"
#include "robot/policy_options.h"

namespace mimic::robot {

// Every violation, as "row N (t_ns T): what" with N counting data rows from 1; empty when the
// decisions obey the policy.
std::vector<std::string> CheckCommands(const std::vector<CommandDecision>& decisions,
                                       const PolicyOptions& options);

// Reads `path` and checks it. A file that does not read is one violation naming file and line.
std::vector<std::string> CheckCommandsCsv(const std::string& path, const PolicyOptions& options);

}  // namespace mimic::robot
