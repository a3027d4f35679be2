#!/usr/bin/env bash
# The README's first command: sets up and builds mimic, then shows it at work (docs/teleop.md):
#   1. simulates the paper's robot experiment (Figs. 9-10) as a dataset with ground truth;
#   2. starts the simulated robot (mimic_robot_sim) in the background, on a free port;
#   3. runs the teleoperation in real time against it (mimic_teleop --realtime --robot): the
#      EKF estimates the interface's pose, the command policy sends move and head commands;
#   4. prints the accuracy (mimic_eval), the robot's path against the user's (start and end,
#      as in Fig. 10; plot robot_paths.png), the commands sent, the time per frame and the
#      frame -> command latency, and where the operator's view (video + PNG snapshots, Fig. 5)
#      went;
#   5. evaluates a recorded trajectory against its ground truth, with evo's semantics.
# Output goes to out/demo/ (override with DEMO_OUT). About 1.5 minutes after the build.
# DEMO_SKIP_SETUP=1 skips scripts/setup.sh and MIMIC_BIN=DIR takes the executables from DIR
# (default build/bin), e.g. to run it against another build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
demo_start=$(date +%s)
if [ "${DEMO_SKIP_SETUP:-0}" != 1 ]; then bash scripts/setup.sh; fi

OUT="${DEMO_OUT:-out/demo}"
DATA="${MIMIC_DATA_DIR:-../shared/data}"
BIN="${MIMIC_BIN:-build/bin}"
mkdir -p "$OUT"

# What `grep -o PATTERN FILE | sed SED_EXPR` finds, polled every 0.1 s at most TRIES times
# while process PID lives; empty when nothing came: poll_for PATTERN SED_EXPR FILE PID TRIES
poll_for() {
  local found=""
  for _ in $(seq 1 "$5"); do
    found=$(grep -o "$1" "$3" 2>/dev/null | sed "$2" || true)
    [ -n "$found" ] && break
    kill -0 "$4" 2>/dev/null || break
    sleep 0.1
  done
  echo "$found"
}

# A number from a flat summary.json: json_number FILE KEY
json_number() { grep -o "\"$2\": *[-0-9.eE+]*" "$1" | head -1 | sed 's/.*: *//'; }

echo
echo "== 1. Simulating the paper's robot experiment (configs/scenarios/paper_robot.yaml)"
"$BIN/mimic_simulate" --scenario configs/scenarios/paper_robot.yaml --out "$OUT/paper_robot" \
  --overwrite 2>&1 | grep -E "wrote" | sed 's/^.*\] //'
frames=$(($(wc -l < "$OUT/paper_robot/mav0/cam0/data.csv") - 1))
imu=$(($(wc -l < "$OUT/paper_robot/mav0/imu0/data.csv") - 1))
orient=$(($(wc -l < "$OUT/paper_robot/mav0/orient0/data.csv") - 1))
echo "dataset $OUT/paper_robot: $frames camera frames, $imu inertial samples, $orient orientation samples"

echo
echo "== 2. Starting the simulated robot (mimic_robot_sim, configs/robot_sim.yaml)"
STATE_CSV="$OUT/robot_state.csv"
SIM_OUT="$OUT/robot_sim.stdout"
rm -f "$SIM_OUT"
"$BIN/mimic_robot_sim" --listen 127.0.0.1:0 --config configs/robot_sim.yaml \
  --state_csv "$STATE_CSV" > "$SIM_OUT" 2> "$OUT/robot_sim.log" &
SIM_PID=$!
stop_sim() {
  if [ -n "${SIM_PID:-}" ] && kill -0 "$SIM_PID" 2>/dev/null; then
    kill -TERM "$SIM_PID" 2>/dev/null || true
    wait "$SIM_PID" 2>/dev/null || true
  fi
  SIM_PID=""
}
# On any exit: the teleoperation and the browser of step 3 too, when still running.
stop_all() {
  for pid in ${TELEOP_PID:-} ${BROWSER_PID:-}; do kill "$pid" 2>/dev/null || true; done
  stop_sim
}
trap stop_all EXIT
trap 'stop_all; exit 130' INT
trap 'stop_all; exit 143' TERM
PORT=$(poll_for 'listening on .*:[0-9]*' 's/.*://' "$SIM_OUT" "$SIM_PID" 100)  # at most 10 s
if [ -z "$PORT" ]; then
  echo "mimic_robot_sim did not start (see $OUT/robot_sim.log)" >&2
  exit 1
fi
echo "robot listening on 127.0.0.1:$PORT; its state log: $STATE_CSV"

echo
echo "== 3. Teleoperating it in real time (mimic_teleop --realtime --robot tcp://127.0.0.1:$PORT)"
echo "   (camera + orientation sensor + accelerometer -> EKF -> command policy -> robot; 33 s)"
RUN="$OUT/paper_robot_run"
# The operator's view, headless (paper's Fig. 5): a video of every frame and a PNG snapshot
# every 100 frames, written on the view's own thread (it never delays the robot's commands).
VIEW_DIR="$OUT/operator_view"
rm -rf "$VIEW_DIR"
VIEW_FLAGS=(--headless --view_out "$VIEW_DIR")
# The operator page (docs/operator-page.md) on a free loopback port; where Chromium is installed, a
# headless browser opens it and keeps a screenshot (taken when the page's streams end with the
# run) as $OUT/operator_page.png.
"$BIN/mimic_teleop" --dataset "$OUT/paper_robot" --config configs/paper.yaml --out "$RUN" \
  --realtime --robot "tcp://127.0.0.1:$PORT" "${VIEW_FLAGS[@]}" --web 127.0.0.1:0 \
  2> "$OUT/teleop.log" &
TELEOP_PID=$!
PAGE_URL=$(poll_for 'operator page: http://[^ ]*' 's/operator page: //' "$OUT/teleop.log" "$TELEOP_PID" 300)
BROWSER_PID=""
rm -f "$OUT/operator_page.png"
if [ -n "$PAGE_URL" ] && command -v chromium > /dev/null; then
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$(mktemp -d)" --virtual-time-budget=1000 --window-size=1600,900 \
    --screenshot="$OUT/operator_page.png" "$PAGE_URL" > "$OUT/chromium.log" 2>&1 &
  BROWSER_PID=$!
fi
wait "$TELEOP_PID" \
  || { TELEOP_PID=""; echo "mimic_teleop failed (see $OUT/teleop.log)" >&2; tail -3 "$OUT/teleop.log" >&2; exit 1; }
if [ -n "$BROWSER_PID" ]; then
  for _ in $(seq 1 100); do kill -0 "$BROWSER_PID" 2>/dev/null || break; sleep 0.1; done
  kill "$BROWSER_PID" 2>/dev/null || true
  wait "$BROWSER_PID" 2>/dev/null || true
fi
TELEOP_PID=""
BROWSER_PID=""
grep -E "\] frame [0-9]+/" "$OUT/teleop.log" | sed 's/^.*\] /  /' | awk 'NR % 3 == 0'
grep -E "frames in" "$OUT/teleop.log" | sed 's/^.*\] //' | fold -s -w 100
stop_sim  # the state log is complete once the robot has shut down

echo
echo "== 4. Results"
echo "-- accuracy of the estimate against the ground truth (mimic_eval --run)"
"$BIN/mimic_eval" --run "$RUN" --dataset "$OUT/paper_robot" --out "$OUT/paper_robot_eval" \
  2>&1 | grep -E "APE" | sed 's/^.*\] //'
echo "report: $OUT/paper_robot_eval/report.md"
echo
echo "-- the robot's path against the user's (Fig. 10)"
"$BIN/mimic_robot_path" --state_csv "$STATE_CSV" --run "$RUN" --dataset "$OUT/paper_robot" \
  --plot "$OUT/robot_paths.png" | tee "$OUT/robot_paths.txt"
end_m=$(grep -E "^robot +start" "$OUT/robot_paths.txt" | sed 's/.*end-start \([0-9.]*\) m.*/\1/')
if awk -v d="$end_m" 'BEGIN { exit !(d < 0.2) }'; then
  echo "the robot ends $end_m m from where it started: within 0.2 m (the acceptance)"
else
  echo "the robot ends $end_m m from where it started: NOT within 0.2 m"
fi
echo
echo "-- commands ($RUN/commands.csv; every decision, sent or suppressed, docs/robot.md)"
awk -F, '!/^#/ { if ($8 == "sent") sent[$2]++; else supp[$9]++ }
  END { printf "sent: %d move, %d head, %d stop;", sent["move"], sent["head"], sent["stop"];
        printf " suppressed:"; for (r in supp) printf " %s %d", r, supp[r]; printf "\n" }' \
  "$RUN/commands.csv"
S="$RUN/summary.json"
printf "time per frame: %.2f ms mean, %.2f ms max (estimator, %s frames)\n" \
  "$(json_number "$S" frame_ms_mean)" "$(json_number "$S" frame_ms_max)" "$(json_number "$S" frames)"
printf "frame arrival -> command written to the robot's socket: %.2f ms mean, %.2f ms p99, %.2f ms max (%s commands; budget 5 ms)\n" \
  "$(json_number "$S" frame_to_command_mean_ms)" "$(json_number "$S" frame_to_command_p99_ms)" \
  "$(json_number "$S" frame_to_command_max_ms)" "$(json_number "$S" frame_to_command_count)"
echo "plot of both paths: $OUT/robot_paths.png; the estimate's: $OUT/paper_robot_eval/trajectory_topdown.png"
printf "operator's view (Fig. 5): %s (%s frames, %s dropped while the view was busy), %s PNG snapshots in %s/\n" \
  "$VIEW_DIR/operator.avi" "$(json_number "$S" view_frames)" "$(json_number "$S" view_dropped)" \
  "$(json_number "$S" view_snapshots)" "$VIEW_DIR"
if [ -f "$OUT/operator_page.png" ]; then
  echo "the operator page during the run (served at $PAGE_URL): $OUT/operator_page.png"
else
  echo "the operator page was served at ${PAGE_URL:-?}; no screenshot (chromium not installed?)"
fi

echo
echo "== 5. Evaluating ORB-SLAM on TUM fr2_desk against its ground truth (evo's figures: rmse 0.008119 m)"
if [ -d "$DATA/evo" ]; then
  "$BIN/mimic_eval" --estimate "$DATA/evo/fr2_desk_ORB.txt" \
    --reference "$DATA/evo/fr2_desk_groundtruth.txt" --align se3 --max_time_difference_s 0.01 \
    --out "$OUT/fr2_desk" 2>&1 | grep -E "APE|report written" | sed 's/^.*\] //'
  echo "tables: $OUT/fr2_desk/report.md"
else
  echo "skipped: no data folder at $DATA (set MIMIC_DATA_DIR)"
fi
echo
echo "demo done in $(($(date +%s) - demo_start)) s (output in $OUT)"
