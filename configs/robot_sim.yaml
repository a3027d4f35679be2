%YAML:1.0
# mimic_robot_sim: the simulated robot (docs/robot.md) behind the robot protocol
# (docs/robot-protocol.md). Every key is optional: an absent key takes the default written
# here, which is also the default in the code. Misspelt keys are rejected. Units are in the key
# names: _m metres, _mps metres/second, _mps2 m/s^2, _rad radians, _radps rad/s, _radps2 rad/s^2,
# _s seconds, _per_s 1/s.
#
# Frame: the robot frame WE (x forward at the start, y left, z up); yaw and pan about z^WE,
# positive to the left; tilt positive looking up.

robot_sim:
  robot_name: mimic_robot_sim       # in the robot's hello
  step_s: 0.01                      # fixed simulation step (100 Hz)
  state_period_s: 0.05              # a state message (and a --state_csv row) every 50 ms (20 Hz;
                                    # the protocol requires 10 Hz or more: at most 0.1)
  heartbeat_timeout_s: 0.5          # stop when no valid message has come for this long
  max_send_buffer_bytes: 65536      # bytes queued for a client that does not read; then drop it
  max_read_bytes_per_tick: 65536    # bytes read from each connection per loop (the rest waits in
                                    # the socket), so a flooding client cannot hold off the state
                                    # messages and the watchdog
  hello_timeout_s: 2.0              # a new connection is the client once it says hello; one that
                                    # has not within this time is closed
  max_pending_connections: 4        # connections waiting for their hello; a newer one closes the
                                    # oldest, so a connection storm cannot exhaust descriptors
  base:                             # two-wheel differential drive: it cannot move sideways
    max_speed_mps: 0.3              # the paper's maximum base speed; faster move_to are refused
    max_accel_mps2: 0.5             # speeding up
    max_decel_mps2: 1.0             # braking: from 0.3 m/s to standstill in 0.3 s
    max_turn_rate_radps: 1.0        # turning on the spot or while driving
    max_turn_accel_radps2: 2.0
    heading_tolerance_rad: 0.05     # turning on the spot ends this close to the target's bearing
    replan_heading_rad: 0.5         # driving, a target this far off the heading: brake, turn again
    heading_gain_per_s: 2.0         # steering while driving: turn rate = gain * bearing error
    arrival_tolerance_m: 0.02       # a target this close is reached (then it brakes)
    max_target_abs_m: 10.0          # the workspace: move_to beyond |x|, |y| of this are refused
  head:                             # pan/tilt; commands outside the range are refused
    pan_min_rad: -1.5708            # -90 deg (right)
    pan_max_rad: 1.5708             # +90 deg (left)
    tilt_min_rad: -0.5236           # -30 deg (down)
    tilt_max_rad: 0.5236            # +30 deg (up)
    max_rate_radps: 1.0             # each axis moves toward its target at most this fast
