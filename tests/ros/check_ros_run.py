#!/usr/bin/env python3
"""Checks what ros_topic_recorder recorded against the run folder (tests/ros/ros_bridge_test.sh,
docs/ros.md). The expectations come from the run folder (commands.csv, trajectory.tum;
docs/run-folder.md) and the documented conventions, not from the bridge's own output:

  commands --run RUN --rec REC --base goal|twist --head joint_trajectory|joint_state [--odom]
      head commands: one per sent head row of commands.csv, in order, with its values
      (pan, tilt_sign * tilt; tilt_sign -1 by configs/ros.yaml); joint names as configured;
      goal mode: one PoseStamped goal per sent move row, in order, its (x, y) in `odom`, and a
      zero Twist and a goal cancel for each sent stop (no other Twist);
      twist mode: every Twist finite, planar, 0 <= v <= the sent moves' max_speed_mps and
      |omega| <= the robot's max turn rate; at least one zero Twist per sent stop; the Twists,
      dead-reckoned over their receipt times, end at the last sent move's target, or with
      --odom the fake base (the recorder, executing them with slip, its odometry fed back to
      the bridge) ends there.
  poses --run RUN --rec REC --teleop_log LOG
      every PoseStamped and TF map -> mimic_interface equals the trajectory.tum line of its
      stamp under the frame change x_ROS = z_W, y_ROS = x_W, z_ROS = y_W (the interface's body
      the same); one per trajectory line with a state; map, path and diagnostics published;
      the static TF map -> odom at R_ROS_W p_W_WE (configs/paper.yaml robot.p_W_WE_m), no
      rotation.
  stop --rec REC --action_ns T --within_s S [--at_least_s A] --what TEXT
      the base drove before T; the first zero Twist after T comes within S (and not before A);
      no non-zero Twist after it.
Prints the figures; exits 1 with the reason on a failure.
"""
import argparse
import csv
import math
import sys

P_W_WE_M = (-1.5, -1.5, 0.0)  # configs/paper.yaml robot.p_W_WE_m
MAX_TURN_RATE_RADPS = 1.0  # configs/robot_sim.yaml base.max_turn_rate_radps
TILT_SIGN = -1.0           # configs/ros.yaml ros_bridge.tilt_sign (default)
PAN_JOINT, TILT_JOINT = "head_pan_joint", "head_tilt_joint"
EPS = 1e-12


def fail(message):
    print("check_ros_run: FAILED: " + message, file=sys.stderr)
    sys.exit(1)


def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.reader(f) if r and not r[0].startswith("#")]


def sent_commands(run):
    out = []
    for r in rows(run + "/commands.csv"):
        # timestamp,kind,x_m,y_m,max_speed_mps,pan_rad,tilt_rad,decision,reason,health
        if r[7] == "sent":
            out.append(r)
    return out


def check_head(sent, rec, head):
    heads = [r for r in sent if r[1] == "head"]
    got = rows(rec + "/head.csv")
    if len(got) != len(heads):
        fail(f"{len(got)} head commands on ROS, commands.csv sent {len(heads)}")
    for i, (want, r) in enumerate(zip(heads, got)):
        pan, tilt = float(want[5]), float(want[6])
        if (r[1], r[2]) != (PAN_JOINT, TILT_JOINT):
            fail(f"head {i}: joints {r[1]}, {r[2]}")
        if abs(float(r[3]) - pan) > EPS or abs(float(r[4]) - TILT_SIGN * tilt) > EPS:
            fail(f"head {i}: ({r[3]}, {r[4]}) for pan {pan}, tilt {tilt}")
        if head == "joint_trajectory" and not float(r[5]) >= 0.0:
            fail(f"head {i}: time_from_start {r[5]}")
    print(f"  head ({head}): {len(got)} commands = {len(heads)} sent head rows, values equal")


def twists(rec):
    out = []
    for r in rows(rec + "/twist.csv"):
        t = int(r[0])
        v = [float(x) for x in r[1:]]
        if not all(math.isfinite(x) for x in v):
            fail(f"non-finite Twist {r}")
        out.append((t, v))
    return out


def check_commands(args):
    sent = sent_commands(args.run)
    moves = [r for r in sent if r[1] == "move"]
    stops = [r for r in sent if r[1] == "stop"]
    print(f"  commands.csv: {len(moves)} moves, {sum(r[1] == 'head' for r in sent)} heads, "
          f"{len(stops)} stops sent")
    check_head(sent, args.rec, args.head)
    tw = twists(args.rec)
    zeros = [t for t in tw if not any(t[1])]
    if args.base == "goal":
        goals = rows(args.rec + "/goal.csv")
        if len(goals) != len(moves):
            fail(f"{len(goals)} goals on ROS, commands.csv sent {len(moves)} moves")
        for i, (want, g) in enumerate(zip(moves, goals)):
            if g[1] != "odom" or abs(float(g[2]) - float(want[2])) > EPS or \
               abs(float(g[3]) - float(want[3])) > EPS or float(g[4]) != 0.0:
                fail(f"goal {i}: {g[1:5]} for move ({want[2]}, {want[3]})")
            q = [float(x) for x in g[5:9]]
            if abs(sum(x * x for x in q) - 1.0) > 1e-9 or q[0] != 0.0 or q[1] != 0.0:
                fail(f"goal {i}: orientation {q} is not a unit yaw")
        if len(zeros) != len(tw):
            fail(f"goal mode: {len(tw) - len(zeros)} non-zero Twists")
        cancels = rows(args.rec + "/cancel.csv")
        # Every sent stop, and the end of the connection and the bridge's shutdown.
        if len(zeros) < len(stops) or len(cancels) != len(zeros):
            fail(f"{len(zeros)} zero Twists and {len(cancels)} cancels for {len(stops)} stops")
        print(f"  goals: {len(goals)} = {len(moves)} sent moves, values equal; "
              f"{len(zeros)} zero Twists and cancels for {len(stops)} sent stops")
        return
    max_speed = max(float(r[4]) for r in moves)
    for t, v in tw:
        if not (-EPS <= v[0] <= max_speed + EPS) or abs(v[5]) > MAX_TURN_RATE_RADPS + EPS or \
           any(abs(x) > 0.0 for x in (v[1], v[2], v[3], v[4])):
            fail(f"Twist {v} outside the limits (v in [0, {max_speed}], |omega| <= 1)")
    if len(zeros) < len(stops):
        fail(f"{len(zeros)} zero Twists for {len(stops)} stops")
    # Dead reckoning: each Twist holds until the next one (a zero Twist ends the motion).
    x = y = yaw = 0.0
    for (t0, v), (t1, _) in zip(tw, tw[1:]):
        dt = (t1 - t0) * 1e-9
        x += v[0] * math.cos(yaw) * dt
        y += v[0] * math.sin(yaw) * dt
        yaw += v[5] * dt
    if any(tw[-1][1]):
        fail("the last Twist is not zero")
    tx, ty = float(moves[-1][2]), float(moves[-1][3])
    miss = math.hypot(x - tx, y - ty)
    print(f"  twist: {len(tw)} Twists ({len(zeros)} zero) for {len(moves)} moves, "
          f"{len(stops)} stops; dead-reckoned end ({x:.3f}, {y:.3f}) m, last target "
          f"({tx:.3f}, {ty:.3f}) m: {miss:.3f} m off")
    if args.odom:
        odom = rows(args.rec + "/odom.csv")
        if not odom:
            fail("no odometry from the fake base")
        bx, by = float(odom[-1][1]), float(odom[-1][2])
        miss = math.hypot(bx - tx, by - ty)
        print(f"  odometry: the slipping base ends at ({bx:.3f}, {by:.3f}) m: {miss:.3f} m off "
              f"the last target ({len(odom)} odometry messages)")
    if miss > 0.15:
        fail(f"the base ends {miss:.3f} m from the last move target")


def quat_mul(a, b):  # (x, y, z, w) Hamilton
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


# q_ROS_W for x_ROS = z_W, y_ROS = x_W, z_ROS = y_W: a rotation by 120 degrees about (1, 1, 1).
Q_ROS_W = (0.5, 0.5, 0.5, 0.5)
Q_W_ROS = (-0.5, -0.5, -0.5, 0.5)


def rotate(q, v):
    p = quat_mul(quat_mul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return p[:3]


def tum_ns(text):
    seconds, _, fraction = text.partition(".")
    return int(seconds) * 1000000000 + int((fraction + "000000000")[:9])


def check_poses(args):
    want = {}
    with open(args.run + "/trajectory.tum") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            t, *v = line.split()
            v = [float(x) for x in v]
            p_ros = rotate(Q_ROS_W, v[0:3])
            q_ros = quat_mul(quat_mul(Q_ROS_W, tuple(v[3:7])), Q_W_ROS)
            want[tum_ns(t)] = (p_ros, q_ros)
    without_state = 0
    with open(args.teleop_log) as f:
        for line in f:
            if "--ros:" in line and "without a state" in line:
                without_state = int(line.split("dropped, ")[1].split()[0])

    def compare(kind, stamp, p, q):
        if stamp not in want:
            fail(f"{kind} stamped {stamp} ns: no trajectory.tum line")
        wp, wq = want[stamp]
        dp = max(abs(a - b) for a, b in zip(p, wp))
        dq = 1.0 - abs(sum(a * b for a, b in zip(q, wq)))
        if dp > 1e-9 or dq > 1e-12:
            fail(f"{kind} at {stamp} ns: {p} {q}, trajectory.tum gives {wp} {wq}")

    poses = rows(args.rec + "/pose.csv")
    for r in poses:
        if r[1] != "map":
            fail(f"pose frame {r[1]}")
        compare("pose", int(r[0]), [float(x) for x in r[2:5]], [float(x) for x in r[5:9]])
    tfs = [r for r in rows(args.rec + "/tf.csv") if r[2] == "mimic_interface"]
    for r in tfs:
        if r[1] != "map":
            fail(f"TF parent {r[1]}")
        compare("TF", int(r[0]), [float(x) for x in r[3:6]], [float(x) for x in r[6:10]])
    expected = len(want) - without_state
    if len(poses) != expected or len(tfs) != expected:
        fail(f"{len(poses)} poses and {len(tfs)} TFs, trajectory.tum has {len(want)} lines "
             f"({without_state} without a state)")
    robot = [r for r in rows(args.rec + "/tf.csv") if r[2] == "odom"]
    want_robot = rotate(Q_ROS_W, P_W_WE_M)
    if len(robot) != 1 or robot[0][1] != "map" or \
       max(abs(float(a) - b) for a, b in zip(robot[0][3:6], want_robot)) > 1e-12 or \
       [float(x) for x in robot[0][6:10]] != [0.0, 0.0, 0.0, 1.0]:
        fail(f"static TF map -> odom: {robot}, expected translation {want_robot}, no rotation")
    maps = rows(args.rec + "/map.csv")
    paths = rows(args.rec + "/path.csv")
    diagnostics = rows(args.rec + "/diagnostics.csv")
    if not maps or any(r[1] != "map" or r[3] != "3" for r in maps) or int(maps[-1][2]) < 4:
        fail(f"map clouds: {maps[-1:] if maps else 'none'}")
    if not paths or int(paths[-1][2]) < 0.9 * expected:
        fail(f"paths: {paths[-1:] if paths else 'none'}")
    if not diagnostics:
        fail("no diagnostics")
    print(f"  poses: {len(poses)} PoseStamped and {len(tfs)} TF = {len(want)} trajectory.tum "
          f"lines - {without_state} without a state, equal under the frame change; "
          f"{len(maps)} map clouds (last {maps[-1][2]} points), {len(paths)} paths (last "
          f"{paths[-1][2]} poses), {len(diagnostics)} diagnostics; static TF map -> odom at "
          f"({robot[0][3]}, {robot[0][4]}, {robot[0][5]}) m")


def check_stop(args):
    tw = twists(args.rec)
    before = [t for t in tw if t[0] < args.action_ns]
    after = [t for t in tw if t[0] >= args.action_ns]
    if not before or before[-1][1][0] <= 0.0:
        fail("the base was not driving at the action")
    zero = next((t for t in after if not any(t[1])), None)
    if zero is None:
        fail(f"no zero Twist after the {args.what}")
    delay_s = (zero[0] - args.action_ns) * 1e-9
    later = [t for t in after if t[0] > zero[0] and any(t[1])]
    print(f"  stop: {args.what}: zero Twist {delay_s * 1000:.1f} ms after it (bound "
          f"{args.within_s * 1000:.0f} ms); last Twist before: v {before[-1][1][0]:.3f} m/s; "
          f"{len(later)} non-zero Twists after it")
    if delay_s > args.within_s or delay_s < args.at_least_s:
        fail(f"zero Twist after {delay_s:.3f} s, expected in [{args.at_least_s}, {args.within_s}]")
    if later:
        fail(f"{len(later)} non-zero Twists after the zero Twist")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("check", choices=["commands", "poses", "stop"])
    parser.add_argument("--run")
    parser.add_argument("--rec", required=True)
    parser.add_argument("--base")
    parser.add_argument("--head")
    parser.add_argument("--odom", action="store_true")
    parser.add_argument("--teleop_log")
    parser.add_argument("--action_ns", type=int)
    parser.add_argument("--within_s", type=float)
    parser.add_argument("--at_least_s", type=float, default=0.0)
    parser.add_argument("--what", default="the action")
    args = parser.parse_args()
    {"commands": check_commands, "poses": check_poses, "stop": check_stop}[args.check](args)


if __name__ == "__main__":
    main()
