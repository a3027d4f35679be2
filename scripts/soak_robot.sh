#!/bin/bash
# The robot-link soak (issue 23, docs/robot.md "The robot-link soak"): mimic_teleop replays a
# 10-minute walk in real time against mimic_robot_sim, which is killed (SIGKILL) and restarted
# every RESTART_S seconds, while a flooding client keeps connecting to the robot and sending
# garbage as fast as the socket takes it, never reading. Checks, and exits 1 unless all hold:
#   - the robot never drove toward a target longer than heartbeat_timeout_s + one state period
#     after the last valid message from its client (the state log's since_valid_s), and never
#     moved before a client had spoken to that robot process;
#   - after every restart the teleoperation's link reconnected (a client row in that robot's log
#     before it was killed), and the teleoperation ended normally (exit 0 or 1);
#   - and prints the figures: restarts, reconnections, reconnect times, the flood, and the RSS of
#     mimic_teleop at start and end (sampled every second into OUT/rss.csv).
#   scripts/soak_robot.sh OUT [DURATION_S=600] [RESTART_S=30] [BIN=build/bin]
# The walk (OUT/soak_robot.yaml) is paper_robot's repeated: built from
# configs/scenarios/paper_robot.yaml and simulated into OUT/data the first time (about 19 000
# frames; rendered with 1 sample per pixel to keep it to minutes). Run from the project root.
# Needs python3 (standard library only).
set -euo pipefail
OUT=${1:?usage: scripts/soak_robot.sh OUT [DURATION_S] [RESTART_S] [BIN]}
DURATION_S=${2:-600}
RESTART_S=${3:-30}
BIN=${4:-build/bin}
mkdir -p "$OUT"

# paper_robot's 33 s walk ends 7 cm from where it starts: each repetition starts every 35 s
# (2 s to walk back to the start), as many as cover DURATION_S.
python3 - configs/scenarios/paper_robot.yaml "$OUT/soak_robot.yaml" "$DURATION_S" <<'PY'
import math, re, sys
src, dst, duration_s = sys.argv[1], sys.argv[2], float(sys.argv[3])
period_s = 35.0
lines = open(src).read().splitlines()
start = next(i for i, l in enumerate(lines) if l.strip() == "waypoints:")
end = start + 1
while end < len(lines) and lines[end].lstrip().startswith("- {t_s:"):
    end += 1
walk = lines[start + 1:end]
last_s = float(re.search(r"t_s:\s*([0-9.]+)", walk[-1]).group(1))
repeats = max(1, math.ceil((duration_s - last_s) / period_s) + 1)
out = lines[:start + 1]
for k in range(repeats):
    for l in walk:
        t_s = float(re.search(r"t_s:\s*([0-9.]+)", l).group(1)) + k * period_s
        out.append(re.sub(r"t_s:\s*[0-9.]+", "t_s: %.1f" % t_s, l.split("#")[0].rstrip()))
out += lines[end:]
text = "\n".join(out) + "\n"
total_s = (repeats - 1) * period_s + last_s
text = re.sub(r"^duration_s:.*$", "duration_s: %.1f  # paper_robot's walk %d times (scripts/soak_robot.sh)"
              % (total_s, repeats), text, flags=re.M)
# A soak needs frames, not image quality: 1 ray per pixel, at most 4 blur sub-frames.
text = re.sub(r"^(\s*samples_per_pixel:)\s*\d+", r"\1 1", text, flags=re.M)
text = re.sub(r"^(\s*blur_max_subframes:)\s*\d+", r"\1 4", text, flags=re.M)
open(dst, "w").write(text)
PY
if [ ! -f "$OUT/data/mav0/cam0/data.csv" ]; then
  "$BIN/mimic_simulate" --scenario "$OUT/soak_robot.yaml" --out "$OUT/data" --overwrite \
    > "$OUT/simulate.log" 2>&1
fi

python3 - "$BIN" "$OUT" "$RESTART_S" <<'PY'
import json, os, signal, socket, subprocess, sys, threading, time
bin_dir, out, restart_s = sys.argv[1], sys.argv[2], float(sys.argv[3])

def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port

PORT = free_port()

def start_robot(k):
    log = open(f"{out}/robot_sim_{k:02d}.log", "w")
    p = subprocess.Popen([f"{bin_dir}/mimic_robot_sim", "--listen", f"127.0.0.1:{PORT}",
                          "--config", "configs/robot_sim.yaml",
                          "--state_csv", f"{out}/robot_state_{k:02d}.csv"],
                         stdout=subprocess.PIPE, stderr=log, text=True)
    line = p.stdout.readline()
    if "listening on" not in line:
        sys.exit(f"soak: mimic_robot_sim did not start ({out}/robot_sim_{k:02d}.log)")
    return p

class Flooder(threading.Thread):
    """Connects, sends garbage lines as fast as the socket takes them, never reads; when
    dropped, connects again 50 ms later."""
    def __init__(self):
        super().__init__(daemon=True)
        self.stop = threading.Event()
        self.connections = 0
        self.bytes = 0
    def run(self):
        chunk = b"garbage that is not json \x1b[31m\n" * 2048
        while not self.stop.is_set():
            try:
                s = socket.create_connection(("127.0.0.1", PORT), timeout=0.5)
            except OSError:
                time.sleep(0.05)
                continue
            self.connections += 1
            s.settimeout(0.05)
            try:
                while not self.stop.is_set():
                    try:
                        self.bytes += s.send(chunk)
                    except socket.timeout:
                        pass
            except OSError:
                pass
            s.close()
            time.sleep(0.05)

def rss_kb(pid):
    try:
        for l in open(f"/proc/{pid}/status"):
            if l.startswith("VmRSS:"):
                return int(l.split()[1])
    except OSError:
        return None

robots = [start_robot(0)]
restart_ns = [time.monotonic_ns()]
kill_ns = []
flood = Flooder()
flood.start()
teleop = subprocess.Popen([f"{bin_dir}/mimic_teleop", "--config", "configs/paper.yaml",
                           "--dataset", f"{out}/data", "--realtime",
                           "--robot", f"tcp://127.0.0.1:{PORT}", "--out", f"{out}/run",
                           "--progress_every", "0"],
                          stderr=open(f"{out}/teleop.log", "w"))
start = time.monotonic()
next_restart = start + restart_s
rss = open(f"{out}/rss.csv", "w")
rss.write("t_s,teleop_rss_kb,robot_sim_rss_kb\n")
next_sample = start
while teleop.poll() is None:
    now = time.monotonic()
    if now >= next_sample:
        rss.write(f"{now - start:.1f},{rss_kb(teleop.pid)},{rss_kb(robots[-1].pid)}\n")
        rss.flush()
        next_sample += 1.0
    if now >= next_restart:
        robots[-1].send_signal(signal.SIGKILL)
        robots[-1].wait()
        kill_ns.append(time.monotonic_ns())
        robots.append(start_robot(len(robots)))
        restart_ns.append(time.monotonic_ns())
        next_restart += restart_s
    time.sleep(0.05)
teleop_status = teleop.returncode
teleop_end_ns = time.monotonic_ns()
kill_ns.append(teleop_end_ns)
flood.stop.set()
flood.join()
robots[-1].send_signal(signal.SIGTERM)
robots[-1].wait()

# --- the figures
def read_state(path):
    rows = []
    for l in open(path).read().splitlines()[1:]:
        f = l.split(",")
        rows.append(dict(t_ns=int(f[0]), moving=f[8] == "1", target=f[10] != "",
                         client=f[12] == "1", since=float(f[13]) if f[13] else None))
    return rows

failures = []
reconnect_s = []
max_driving_since_s = 0.0
max_moving_since_s = 0.0
moving_before_any_client = 0
for k in range(len(robots)):
    rows = read_state(f"{out}/robot_state_{k:02d}.csv")
    first_client = next((r for r in rows if r["client"]), None)
    # The link's longest wait between attempts (configs/paper.yaml, reconnect_max_s 2 s) and
    # one connection timeout (0.5 s): a robot process that lived this long beside the
    # teleoperation must have had it as its client.
    lived_s = (min(kill_ns[k], teleop_end_ns) - restart_ns[k]) / 1e9
    if first_client is None and lived_s >= 2.5:
        failures.append(f"robot process {k}: no client connected in its {lived_s:.1f} s")
    if first_client is not None:
        reconnect_s.append((first_client["t_ns"] - restart_ns[k]) / 1e9)
    for r in rows:
        if r["moving"] and r["since"] is None:
            moving_before_any_client += 1
        if r["moving"] and r["since"] is not None:
            max_moving_since_s = max(max_moving_since_s, r["since"])
            if r["target"]:
                max_driving_since_s = max(max_driving_since_s, r["since"])
driving_bound_s = 0.5 + 0.05  # robot_sim.yaml: heartbeat_timeout_s + state_period_s
if max_driving_since_s > driving_bound_s:
    failures.append(f"the robot drove {max_driving_since_s:.3f} s after its client's last valid "
                    f"message (bound {driving_bound_s} s)")
if moving_before_any_client:
    failures.append(f"{moving_before_any_client} state rows moving before any client spoke")
if teleop_status not in (0, 1):
    failures.append(f"mimic_teleop exited {teleop_status} ({out}/teleop.log)")
summary = json.load(open(f"{out}/run/summary.json"))
samples = [l.split(",") for l in open(f"{out}/rss.csv").read().splitlines()[1:]]
teleop_rss = [(float(s[0]), int(s[1])) for s in samples if s[1] != "None"]
warm = [r for t, r in teleop_rss if t >= 10.0] or [r for t, r in teleop_rss]
robot_rss = [int(s[2]) for s in samples if s[2] != "None"]
figures = {
    "duration_s": round(time.monotonic() - start, 1),
    "robot_restarts": len(robots) - 1,
    "robot_processes_with_a_client": len(reconnect_s),
    "teleop_robot_connections": summary.get("robot_connections"),
    "teleop_robot_connect_failures": summary.get("robot_connect_failures"),
    "reconnect_s_median": sorted(reconnect_s)[len(reconnect_s) // 2] if reconnect_s else None,
    "reconnect_s_max": max(reconnect_s) if reconnect_s else None,
    "flood_connections": flood.connections,
    "flood_mb": round(flood.bytes / 1e6, 1),
    "max_s_driving_after_last_valid_message": round(max_driving_since_s, 3),
    "max_s_moving_after_last_valid_message": round(max_moving_since_s, 3),
    "moving_rows_before_any_client": moving_before_any_client,
    "teleop_rss_mb_start": round(warm[0] / 1024, 1),
    "teleop_rss_mb_end": round(warm[-1] / 1024, 1),
    "teleop_rss_mb_max": round(max(warm) / 1024, 1),
    "robot_sim_rss_mb_max": round(max(robot_rss) / 1024, 1) if robot_rss else None,
    "teleop_exit_status": teleop_status,
}
json.dump(figures, open(f"{out}/soak.json", "w"), indent=1)
for k, v in figures.items():
    print(f"{k}: {v}")
for f in failures:
    print("FAILED:", f)
sys.exit(1 if failures else 0)
PY
