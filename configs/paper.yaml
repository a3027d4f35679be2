%YAML:1.0
# mimic: the parameters of the paper (Development of a Vision-Based Interface for Instructing
# Robot Motion, reference/paper.txt) and of MonoSLAM where the paper relies on it.
# Every key is optional: an absent key takes the default written here, which is also the
# default in the code (the options structs): tests/tools/test_app_config.cpp fails on any key
# whose value here differs from the code's default, any default missing here and any key here
# without one (README "Configuration"); change both together. The known features' name and
# p_W_m have no default (required); camera: is left out (the dataset's calibration is used).
# Misspelt keys are rejected. Units are in the key names:
# _m metres, _mps metres/second, _mps2 m/s^2, _mps3 m/s^3, _rad radians, _radps rad/s,
# _radps2 rad/s^2, _px pixels, _s seconds.
#
# Frames (docs/design.md): W is right-handed with y up, z toward the screen and x = y × z, to the
# user's left; the interface frame I is the camera frame (x left, y up, z optical axis).

frontend:
  # The image side (docs/frontend.md). grey: 8-bit grey levels; _grey2: (grey levels/px)^2.
  detection:
    patch_size_px: 11               # side of the square image patch saved at detection
    min_eigenvalue_grey2: 165.0     # Shi-Tomasi: smaller eigenvalue of the structure tensor
                                    # averaged over the patch (central-difference gradients);
                                    # SceneLib's 20000 summed over 11x11 px
    search_box_width_px: 80         # image region searched for a new corner (MonoSLAM: 80x60)
    search_box_height_px: 60
    image_margin_px: 10             # no new corner this close to the image border
    feature_separation_px: 10       # a box is free when no predicted feature is this close
    max_box_attempts: 5             # random boxes tried per detection (MonoSLAM: 5)
    refine_corner: true             # centre the patch on the sub-pixel corner (Foerstner)
    random_seed: 0                  # seed of the random box placement (repeatable runs)
    max_initializing_features: 2    # features in depth initialization at the same time
  matching:
    search_sigma: 3.0               # active search inside the 3-sigma innovation ellipse
    max_normalized_ssd: 0.4         # accept the best match at or below this normalized SSD
                                    # (mean squared difference of the zero-mean, unit-variance
                                    # patches = 2 (1 - ncc); 0.4 is ncc >= 0.8, MonoSLAM's)
    min_patch_stddev: 10.0          # grey; flatter (textureless) candidates are skipped
    max_search_area_px2: 10000      # ellipses larger than this are not searched this frame
    refine_subpixel: true           # parabola fit of the NSSD around the best pixel
    warp_patches: false             # not in the paper (which matches the patch as saved);
                                    # warp each mapped feature's patch to the predicted view
                                    # through its plane (MonoSLAM; docs/frontend.md "Patch
                                    # warping"); configs/sensor_spec.yaml turns it on
    warp_region_size_px: 33         # px; detection image square kept per feature for warping;
                                    # views shrinking a feature beyond 32/10 match it unwarped
    warp_normal_rings: 3            # the plane's normal hypotheses are the detection ray and this
    warp_normal_azimuths: 8         # many cones around it, each with this many directions,
    warp_normal_max_tilt_deg: 60.0  # the outermost tilted this far from the ray [deg] (0-85)
  selection:
    max_measured_per_frame: 10      # MonoSLAM measures about 10 features per frame, those
                                    # with the largest innovation covariance (trace S) first
    min_visible_features: 12        # new features are added while fewer are visible
  depth_init:
    num_particles: 100              # paper: 100 depth hypotheses along the ray
    min_depth_m: 0.5                # paper: uniform prior from 0.5 m ...
    max_depth_m: 5.0                # ... to 5.0 m
    max_std_over_mean: 0.3          # promote once depth std/mean is below this (Davison)
    max_frames: 30                  # abandon a feature not promoted within this many frames
    prune_weight_ratio: 0.05        # drop particles below this fraction of the mean weight
                                    # 1/N (MonoSLAM's prune_probability_threshold)
    gate_sigma: 3.0                 # a match farther than this (Mahalanobis) from every
                                    # particle is inconsistent with the ray and not applied

# Every standard deviation of filter: (sigma_*, initial_sigma_*, known_feature_sigma_m) is at most
# 1e6 in its unit: it is squared into the covariance, and beyond that nothing is physical.
filter:
  process_noise:
    sigma_jerk_mps3: 6.0            # Q_j = 6.0^2 I (translational jerk), with the accelerometer off
    sigma_jerk_with_accelerometer_mps3: 100.0  # not in the paper: the jerk std while the
                                    # accelerometer measures a (at 200 Hz it observes a, so the
                                    # model need not smooth it). With the paper's 6.0 the filter
                                    # cannot follow the paper's own rapid shake (jerk ~2500 m/s^3):
                                    # paper_rapid ATE rmse 2.3 m instead of 0.014 m (docs/filter.md)
    sigma_angular_accel_radps2: 9.0 # Q_alpha = 9.0^2 I (angular acceleration)
    sigma_bias_rate_mps3: 1.0e-5    # Q_b' = (1.0e-5)^2 I (variation of the accelerometer bias)
    sigma_point_drift_m_per_sqrt_s: 0.0  # not in the paper (static map): a random walk of each
                                    # mapped point [m/sqrt(s)], the tracker's patch drift; 0.01
                                    # makes the filter's NEES consistent on faults_clean with the
                                    # heading/tilt model (docs/smoother.md)
    nominal_period_s: 0.033333333333333333  # the step these Q belong to (1/30 s, the paper's
                                    # camera period); a step of dt uses Q * nominal_period_s / dt,
                                    # so the uncertainty grown over a fixed time is rate-independent
  measurement_noise:
    sigma_orientation: 3.0e-3       # R_q = (3.0e-3)^2 I on the measured quaternion's components
    sigma_orientation_heading_rad: 0.0  # not in the paper: the orientation sensor's error as its
    sigma_orientation_tilt_rad: 0.0     # spec gives it, about the vertical (heading) and the
                                    # horizontal axes (tilt) [rad]; both 0: the isotropic R_q above.
                                    # The paper's Table I sensor is 0.01745 / 0.004363 (1 / 0.25
                                    # deg RMS); with R_q its orientation NIS is 3.7 per dof on
                                    # faults_clean, with these 1.0 (docs/smoother.md)
    sigma_accel_mps2: 0.5           # R_a = 0.5^2 I on the world-frame acceleration
    sigma_pixel_px: 1.0             # R_y = 1.0^2 I on a feature's image position
    sigma_gyro_radps: 0.05          # not in the paper: R_w = 0.05^2 I on the gyro's rate in I
                                    # [rad/s] (white noise 0.03 rad/s at 200 Hz plus the
                                    # unmodelled bias and timing)
  map:
    feature_initialization: "particles" # a new corner's depth: "particles" (the paper's line with
                                      # frontend.depth_init's particles, promoted to a point) or
                                      # "inverse_depth" (not in the paper: Civera et al. 2008,
                                      # measured from its first frame; docs/filter.md)
    initial_inverse_depth_per_m: 0.5  # inverse_depth: rho ~ N(0.5, 0.5^2) [1/m], whose 95 %
    sigma_inverse_depth_per_m: 0.5    # interval [-0.5, 1.5] reaches from 0.67 m to infinity
    max_linearity_index: 0.1          # inverse_depth: becomes a point once Civera's linearity
                                      # index 4 sigma_d / d |cos alpha| is below this (theirs)
    retire_unsearchable_after_frames: 0  # not in the paper: retire a feature whose ellipse stayed
                                      # too large to search (max_search_area_px2) for this many
                                      # frames in view, and let new corners take its area; 0: never
    min_attempts_before_deletion: 10  # a feature is judged after 10 match attempts ...
    min_success_ratio: 0.5            # ... and deleted when fewer than 50 % succeeded
    known_feature_sigma_m: 0.0        # known features are fixed (zero covariance)
    max_point_features: 0             # no detection while points + initializing rays reach
                                      # this (bounds the O(n^2) update); 0: unbounded (paper)
  outliers:
    # The frame's image matches tested before the update (docs/filter.md "Outliers";
    # backend/one_point_ransac.h). Not in the paper, which takes every match in the 3-sigma ellipse.
    chi2_gate: 16.0                   # reject a match with innovation nu^T S^-1 nu above this
                                      # (4 sigma: the 3-sigma search plus its sub-pixel step stays
                                      # inside, so it acts in the rescue against the updated S)
    one_point_ransac: false           # test the matches together (Civera et al. 2010, 1-point
                                      # RANSAC), then rescue the rest by chi2_gate after the update
    ransac_inlier_threshold_px: 2.0   # a match supports a hypothesis within this [px] (2 sigma_px)
    ransac_min_matches: 3             # fewer matches: only the gate
  time_offset:
    # The camera-inertial time offset t_d: the frame stamped t_c was exposed at t_c + t_d on the
    # inertial clock (docs/filter.md "Time offset"). Not in the paper.
    estimate: false                   # estimate t_d online (a state variable from the bootstrap)
    initial_s: 0.0                    # prior mean [s]
    sigma_s: 0.05                     # prior std [s]: camera latencies of 30-100 ms (USB), AHRS a
                                      # few ms, so |t_d| < 0.1 s at 2 sigma
    random_walk_s_per_sqrt_s: 0.0     # drift of t_d [s/sqrt(s)]; 0: a constant offset
    min_motion_chi2: 16.81            # an image update changes t_d only when (v, w) differ from
                                      # rest by this Mahalanobis norm (chi2(6) 99 %; v the state's,
                                      # w the gyro's mean over gyro_min_window_s when
                                      # rotation_from_gyro): standing, their noise is no
                                      # information on t_d
    rotation_from_gyro: true          # the rotation between exposure and stamp from the gyro's
                                      # mean rate over that interval, not the state's w (whose
                                      # noise is one gyro sample's); needs imu0's gyro
    gyro_min_window_s: 0.02           # that interval is at least this long [s]
  sensors:
    use_vision: true                # camera measurements
    use_orientation: true           # orientation sensor (InertiaCube3 in the paper)
    use_accelerometer: true         # accelerometer
    use_gyroscope: true             # not in the paper (its InertiaCube3 reports orientation
                                    # only): imu0's gyro measures omega between orientation
                                    # readings; false gives the paper's filter
  gravity_mps2: 9.81                # g^W = (0, -9.81, 0)
  q_IS_wxyz: [1.0, 0.0, 0.0, 0.0]   # mounting of the inertial sensor S in the interface I
  initial_sigma_velocity_mps: 0.1   # standard deviations of the state at bootstrap
  initial_sigma_angular_velocity_radps: 0.1
  initial_sigma_accel_mps2: 1.0
  initial_sigma_bias_mps2: 0.1
  # The interface's pose at bootstrap (the paper: the user starts at the origin facing the
  # screen, so I = W), assumed where it is not measured: when no known feature has a
  # patch_file (as here: their patches are cut from the first frame where they project from
  # this pose) or the PnP of `bootstrap` below fails. R^WO is fixed from the start pose.
  initial_p_WI_m: [0.0, 0.0, 0.0]
  initial_q_WI_wxyz: [1.0, 0.0, 0.0, 0.0]
  initial_sigma_position_m: 0.0     # std of that pose (0: exact, as MonoSLAM's start)
  initial_sigma_orientation_rad: 0.0
  alignment_window_s: 1.0           # R^WO averaged over the orientation readings of this window
                                    # after bootstrap, which are not applied as measurements
                                    # (0: the paper, R^WO from the first reading alone)
  initial_sigma_alignment_rad: 0.01 # not in the paper: after the window R^WO keeps being
                                    # estimated (a 3-dof correction in the state, this initial
                                    # std per axis [rad]); 0 keeps R^WO fixed (the paper)
  # Not in the paper: the start pose measured by PnP from the known features whose
  # patch_file is given (backend/known_feature_bootstrap.h, docs/filter.md "Bootstrap"). It
  # replaces initial_p_WI_m / initial_q_WI_wxyz and their sigmas; unused without patch files.
  bootstrap:
    use_pnp: true                   # measure the start pose when patch files exist
    search_radius_px: 0.0           # px; 0: search each patch in the whole first frame, > 0:
                                    # only this close to its projection from the assumed pose
    max_normalized_ssd: 0.4         # accept a patch's match at or below this NSSD (0..4)
    candidates_per_feature: 3       # accepted matches kept per patch (best NSSD minima, a patch
                                    # side apart); the PnP tries each combination (3^4 = 81 for
                                    # 4 features) and keeps the best-reprojecting pose
    min_features: 4                 # found known features needed (>= 4; 4 leave 2 residual
                                    # degrees of freedom, which expose a wrong match)
    max_reprojection_error_px: 2.0  # px; reject the PnP pose when a match is farther than this
                                    # from its reprojection
    sigma_pixel_px: 1.0             # px; std of a found feature's position: the start pose's
                                    # covariance is sigma^2 (J^T J)^-1, J = d(uv)/d(pose)
    wait_for_pnp: false             # on a failed PnP, false = start from the assumed pose (with a
                                    # warning); true = retry on the next frames ...
    max_wait_frames: 30             # ... up to this many frames, then start from the assumed pose
    corner_search_radius_px: 6.0    # not in the paper: known features without a patch file are
    corner_tolerance_px: 1.0        # cut from the first frame at the image's (Foerstner) corner by
                                    # their projection when it lies beyond the tolerance and within the
                                    # radius [px], else at the projection: their patch then shows
                                    # the feature when the calibration or the start pose is off
                                    # (a 5 % focal error: 3.8 px). Within the tolerance the offset
                                    # is the corner finder's own error (0.1-0.15 px on rendered
                                    # corners). Radius 0: always at the projection
    # Not in the paper: a start that is verified before it counts (docs/filter.md "A verified
    # start"). Until then the estimator tracks nothing and the robot gets stop only (health
    # waiting_for_known_features): the start waits until min_verified_features known features
    # have their corner found within corner_search_radius_px of their projection from the
    # assumed pose (with patch files instead: until the PnP succeeds; wait_for_pnp and
    # max_wait_frames then do not apply) and the pose those corners give (PnP, reprojecting
    # within max_reprojection_error_px) agrees with the assumed one. Then, for probation_s,
    # every frame must match probation_min_known_matched known features, else the bootstrap is
    # withdrawn and the start waits again; moves and heads are held meanwhile (health
    # verifying_bootstrap, reason bootstrap_hold).
    verify: true                    # false takes the start as it comes (the fall-backs above), no probation
    min_verified_features: 4        # known features whose corner must be found (>= 4, for the PnP)
    max_position_disagreement_m: 0.25   # m; the found corners' PnP position vs initial_p_WI_m (a 5 %
                                    # focal error moves it about 0.1 m along the optical axis)
    max_orientation_disagreement_rad: 0.005  # rad; ... their orientation vs initial_q_WI_wxyz (the
                                    # corners give it to about 0.001 rad; a start taken mid-turn,
                                    # 0.016 rad off, raised turned_away's ATE by 27 %)
    probation_s: 1.0                # s; the known features must keep matching this long after it
    probation_min_known_matched: 3  # known features matched in every frame of the probation
  # The four corners of the screen (paper Sec. IV.A): 1.22 m wide, 0.91 m high, 2.0 m ahead
  # of the origin, its centre at the interface's start height. x^W is to the user's left.
  known_features:
    -
      name: screen_top_left
      p_W_m: [0.61, 0.455, 2.0]
    -
      name: screen_top_right
      p_W_m: [-0.61, 0.455, 2.0]
    -
      name: screen_bottom_right
      p_W_m: [-0.61, -0.455, 2.0]
    -
      name: screen_bottom_left
      p_W_m: [0.61, -0.455, 2.0]

robot:
  move_period_s: 1.0666667          # a move target every 32 frames at 30 Hz
  head_period_s: 0.5333333          # a head target every 16 frames at 30 Hz
  min_longitudinal_move_m: 0.2      # send a move only after 0.2 m along x^WE ...
  min_lateral_move_m: 0.8           # ... or 0.8 m along y^WE (the base cannot move sideways)
  max_speed_mps: 0.3                # maximum base speed sent with each move
  doubtful_speed_scale: 0.5         # in (0, 1]: while the consistency monitor doubts the
                                    # estimate, moves go at max_speed_mps times this (an
                                    # inconsistent filter stops the robot instead)
  pan_min_rad: -1.5708              # the head's movable range: pan -90..+90 deg (+ left)
  pan_max_rad: 1.5708
  tilt_min_rad: -0.5236             # tilt -30..+30 deg (+ up)
  tilt_max_rad: 0.5236
  p_W_WE_m: [-1.5, -1.5, 0.0]       # origin of the robot frame WE in W: 1.5 m to the user's
                                    # right, on the floor (x^WE || z^W, y^WE || x^W)
  max_target_abs_m: 10.0            # the workspace: a move target beyond |x^WE| or |y^WE| of
                                    # this is a diverged estimate; the robot is stopped instead
  resume_after_fault_s: 1.0         # after the estimate failed (tracking lost, unhealthy,
                                    # inconsistent, non-finite, outside the workspace) the robot
                                    # moves again only after this long of tracking [s]; not in
                                    # the paper (docs/robot.md "Resuming after a fault")
  link:                             # the TCP link to the robot (docs/robot-protocol.md)
    address: "tcp://127.0.0.1:7420" # where the robot listens (mimic_robot_sim's default)
    connect_timeout_s: 0.5          # abandon a connection attempt after this long
    reconnect_min_s: 0.1            # reconnect waits double from this ...
    reconnect_max_s: 2.0            # ... up to this, after each failed attempt
    heartbeat_period_s: 0.1         # a heartbeat this often (the robot stops after 0.5 s of silence)
    response_timeout_s: 1.0         # nothing from the robot this long (it sends state at >= 10 Hz):
                                    # the connection is dead, reconnect
    shutdown_timeout_s: 0.3         # on shutdown, wait at most this long for the stop's ack
    estimator_timeout_s: 0.5        # the estimator silent this long: the link stops the robot itself
    max_write_buffer_bytes: 65536   # bytes queued for a robot that does not read; then reconnect

# The physically plausible inertial readings (core/sensor_ranges.h), per axis. A reading beyond
# them is corrupt, not a measurement: a dataset's imu0/data.csv with one is refused (the error
# names the line), a live stream drops and counts it as malformed.
sensor_ranges:
  max_angular_rate_radps: 35.0      # |w_S| per axis [rad/s]: 2000 deg/s, the largest full scale
                                    # of common MEMS gyroscopes
  max_specific_force_mps2: 160.0    # |f_S| per axis [m/s^2]: 16 g, the largest common MEMS
                                    # accelerometer full scale

# The orientation sensor's stand-in where a dataset has no orient0/: a Mahony AHRS on imu0
# (core/ahrs.h). Tuned on EuRoC V1_02 (tilt within 2 deg of ground truth over 40 s).
ahrs:
  kp_per_s: 0.1                     # proportional gain of the accelerometer tilt correction
  ki_per_s2: 0.015                  # integral gain (gyro bias estimate)
  gravity_mps2: 9.81                # magnitude of gravity
  accel_trust_fraction: 0.05        # correct tilt only when | |f| - g | <= this fraction of g
  init_duration_s: 0.2              # initial tilt averaged over this window
  init_gyro_bias_at_rest: true      # seed the gyro bias with the window's mean rate ...
  init_rest_max_gyro_rms_radps: 0.05  # ... when the rate's spread shows the sensor at rest
  max_gyro_bias_radps: 0.2          # bound on the bias estimate
  max_dt_s: 0.1                     # a larger gap between inertial samples is an error

# The teleoperation loop (tools/teleop/teleop_loop.h), around the estimator and the robot.
teleop:
  lost_after_unmatched_frames: 15   # tracking counts as lost (the robot is stopped) after this
                                    # many frames in a row without a matched feature (15: 0.5 s
                                    # at 30 Hz); 0 disables the rule (inertial-only runs)
  end_drain_max_s: 15.0             # at the end of the data, wait at most this long [s] for the
                                    # robot to finish its last move before the shutdown stop
  end_drain_poll_s: 0.02            # how often [s] the robot's state is looked at meanwhile
  predict_command_pose: true        # the policy gets the pose predicted to the command's send
                                    # moment (+ actuation_delay_s) with the motion model and the
                                    # inertial samples received since the frame; false: the
                                    # frame's pose (docs/teleop.md, "Command at send time")
  actuation_delay_s: 0.0            # command sent -> the robot acts on it [s], added to the
                                    # prediction horizon
  record_queue_capacity: 1024       # --record: samples waiting for the writer thread [samples];
                                    # one that finds the queue full is left out and counted
  record_writer_nice_increment: 5   # --record: the writer thread's niceness above the loop's
                                    # (0..19): PNG encoding yields the CPU to the commands

# The operator's view (paper Fig. 5; tools/teleop/operator_view.h, docs/teleop.md): the camera
# image with every feature in its status colour (measured red, failed blue, not tried green,
# initializing yellow) and its 3-sigma innovation ellipse, beside a top-down map of the
# (x^W, z^W) plane with the trajectory, the map points and their 3-sigma extents, the interface
# and the robot's reported position. mimic_teleop's --view (a window) and --headless --view_out
# DIR (DIR/operator.avi + DIR/frame_NNNNNN.png) override sink, video_file and snapshot_dir.
view:
  sink: "none"                      # "none", "window" (cv::imshow) or "headless" (video and/or PNGs)
  video_file: ""                    # headless: the AVI to write (empty: no video)
  video_fps: 30.0                   # frame rate written into the video [Hz]
  video_fourcc: "MJPG"              # the codec, MJPG (OpenCV's own encoder) or a FourCC FFmpeg has, e.g. XVID
  snapshot_dir: ""                  # headless: PNG snapshots go here (empty: none)
  snapshot_every_frames: 100        # a snapshot of every N-th frame, the first included [frames]
  snapshot_png_compression: 1       # PNG compression level 0..9 (1: fast)
  window_name: "mimic operator view"  # window: its title
  window_wait_ms: 1                 # window: cv::waitKey per frame, lets it repaint [ms]
  image_scale: 2.0                  # display pixels per camera pixel (nearest neighbour)
  sigma_scale: 3.0                  # the ellipses' and extents' size, in standard deviations
  feature_radius_px: 3              # a feature's dot [display px]
  line_thickness_px: 1              # ellipses, trajectory, axes [display px]
  max_ellipse_axis_px: 4000.0       # longer ellipse semi-axes are clipped to this [display px]
  map_x_min_m: -4.0                 # the map panel shows x^W in [min, max] (x^W: the user's left) [m]
  map_x_max_m: 4.0
  map_z_min_m: -3.0                 # ... and z^W in [min, max] (z^W: toward the screen) [m]
  map_z_max_m: 4.0
  map_grid_step_m: 1.0              # grid lines every this many metres (0: none) [m]
  heading_length_m: 0.4             # the interface's heading arrow [m]
  axis_length_m: 1.0                # W's x and z axes drawn from the origin [m]
  map_point_radius_px: 3            # a map point's dot [display px]
  robot_marker_px: 7                # half side of the robot's square marker [display px]
  draw_text: true                   # the status lines (time, p_WI, counts, robot, health)
  font_scale: 0.45                  # their size (cv::putText font scale)

# The operator page (mimic_teleop --web HOST:PORT [--web_token T]; tools/teleop/web_*.h,
# docs/operator-page.md): the live operator view (drawn with the view: section above) as MJPEG, the
# status as server-sent events, and the emergency stop. Its own threads: the estimator only
# queues each frame.
web:
  frame_queue_capacity: 2           # frames waiting to be drawn; a newer one drops the oldest
                                    # (counted) [frames]
  jpeg_quality: 80                  # the live view's JPEG quality, 1..100
  stream_max_fps: 15.0              # at most this many view frames encoded per second [Hz]
  status_period_s: 0.2              # the status (health, pose, commands, latency) pushed this often [s]
  recent_commands: 10               # sent commands the page lists, newest first
  worker_threads: 8                 # HTTP threads: each open stream holds one (a page: two) [threads]
  max_streams: 6                    # streams open at once (3 pages); more are refused (503), so
                                    # two workers stay free for stop/resume (<= worker_threads - 2)
  client_write_timeout_s: 2.0       # a client that stops reading is given up after this [s]
  generated_token_bytes: 16         # random bytes of a generated token (non-loopback, no --web_token)

# The smoother (backend/smoother/, issue #7): a Ceres factor graph over keyframes with the
# same measurements as the filter (reprojections, orientation sensor, accelerometer,
# gyroscope). Its residual noises are not set here: they are the filter's (measurement_noise:
# sigma_pixel_px, sigma_orientation (x2 on the rotation vector) or the heading/tilt sigmas,
# sigma_accel_mps2, sigma_gyro_radps; process_noise:
# sigma_bias_rate_mps3; gravity_mps2; sensors:), and its start prior on velocity, bias and
# alignment uses filter.initial_sigma_*_mps, _mps2, _rad. The sliding window's settings:
smoother:
  window_keyframes: 8               # keyframes optimized together; older ones are marginalized
  keyframes:                        # a keyframe when the tracked features moved enough ...
    min_parallax_px: 12.0           # ... median image displacement since the last keyframe [px]
    min_interval_s: 0.1             # never sooner than this after the last keyframe [s]
    max_interval_s: 0.15            # at the latest after this [s] (> 5 keyframes per second)
  solver:
    max_iterations: 10              # Levenberg-Marquardt iterations per window solve
    max_solve_time_s: 0.03          # wall-time bound per window solve [s]
    num_threads: 1                  # Ceres threads
  huber_sigma: 2.0                  # reprojection residuals beyond this many sigma count linearly
  marginalization_eigenvalue_floor: 1.0e-12  # relative; smaller eigenvalues count as unobserved
  min_observations: 2               # keyframes that must match a point before it enters (>= 2:
                                    # one view leaves its depth unobserved)
  alignment_yaw_only: true          # R^WO about the vertical only (W's y is vertical, g^W, and the
                                    # orientation sensor's reference is gravity-aligned), so the
                                    # smoother corrects R^WO's yaw and takes no tilt from it
  sigma_focal_scale: 0.002          # not in the paper: the camera calibration's relative 1-sigma
                                    # error of fu and fv (0.2 %, 0.4 px of the paper's 195 px).
                                    # The smoother estimates f = s * f_calib with the prior
                                    # s = 1 +- this, and the monitor's calibration test flags a
                                    # focal length the images disagree with (docs/smoother.md;
                                    # with Davison's radial model s is a magnification about the
                                    # principal point). 0 holds s at 1 (no test)
  queue_capacity: 32                # keyframes waiting for the smoother thread, those taken
                                    # before R^WO settles included (when full, no new keyframe
                                    # until it catches up, no measurement lost; before the
                                    # alignment the waiting ones are dropped instead)
  min_start_sigma_position_m: 1.0e-3       # floor of the first keyframe's prior on p_WI [m] ...
  min_start_sigma_orientation_rad: 1.0e-3  # ... and on q_WI [rad] (the filter may start exact)
  consistency:                      # the consistency monitor on the smoother's window
    window_keyframes: 8             # settled keyframes pooled in the NEES test
    nis_window_s: 2.0               # the filter's innovations pooled over this time [s]
    doubtful_probability: 0.99      # a statistic above this chi-square quantile: doubtful
    inconsistent_probability: 0.9999  # above this one: inconsistent
    min_window_keyframes: 3         # no NEES verdict before this many settled keyframes
    check_features: true            # pool shared features' NEES with the pose's ...
    min_feature_observations: 4     # ... for features matched in at least this many of the
                                    # window's keyframes (fewer leave the smoother's depth loose)
    min_calibration_information: 0.05  # the focal-length test waits until the measurements have
                                    # removed this fraction of the calibration's variance
                                    # (1 - Var(s) / sigma_focal_scale^2); below it the test's
                                    # ratio is noise over noise

# mimic_refine (docs/refine.md): the smoother's residuals (and the `smoother:` section's
# huber_sigma, min_observations and start-prior floors) over every keyframe of a recorded run,
# solved with the sparse Schur solver (again after taking out inconsistent features).
refine:
  keyframes:                        # 0, 0, 0: every camera frame is a keyframe (the refined
    min_parallax_px: 0.0            # trajectory then has one pose per frame, as the run has);
    min_interval_s: 0.0             # larger values keep fewer frames, and the refined
    max_interval_s: 0.0             # trajectory.tum has the keyframes only [px, s, s]
  solver:
    max_iterations: 100             # Levenberg-Marquardt iterations of the batch solve
    max_solve_time_s: 30.0          # wall-time bound of the batch solve [s]
    num_threads: 2                  # Ceres threads
  point_prior_sigma_m: 1.0          # each point's isotropic prior around the filter's final
                                    # estimate [m], a weak regularizer (the filter's final
                                    # covariance would count every observation twice and pin
                                    # the map); 0 takes that covariance after all
  # Cleaning the map (docs/refine.md, "Cleaning the map"): after the solve a feature leaves the
  # refined map.csv when ...
  min_triangulation_angle_deg: 2.0  # ... its observing keyframes' rays span less than this: its
                                    # depth is not observed [deg] ...
  max_reprojection_rms_sigma: 3.0   # ... the RMS of its reprojection residuals exceeds this
                                    # many filter.measurement_noise.sigma_pixel_px: its track does
                                    # not follow one point (it is taken out of the problem, which
                                    # is solved again without it) [sigma] ...
  max_point_sigma_m: 0.05           # ... or its marginal position sigma (the largest axis of its
                                    # covariance after the solve) exceeds this: the run does not
                                    # fix it; 0.05 m makes an error of 0.2 m a 4-sigma event [m].
                                    # Those of the last two kinds stay in the problem, free, so
                                    # their bearings still constrain the poses
