#!/usr/bin/env bash
# The README's first command: sets up and builds mimic, then shows what it does today.
#   1. simulates the paper's robot experiment (Figs. 9-10) as a dataset with ground truth;
#   2. runs the filter over it (mimic_teleop replay) and evaluates the run against the truth;
#   3. evaluates a recorded trajectory against its ground truth, with evo's semantics.
# The live teleoperation demo (filter -> robot link -> simulated robot) joins here as the
# teleoperation issue lands. Output goes to out/demo/ (override with DEMO_OUT).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

OUT="${DEMO_OUT:-out/demo}"
DATA="${MIMIC_DATA_DIR:-../shared/data}"
BIN=build/bin
mkdir -p "$OUT"

echo
echo "== 1. Simulating the paper's robot experiment (configs/scenarios/paper_robot.yaml)"
"$BIN/mimic_simulate" --scenario configs/scenarios/paper_robot.yaml --out "$OUT/paper_robot" \
  --overwrite
frames=$(($(wc -l < "$OUT/paper_robot/mav0/cam0/data.csv") - 1))
imu=$(($(wc -l < "$OUT/paper_robot/mav0/imu0/data.csv") - 1))
orient=$(($(wc -l < "$OUT/paper_robot/mav0/orient0/data.csv") - 1))
echo "dataset $OUT/paper_robot: $frames camera frames, $imu inertial samples, $orient orientation samples"

echo
echo "== 2. Estimating the interface's pose with the EKF (camera + orientation sensor + accelerometer)"
"$BIN/mimic_teleop" --dataset "$OUT/paper_robot" --config configs/paper.yaml --out "$OUT/paper_robot_run" \
  2>&1 | grep -E "frames in" | sed 's/^.*\] //'
"$BIN/mimic_eval" --run "$OUT/paper_robot_run" --dataset "$OUT/paper_robot" --out "$OUT/paper_robot_eval" \
  2>&1 | grep -E "APE" | sed 's/^.*\] //'
echo "report: $OUT/paper_robot_eval/report.md; the estimated path against the user's: $OUT/paper_robot_eval/trajectory_topdown.png"


echo
echo "== 3. Evaluating ORB-SLAM on TUM fr2_desk against its ground truth (evo's figures: rmse 0.008119 m)"
if [ -d "$DATA/evo" ]; then
  "$BIN/mimic_eval" --estimate "$DATA/evo/fr2_desk_ORB.txt" \
    --reference "$DATA/evo/fr2_desk_groundtruth.txt" --align se3 --max_time_difference_s 0.01 \
    --out "$OUT/fr2_desk" 2>&1 | grep -E "APE|report written" | sed 's/^.*\] //'
  echo "tables: $OUT/fr2_desk/report.md"
else
  echo "skipped: no data folder at $DATA (set MIMIC_DATA_DIR)"
fi
