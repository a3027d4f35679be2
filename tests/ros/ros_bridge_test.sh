#!/usr/bin/env bash
# The ROS bridge's acceptance test (ctest -L ros; docs/ros.md, "Test"):
#   ros_bridge_test.sh BIN_DIR RECORDER OUT_DIR
# 1. starts its own roscore on a free port (ROS_MASTER_URI set for this test only); a bridge
#    without a master and a misspelt config key are refused with exit 2;
# 2. simulates paper_robot (mimic_simulate);
# 3. run "goal": mimic_ros_bridge (PoseStamped goals, JointTrajectory head) and mimic_teleop
#    --robot --ros, replayed as fast as possible; ros_topic_recorder records the topics;
#    check_ros_run.py checks goals and head commands against commands.csv (count and values),
#    a zero Twist (and a goal cancel) for every stop, and the poses and TF against
#    trajectory.tum under the documented frame change;
# 4. run "twist": Twist on cmd_vel, JointState head, --realtime, and odometry from a fake base
#    (the recorder) that executes the Twists at 0.8 of their speed: the head against
#    commands.csv, the Twists within the limits, the base ending at the last move target;
# 5. run "kill": --realtime, mimic_teleop killed (SIGKILL) while the base drives: the delay to
#    the zero Twist (the connection's loss), and nothing but zero after it;
# 6. run "freeze": --realtime, mimic_teleop frozen (SIGSTOP) while the base drives: the zero
#    Twist from the heartbeat watchdog, within heartbeat_timeout_s plus one step.
# Prints the measured figures; exits non-zero on any failure.
set -euo pipefail
BIN="$1"
RECORDER="$2"
OUT="$3"
HERE="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$OUT"
mkdir -p "$OUT"

PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do
    kill -CONT "$pid" 2>/dev/null || true
    kill -TERM "$pid" 2>/dev/null || true
  done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

fail() { echo "ros_bridge_test: FAILED: $*" >&2; exit 1; }
now_ns() { date +%s%N; }
# waits until FILE holds PATTERN (grep -E), at most SECONDS; fails naming WHAT
wait_for() {
  local file="$1" pattern="$2" seconds="$3" what="$4"
  local deadline=$(( $(date +%s) + seconds ))
  until grep -qE "$pattern" "$file" 2>/dev/null; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "$what did not happen within $seconds s"
    sleep 0.05
  done
}
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# 1. The test's own ROS master, on a free port; its logs in OUT.
ROS_PORT=$(free_port)
export ROS_MASTER_URI="http://127.0.0.1:$ROS_PORT"
export ROS_IP=127.0.0.1
export ROS_HOME="$OUT/ros_home"
export ROS_LOG_DIR="$OUT/ros_log"
roscore -p "$ROS_PORT" > "$OUT/roscore.log" 2>&1 &
ROSCORE_PID=$!
PIDS+=("$ROSCORE_PID")
deadline=$(( $(date +%s) + 30 ))
until rostopic list > /dev/null 2>&1; do
  kill -0 "$ROSCORE_PID" 2>/dev/null || fail "roscore exited (see $OUT/roscore.log)"
  [ "$(date +%s)" -lt "$deadline" ] || fail "roscore did not answer within 30 s"
  sleep 0.2
done
echo "roscore on $ROS_MASTER_URI"

# A bridge without a master is refused (exit 2), not left hanging.
set +e
ROS_MASTER_URI="http://127.0.0.1:$(free_port)" timeout 20 "$BIN/mimic_ros_bridge" \
  --listen 127.0.0.1:0 > /dev/null 2> "$OUT/no_master.log"
status=$?
set -e
[ "$status" = 2 ] || fail "mimic_ros_bridge without a master: exit $status, expected 2"
grep -q "ROS_MASTER_URI" "$OUT/no_master.log" || fail "no master: the message does not name ROS_MASTER_URI"

# A misspelt key is refused (exit 2) naming the key, by the bridge and by mimic_teleop --ros.
printf 'ros_bridge:\n  base_comand: goal\nros_estimate:\n  pose_topik: x\n' > "$OUT/bad.yaml"
expect_bad_config() {
  local what="$1" key="$2"
  shift 2
  set +e
  timeout 20 "$@" > /dev/null 2> "$OUT/bad_config.log"
  local status=$?
  set -e
  [ "$status" = 2 ] || fail "$what with a misspelt key: exit $status, expected 2"
  grep -q "$key" "$OUT/bad_config.log" || fail "$what: the message does not name '$key'"
}
expect_bad_config mimic_ros_bridge base_comand "$BIN/mimic_ros_bridge" --config "$OUT/bad.yaml"
expect_bad_config "mimic_teleop --ros" pose_topik "$BIN/mimic_teleop" --config configs/paper.yaml \
  --dataset "$OUT" --out "$OUT/bad_run" --ros "$OUT/bad.yaml"

# 2. The dataset.
"$BIN/mimic_simulate" --scenario configs/scenarios/paper_robot.yaml --out "$OUT/paper_robot" \
  --overwrite > "$OUT/simulate.log" 2>&1 || fail "mimic_simulate (see $OUT/simulate.log)"

# One run: run NAME BASE HEAD TELEOP_FLAGS... ; with ACTION=kill|freeze set, mimic_teleop is
# killed or frozen once the base drives, and the moment goes to NAME/action_ns; with SLIP set,
# the recorder is a base slipping by that factor, whose odometry the bridge uses.
run() {
  local name="$1" base="$2" head="$3"
  shift 3
  local dir="$OUT/$name"
  mkdir -p "$dir/rec"
  local odom_topic='""'
  [ -n "${SLIP:-}" ] && odom_topic=odom
  cat > "$dir/ros.yaml" <<YAML
ros_bridge:
  base_command: $base
  head_command: $head
  odom_topic: $odom_topic
ros_estimate:
  wait_for_subscriber_s: 10.0
YAML
  "$RECORDER" --out "$dir/rec" --head "$head" --fake_base_slip "${SLIP:-0}" \
    > "$dir/recorder.log" 2>&1 &
  local recorder_pid=$!
  PIDS+=("$recorder_pid")
  "$BIN/mimic_ros_bridge" --listen 127.0.0.1:0 --config "$dir/ros.yaml" \
    --robot_config configs/robot_sim.yaml > "$dir/bridge.stdout" 2> "$dir/bridge.log" &
  local bridge_pid=$!
  PIDS+=("$bridge_pid")
  wait_for "$dir/bridge.stdout" 'listening on .*:[0-9]+' 20 "$name: mimic_ros_bridge listening"
  local port
  port=$(grep -oE 'listening on .*:[0-9]+' "$dir/bridge.stdout" | sed 's/.*://')
  wait_for "$dir/rec/ready" connected 20 "$name: the recorder connected to the bridge"
  "$BIN/mimic_teleop" --dataset "$OUT/paper_robot" --config configs/paper.yaml --out "$dir/run" \
    --robot "tcp://127.0.0.1:$port" --ros "$dir/ros.yaml" "$@" > "$dir/teleop.stdout" \
    2> "$dir/teleop.log" &
  local teleop_pid=$!
  PIDS+=("$teleop_pid")
  if [ -n "${ACTION:-}" ]; then
    # The base drives: the last Twist's linear.x is above 0.1 m/s.
    local deadline=$(( $(date +%s) + 40 ))
    until tail -1 "$dir/rec/twist.csv" | awk -F, '$1 !~ /^#/ && $2 + 0 > 0.1 { ok = 1 } END { exit !ok }'; do
      kill -0 "$teleop_pid" 2>/dev/null || fail "$name: mimic_teleop ended before the base drove"
      [ "$(date +%s)" -lt "$deadline" ] || fail "$name: the base never drove"
      sleep 0.02
    done
    local signal=KILL
    [ "$ACTION" = freeze ] && signal=STOP
    now_ns > "$dir/action_ns"
    kill -"$signal" "$teleop_pid"
    sleep 2
    kill -KILL "$teleop_pid" 2>/dev/null || true
    wait "$teleop_pid" 2>/dev/null || true
  else
    wait "$teleop_pid" || fail "$name: mimic_teleop failed (see $dir/teleop.log)"
  fi
  kill -TERM "$bridge_pid"
  wait "$bridge_pid" || fail "$name: mimic_ros_bridge exit status $? (see $dir/bridge.log)"
  sleep 0.5  # the bridge's last messages reach the recorder
  kill -TERM "$recorder_pid"
  wait "$recorder_pid" || fail "$name: the recorder failed (see $dir/recorder.log)"
}

check() { python3 "$HERE/check_ros_run.py" "$@" || fail "check_ros_run.py $*"; }

start_s=$(date +%s)
run goal goal joint_trajectory
check commands --run "$OUT/goal/run" --rec "$OUT/goal/rec" --base goal --head joint_trajectory
check poses --run "$OUT/goal/run" --rec "$OUT/goal/rec" --teleop_log "$OUT/goal/teleop.log"

SLIP=0.8 run twist twist joint_state --realtime
check commands --run "$OUT/twist/run" --rec "$OUT/twist/rec" --base twist --head joint_state \
  --odom

ACTION=kill run kill twist joint_trajectory --realtime
check stop --rec "$OUT/kill/rec" --action_ns "$(cat "$OUT/kill/action_ns")" --within_s 0.1 \
  --what "SIGKILL of mimic_teleop (connection lost)"

ACTION=freeze run freeze twist joint_trajectory --realtime
check stop --rec "$OUT/freeze/rec" --action_ns "$(cat "$OUT/freeze/action_ns")" --within_s 0.6 \
  --at_least_s 0.35 --what "SIGSTOP of mimic_teleop (heartbeat silence; heartbeat_timeout_s 0.5)"

echo "ros_bridge_test: passed ($(( $(date +%s) - start_s )) s after the master and the dataset)"
