#!/bin/bash
# Command at send time, measured (docs/teleop.md, "Command at send time"): a simulated dataset
# replayed in real time with each camera frame released DELAY s after its stamp (a camera that
# late), against mimic_robot_sim, once with the pose predicted to the send moment
# (teleop.predict_command_pose: true, configs/paper.yaml) and once with the frame's pose (false).
# Prints, per run, mimic_robot_path's distance of the user's true path to the robot's, and the
# sent move targets against the user's true position when the command left (the frame's stamp
# + the delay), mapped into WE as the policy maps it: (x^WE, y^WE) = (z^W, x^W).
#   scripts/send_time.sh DATASET OUT [DELAY_S=0.1] [BIN=build/bin]
# About 2 x (the dataset's duration + the robot's last move). Run from the project root.
set -euo pipefail
DATA=${1:?usage: scripts/send_time.sh DATASET OUT [DELAY_S] [BIN]}
OUT=${2:?usage: scripts/send_time.sh DATASET OUT [DELAY_S] [BIN]}
DELAY_S=${3:-0.1}
BIN=${4:-build/bin}
mkdir -p "$OUT"
sed 's/^  predict_command_pose: true/  predict_command_pose: false/' configs/paper.yaml > "$OUT/paper_frame_pose.yaml"
grep -q '^  predict_command_pose: false' "$OUT/paper_frame_pose.yaml"
SIM=""
trap '[ -n "$SIM" ] && kill -TERM "$SIM" 2>/dev/null; true' EXIT
for mode in predicted frame_pose; do
  config=configs/paper.yaml
  [ "$mode" = frame_pose ] && config="$OUT/paper_frame_pose.yaml"
  rm -f "$OUT/sim_$mode.out"
  "$BIN/mimic_robot_sim" --listen 127.0.0.1:0 --config configs/robot_sim.yaml \
    --state_csv "$OUT/state_$mode.csv" > "$OUT/sim_$mode.out" 2> "$OUT/sim_$mode.log" &
  SIM=$!
  PORT=""
  for _ in $(seq 1 100); do
    PORT=$(grep -o 'listening on .*:[0-9]*' "$OUT/sim_$mode.out" 2>/dev/null | sed 's/.*://' || true)
    [ -n "$PORT" ] && break
    sleep 0.1
  done
  [ -n "$PORT" ] || { echo "mimic_robot_sim did not start ($OUT/sim_$mode.log)" >&2; exit 1; }
  "$BIN/mimic_teleop" --dataset "$DATA" --config "$config" --realtime --replay_camera_delay_s "$DELAY_S" \
    --robot "tcp://127.0.0.1:$PORT" --out "$OUT/run_$mode" --progress_every 0 2> "$OUT/teleop_$mode.log"
  kill -TERM "$SIM"; wait "$SIM" || true; SIM=""
  echo "== $mode"
  "$BIN/mimic_robot_path" --state_csv "$OUT/state_$mode.csv" --run "$OUT/run_$mode" --dataset "$DATA" |
    grep -E "true path|same moment"
  # The ground truth (200 Hz, sorted) and the sent moves: the truth at (stamp + delay), the
  # first sample at or after it.
  awk -F, -v delay_ns="$(awk -v d="$DELAY_S" 'BEGIN { printf "%.0f", d * 1e9 }')" '
    FNR == 1 { file++ }
    /^#/ { next }
    file == 1 { n++; t[n] = $1; x[n] = $2; z[n] = $4; next }
    $2 == "move" && $8 == "sent" {
      want = $1 + delay_ns; lo = 1; hi = n
      while (lo < hi) { mid = int((lo + hi) / 2); if (t[mid] < want) lo = mid + 1; else hi = mid }
      d = sqrt(($3 - z[lo]) ^ 2 + ($4 - x[lo]) ^ 2); sum += d; if (d > max) max = d; moves++
    }
    END { printf "sent move targets to the true position at send: mean %.4f m, max %.4f m (%d moves)\n", sum / moves, max, moves }
  ' "$DATA/mav0/state_groundtruth_estimate0/data.csv" "$OUT/run_$mode/commands.csv"
  grep -o '"prediction_horizon_mean_ms": [0-9.e+-]*\|"prediction_ahead_samples_mean": [0-9.e+-]*' \
    "$OUT/run_$mode/summary.json" | tr '\n' ' '
  echo
done
