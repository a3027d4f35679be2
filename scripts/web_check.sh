#!/usr/bin/env bash
# The operator page against the simulated robot, measured (docs/operator-page.md, "Measured"):
#   1. mimic_robot_sim on a free port, logging its state;
#   2. mimic_teleop --realtime on paper_robot with --robot and --web 127.0.0.1:0;
#   3. three operator pages at once (each: the MJPEG view and the status events), one of which
#      presses stop once the robot drives at >= 0.2 m/s and resume 3 s later;
#   4. the robot's state log read back: the time from the stop request to the robot at a
#      standstill, and whether it moved before the resume; the estimator's frame time (p99)
#      against a run of the same dataset without the page.
#   bash scripts/web_check.sh DATASET [BIN] [OUT]      (BIN: build/bin, OUT: out/web_check)
# Needs python3 (standard library only). Exits non-zero when the robot did not begin to brake
# within 0.2 s of the request, or moved again before the resume.
set -euo pipefail
cd "$(dirname "$0")/.."
DATA="${1:?usage: bash scripts/web_check.sh DATASET [BIN] [OUT]}"
BIN="${2:-build/bin}"
OUT="${3:-out/web_check}"
rm -rf "$OUT" && mkdir -p "$OUT"

# What the grep -o PATTERN of FILE finds, with PREFIX removed, polled every 0.1 s for at most
# TRIES times; fails naming WHAT.
wait_for() {
  local pattern="$1" file="$2" prefix="$3" tries="$4" what="$5" found=""
  for _ in $(seq 1 "$tries"); do
    found=$(grep -o "$pattern" "$file" 2>/dev/null | sed "s|$prefix||" || true)
    [ -n "$found" ] && { echo "$found"; return 0; }
    sleep 0.1
  done
  echo "web_check: $what" >&2
  return 1
}

"$BIN/mimic_robot_sim" --listen 127.0.0.1:0 --config configs/robot_sim.yaml \
  --state_csv "$OUT/robot_state.csv" > "$OUT/robot_sim.stdout" 2> "$OUT/robot_sim.log" &
SIM=$!
TELEOP=""
trap 'kill $SIM ${TELEOP:+$TELEOP} 2>/dev/null || true' EXIT
PORT=$(wait_for 'listening on .*:[0-9]*' "$OUT/robot_sim.stdout" '.*:' 100 "mimic_robot_sim did not start")

"$BIN/mimic_teleop" --dataset "$DATA" --config configs/paper.yaml --out "$OUT/run_web" --realtime \
  --robot "tcp://127.0.0.1:$PORT" --web 127.0.0.1:0 --progress_every 0 2> "$OUT/teleop_web.log" &
TELEOP=$!
URL=$(wait_for 'operator page: http://[^ ]*' "$OUT/teleop_web.log" 'operator page: ' 300 \
  "mimic_teleop did not serve the page")

python3 - "$URL" "$OUT/robot_state.csv" "$OUT/operator.json" <<'PY'
import json, sys, threading, time, urllib.request
url, state_csv, out = sys.argv[1], sys.argv[2], sys.argv[3]
stop_reading = threading.Event()
received = {}

def stream(path, name):
    # An operator page's stream, read until the run ends (counts what arrived).
    n = 0
    try:
        with urllib.request.urlopen(url + path, timeout=10) as r:
            while not stop_reading.is_set():
                chunk = r.read(65536)
                if not chunk:
                    break
                n += chunk.count(b"X-Frame-Seq:") if "mjpg" in path else chunk.count(b"data: ")
    except Exception:
        pass
    received[name] = n

threads = [threading.Thread(target=stream, args=(p, "%s%d" % (p, i)), daemon=True)
           for i in range(3) for p in ("stream.mjpg", "events")]
for t in threads:
    t.start()

def driving():
    # Driving at speed, so the stop has something to brake.
    with open(state_csv) as f:
        rows = f.read().splitlines()[1:]
    if not rows:
        return False
    last = rows[-1].split(",")
    return last[9] == "driving" and float(last[4]) >= 0.2

deadline = time.monotonic() + 60
while not driving():
    if time.monotonic() > deadline:
        sys.exit("web_check: the robot never drove")
    time.sleep(0.02)
post = lambda what: urllib.request.urlopen(urllib.request.Request(url + what, data=b"", method="POST"), timeout=5).read()
t_stop = time.monotonic_ns()  # CLOCK_MONOTONIC, the robot's state log's clock too
post("stop")
time.sleep(3.0)
t_resume = time.monotonic_ns()
post("resume")
json.dump({"t_stop_ns": t_stop, "t_resume_ns": t_resume}, open(out, "w"))
# The streams run on until mimic_teleop ends them with the run.
for t in threads:
    t.join(timeout=120)
print("web_check: parts/events received by the 3 pages:", dict(sorted(received.items())))
PY
wait $TELEOP
TELEOP=""

# The same run without the page, for the frame time.
kill $SIM; wait $SIM 2>/dev/null || true
"$BIN/mimic_teleop" --dataset "$DATA" --config configs/paper.yaml --out "$OUT/run_plain" --realtime \
  --progress_every 0 2> "$OUT/teleop_plain.log"

python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
ev = json.load(open(out + "/operator.json"))
rows = [l.split(",") for l in open(out + "/robot_state.csv").read().splitlines()[1:]]
after = [r for r in rows if int(r[0]) >= ev["t_stop_ns"]]
# The robot got the stop: it brakes (or already stands); then it stands (braking takes the
# robot's max_decel_mps2: 0.3 s from 0.3 m/s in configs/robot_sim.yaml).
braking = next(r for r in after if r[9] == "braking" or r[8] == "0")
still = next(r for r in after if r[8] == "0")
brake_s = (int(braking[0]) - ev["t_stop_ns"]) * 1e-9
latency_s = (int(still[0]) - ev["t_stop_ns"]) * 1e-9
held = [r for r in after if int(still[0]) <= int(r[0]) < ev["t_resume_ns"]]
moved = any(r[8] == "1" for r in held)
x0, y0 = float(held[0][1]), float(held[0][2])
drift = max(((float(r[1]) - x0) ** 2 + (float(r[2]) - y0) ** 2) ** 0.5 for r in held)
resumed = any(r[8] == "1" for r in rows if int(r[0]) >= ev["t_resume_ns"])

def p99(path):
    t = sorted(float(l.split(",")[-1]) for l in open(path).read().splitlines()[1:])  # total_ms
    return t[int(0.99 * (len(t) - 1))], sum(t) / len(t), len(t)

web, plain = p99(out + "/run_web/timing.csv"), p99(out + "/run_plain/timing.csv")
print("web_check: stop request -> robot braking: %.3f s, -> at a standstill: %.3f s" % (brake_s, latency_s))
print("web_check: while stopped (%.2f s): moved %s, drift %.4f m; moved again after resume: %s"
      % ((ev["t_resume_ns"] - int(still[0])) * 1e-9, moved, drift, resumed))
print("web_check: estimator frame time with the page and 3 clients: p99 %.3f ms, mean %.3f ms (%d frames)" % web)
print("web_check: estimator frame time without the page:            p99 %.3f ms, mean %.3f ms (%d frames)" % plain)
sys.exit(0 if brake_s <= 0.2 and not moved else 1)
PY
