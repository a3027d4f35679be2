%YAML:1.0
# The ROS 1 bridge (docs/ros.md). Two sections, one per program; every key is optional: an
# absent key takes the default written here, which is also the default in the code
# (ros/ros_options.h). Misspelt keys are rejected (exit 2, naming the key). Units are in the key
# names: _s seconds; topic names follow roscpp (relative names resolve in the node's namespace).
#
# Frames (REP-103/105): the robot's frame WE is `odom_frame` (its start, x forward, y left,
# z up); mimic's world W (y up) is published rotated to z up as `world_frame`:
# x_ROS = z_W, y_ROS = x_W, z_ROS = y_W (docs/ros.md, "Frames").

# mimic_ros_bridge --config: the robot end (mimic_teleop --robot connects to it). The robot's
# limits, its controller (turn, then drive) and the watchdog come from the robot_sim: section of
# --robot_config (configs/robot_sim.yaml).
ros_bridge:
  node_name: mimic_ros_bridge          # the ROS node, also the robot's name in its hello
  base_command: twist                  # twist: geometry_msgs/Twist on cmd_vel_topic (the bridge
                                       # turns, then drives); goal: PoseStamped on goal_topic
  cmd_vel_topic: cmd_vel               # Twist; a zero Twist on every stop, in both modes
  goal_topic: move_base_simple/goal    # goal mode: one PoseStamped per move target
  cancel_topic: move_base/cancel       # goal mode: actionlib_msgs/GoalID (cancel all) on a stop
  odom_frame: odom                     # the goals' frame: WE
  twist_period_s: 0.05                 # a Twist this often while the base has a target (20 Hz)
  odom_topic: ""                       # nav_msgs/Odometry of the base in odom_frame: each one
                                       # replaces the controller's pose; "": dead reckoning (the
                                       # controller integrates what it commanded)
  head_command: joint_trajectory       # joint_trajectory: trajectory_msgs/JointTrajectory (one
                                       # point); joint_state: sensor_msgs/JointState
  head_topic: head_controller/command  # the head's command topic
  pan_joint: head_pan_joint            # joint names, in this order: pan, tilt
  tilt_joint: head_tilt_joint
  tilt_sign: -1                        # joint position = tilt_sign * tilt (tilt + looks up); -1
                                       # for a joint about +y (REP-103: + pitches down); 1 or -1
  publisher_queue_size: 100            # roscpp's outgoing queue per topic [messages]
  master_timeout_s: 3.0                # no ROS master (ROS_MASTER_URI) within this: exit 2
  shutdown_linger_s: 0.2               # at exit, after the last zero Twist, before leaving ROS

# mimic_teleop --ros: the estimate.
ros_estimate:
  node_name: mimic_teleop
  world_frame: map                     # REP-105 world-fixed frame: W rotated to z up
  interface_frame: mimic_interface     # TF world_frame -> this: the interface, REP-103 axes
                                       # (x forward = z^I, y left = x^I, z up = y^I)
  robot_frame: odom                    # static TF world_frame -> this: the robot's start WE
                                       # (robot.p_W_WE_m of the teleop config); the bridge's
                                       # odom_frame
  pose_topic: mimic/pose               # geometry_msgs/PoseStamped, every frame with a state
  path_topic: mimic/path               # nav_msgs/Path
  map_topic: mimic/map                 # sensor_msgs/PointCloud2 (x, y, z float32)
  diagnostics_topic: /diagnostics      # diagnostic_msgs/DiagnosticArray: the health
  path_every_frames: 10                # the Path every N frames
  path_max_poses: 10000                # the Path's length; older poses drop out
  map_every_frames: 10                 # the map every N frames
  diagnostics_every_frames: 30         # the health every N frames (1 Hz at 30 Hz), and on
                                       # every frame whose health is not tracking
  queue_capacity: 256                  # frames waiting for the publisher thread; beyond, the
                                       # oldest is dropped (counted): ROS never slows the filter
  publisher_queue_size: 1000           # roscpp's outgoing queue per topic [messages]
  master_timeout_s: 3.0                # no ROS master within this: exit 2
  shutdown_linger_s: 0.2               # at exit, before leaving ROS
  wait_for_subscriber_s: 0.0           # before the first frame, wait this long for a subscriber
                                       # of pose_topic (a recorder); 0: do not wait
