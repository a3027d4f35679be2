#!/bin/bash
# The time-offset estimate, measured (issue 19; docs/filter.md "Time offset, measured"): for each
# seed, simulates faults_clean (true stamps), faults_camera_late_40ms (cam0 40 ms late) and
# faults_camera_drift (40 ms + 1 ms/s late), runs mimic_teleop on each with
# configs/sensor_spec.yaml (no estimate) and configs/time_offset.yaml (the same with
# filter.time_offset.estimate), evaluates each run against the ground truth (mimic_eval) and
# prints, per scene and config over the seeds: the ATE (rmse) median and worst, and for the
# estimate the error of t_d at 10 s and its worst after 10 s, and t_d's NEES
# ((error / sigma)^2, mean over the seeds; 1 when sigma is consistent with the error).
#   scripts/time_offset.sh OUT [SEEDS=1-5] [BIN=build/bin]
# Datasets are simulated into OUT/data the first time. Run from the project root; needs python3.
set -euo pipefail
OUT=${1:?usage: scripts/time_offset.sh OUT [SEEDS] [BIN]}
SEEDS=${2:-1-5}
BIN=${3:-build/bin}
SCENES="faults_clean faults_camera_late_40ms faults_camera_drift"
CONFIGS="${CONFIGS:-sensor_spec time_offset}"
mkdir -p "$OUT/data" "$OUT/runs"
for seed in $(seq "${SEEDS%-*}" "${SEEDS#*-}"); do
  for scene in $SCENES; do
    data="$OUT/data/${scene}_$seed"
    [ -f "$data/mav0/cam0/data.csv" ] || "$BIN/mimic_simulate" --scenario "configs/scenarios/$scene.yaml" \
      --seed "$seed" --out "$data" --overwrite > "$OUT/data/${scene}_$seed.log" 2>&1
    for config in $CONFIGS; do
      run="$OUT/runs/$config/${scene}_$seed"
      mkdir -p "$run"
      "$BIN/mimic_teleop" --dataset "$data" --config "configs/$config.yaml" --out "$run/run" \
        --progress_every 0 > "$run/teleop.log" 2>&1 || echo "teleop exit $? ($run/teleop.log)"
      "$BIN/mimic_eval" --run "$run/run" --dataset "$data" --scenario "configs/scenarios/$scene.yaml" \
        --out "$run/eval" > "$run/eval.log" 2>&1 || echo "eval exit $? ($run/eval.log)"
    done
  done
done

python3 - "$OUT" "$SCENES" "$CONFIGS" <<'PY'
import glob, json, os, re, sys
out, scenes, configs = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
# The truth of each scene's fault (its faults: section): t_d(t) = -(offset + drift t).
def fault(scene):
    text = open(f"configs/scenarios/{scene}.yaml").read()
    get = lambda key: float(m.group(1)) if (m := re.search(rf"^\s*{key}:\s*([0-9.eE+-]+)", text, re.M)) else 0.0
    return get("camera_stamp_offset_s"), get("camera_stamp_drift_s_per_s")
SETTLED_S = 10.0
def med(v): v = sorted(v); return v[len(v) // 2] if v else float("nan")
print("| scene | config | runs | ATE rmse median / worst [m] | t_d error at 10 s median / worst [ms] | worst t_d error after 10 s [ms] | t_d NEES at 10 s / at the end (mean over seeds) |")
print("|---|---|---|---|---|---|---|")
for scene in scenes:
    offset_s, drift = fault(scene)
    for config in configs:
        ate, err10, errmax, nees10, nees_end = [], [], [], [], []
        for run in sorted(glob.glob(f"{out}/runs/{config}/{scene}_*")):
            try:
                report = json.load(open(f"{run}/eval/report.json"))
                ate.append(report["trajectory"]["ape"]["translation_m"]["rmse"])
            except (OSError, KeyError, ValueError):
                continue
            csv = f"{run}/run/time_offset.csv"
            if not os.path.exists(csv):
                continue
            rows = [list(map(float, l.split(","))) for l in open(csv).read().splitlines()[1:]]
            t0 = rows[0][0]
            def error(r):
                # The recorded stamp is late by offset + drift t (t the exposure time); with
                # t_c = t + late, t = (t_c - offset) / (1 + drift).
                t_c = r[0] * 1e-9
                t = (t_c - offset_s) / (1.0 + drift)
                return r[1] - (-(offset_s + drift * t)), r[2]
            settled = [r for r in rows if (r[0] - t0) * 1e-9 >= SETTLED_S]
            if not settled:
                continue
            e10, s10 = error(settled[0])
            e_end, s_end = error(rows[-1])
            err10.append(abs(e10) * 1e3)
            errmax.append(max(abs(error(r)[0]) for r in settled) * 1e3)
            nees10.append((e10 / s10) ** 2)
            nees_end.append((e_end / s_end) ** 2)
        fmt = lambda v, k=1: f"{med(v) * k:.4f} / {max(v) * k:.4f}" if v else "-"
        nees = f"{sum(nees10) / len(nees10):.2f} / {sum(nees_end) / len(nees_end):.2f}" if nees10 else "-"
        print(f"| {scene} | {config} | {len(ate)} | {fmt(ate)} | "
              f"{(f'{med(err10):.2f} / {max(err10):.2f}') if err10 else '-'} | "
              f"{(f'{max(errmax):.2f}') if errmax else '-'} | {nees} |")
PY
