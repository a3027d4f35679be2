%YAML:1.0
# faults_occluder: a person walks through the view (issue 18), for testing that features on
# something that moves are rejected and kept out of the map. The person is a textured box
# 0.5 m wide, 1.75 m tall and 0.3 m deep, standing on the floor 1.05-1.55 m in front of the
# start, between the user and the screen's wall: it comes in at 5 s from the user's right
# (x = -0.4 m, just out of view while the user looks left), walks to the left through the view
# while the user turns right against it (7-10 s), and is gone at 10 s (x = 2.4 m, out of view
# again). Its pose over time is the dataset's mav0/occluder0 (docs/simulator.md).
# Only the `faults:` section at the end differs from faults_clean.yaml, the same run without the
# fault (render both with the same seed to compare).
# Copies of paper_markers.yaml (the scenario format has no include) shortened to its first
# 15 s: standing 3 s facing the screen (bootstrap), looking left (yaw +35 deg, 3-5.5 s) and
# right (yaw -35 deg, 7-10 s), then down at the box (pitch -36 deg, 11-12.6 s) and stepping
# around it.
#   mimic_simulate --scenario configs/scenarios/faults_occluder.yaml --out DIR [--seed N]
# Units are in the key names (_m, _s, _deg, _hz, _mps, _mps2, _radps); docs/simulator.md lists every key.

duration_s: 15.0                # the first 15 s of paper_markers (451 camera frames)
seed: 1                           # default random seed (textures, noise); --seed replaces it
gravity_mps2: 9.81                # g^W = (0, -9.81, 0)

# The interface camera, in EuRoC's cam0/sensor.yaml keys (written unchanged to the dataset).
# Its frame is the interface frame I (x left, y up, z optical axis), which is also the
# dataset's body frame, so no T_BS. The paper: 320x240 at 30 Hz.
camera:
  camera_model: pinhole
  resolution: [320, 240]                    # px
  intrinsics: [195.0, 195.0, 162.0, 125.0]  # fu, fv, cu, cv [px] (the paper's f*ku, f*kv, u0, v0)
  distortion_model: radial-tangential
  distortion_coefficients: [-0.1, 0.015, 0.0, 0.0]  # k1, k2, p1, p2 (OpenCV)
  rate_hz: 30.0                             # frame k at round(k * 1e9 / 30) ns

render:
  samples_per_pixel: 4            # anti-aliasing rays per pixel: 1, 4 (rotated grid) or 16
  exposure_s: 0.02                # shutter open over [t - 10 ms, t + 10 ms] around each frame
  blur_max_step_px: 1.0           # motion blur: sub-frames until the image moves <= 1 px between them
  blur_max_subframes: 32          # ... but at most this many
  noise_sigma_grey: 2.0           # additive Gaussian sensor noise [grey levels], then 8-bit rounding

# The environment of the paper (Sec. IV.A, Figs. 3-4). x^W is to the user's left.
scene:
  room:                           # inside of the room [m]: floor y = -1.5, ceiling y = 1.5,
    min_m: [-3.5, -1.5, -5.0]     # walls 2-3 m beyond the walking area
    max_m: [3.5, 1.5, 2.0]        # the front wall (z = 2.0) carries the screen
  texture:                        # procedural, corner-rich; each surface from its own stream
    texel_m: 0.01                 # 1 cm texels, bilinear
    background_grey_min: 70.0     # albedo of the background, uniform in [min, max] per surface
    background_grey_max: 180.0
    grey_min: 15.0                # albedo of each painted shape, uniform in [min, max]
    grey_max: 240.0
    rectangles_per_m2: 16.0       # axis-aligned rectangles, sides log-uniform in [min, max]
    rectangle_min_m: 0.03
    rectangle_max_m: 0.35
    discs_per_m2: 2.0             # discs, radius log-uniform in [min, max]
    disc_min_radius_m: 0.015
    disc_max_radius_m: 0.08
    checkers_per_m2: 0.4          # small checkerboards of checker_cells x checker_cells cells
    checker_cells: 4
    checker_cell_min_m: 0.02
    checker_cell_max_m: 0.06
  lighting:                       # radiance = albedo * (ambient + diffuse * max(0, n . direction))
    ambient: 0.75
    diffuse: 0.25
    direction_W: [0.3, 1.0, -0.4] # toward the light (normalized on loading)
  screen:                         # its four corners are the known features of configs/paper.yaml
    center_m: [0.0, 0.0, 2.0]     # on the front wall, 1.5 m above the floor
    width_m: 1.22
    height_m: 0.91
    bezel_m: 0.15                 # bright frame around the dark screen
    screen_grey: 30.0
    bezel_grey: 235.0
    edge_softness_m: 0.006        # edges drawn as 6 mm linear ramps (an analytic anti-aliasing prefilter)
  boxes:                          # [min_m, max_m] turned by yaw_deg about the vertical through the centre
    - {name: known_box, min_m: [0.0, -1.5, 0.75], max_m: [0.3, -1.45, 1.0], grey: 225.0}   # Fig. 6: the known object at (0, -1.45, 1.0), its top face's far right corner
    - {name: cabinet, min_m: [2.6, -1.5, -1.0], max_m: [3.4, 0.3, 0.2], textured: true}
    - {name: desk, min_m: [-3.0, -1.5, 0.2], max_m: [-1.8, -0.75, 1.4], textured: true}
    - {name: crate, min_m: [-1.3, -1.5, 1.2], max_m: [-0.7, -0.95, 1.7], yaw_deg: 20.0, textured: true}

# The inertial unit (the paper's InertiaCube3), frame S, at I's origin. Its own reference O is
# gravity-aligned (y up) and turned about the vertical from W by yaw_offset_O_deg.
inertial_unit:
  q_IS_wxyz: [1.0, 0.0, 0.0, 0.0] # R^IS (as configs/paper.yaml's filter.q_IS_wxyz)
  orientation:                    # orient0, the paper's Table I
    rate_hz: 30.0                 # up to 180
    yaw_offset_O_deg: 30.0        # R^WO = R_y(30 deg) (the filter finds it at bootstrap)
    pitch_roll_noise_deg: 0.25    # RMS error about O's horizontal axes
    yaw_noise_deg: 1.0            # RMS error about O's vertical axis
    resolution_deg: 0.03          # reported Euler angles are multiples of this
  imu:                            # imu0 (EuRoC keys and units)
    rate_hz: 200.0
    gyroscope_noise_density: 2.0e-3       # rad / s / sqrt(Hz)
    gyroscope_random_walk: 1.0e-4         # rad / s^2 / sqrt(Hz)
    accelerometer_noise_density: 2.0e-2   # m / s^2 / sqrt(Hz)
    accelerometer_random_walk: 1.0e-3     # m / s^3 / sqrt(Hz)
    initial_gyro_bias_radps: [0.002, -0.001, 0.0015]
    initial_accel_bias_mps2: [0.05, -0.03, 0.04]

ground_truth:
  rate_hz: 200.0                  # pose, velocity and biases of I in W (EuRoC columns)

# The user. Waypoints place the body axis (B: x left, y up, z forward, turning with yaw) in W;
# the interface is worn on the right shoulder, p_BI_m from it. yaw turns the torso (and the
# interface with it), positive to the left; pitch tilts the interface, positive up.
# Between waypoints the motion is a C3 degree-7 polynomial (minimum-snap where both ends stop).
motion:
  p_BI_m: [-0.2, 0.0, 0.0]        # right shoulder: 0.2 m to the right (-x) of the body axis
  gait:                           # while walking; amplitude * s^2 / (s^2 + s_half^2)
    step_frequency_hz: 1.8        # vertical bob at the step frequency
    bob_amplitude_m: 0.02
    sway_amplitude_m: 0.015       # sideways sway and roll at half of it (once per stride)
    roll_amplitude_deg: 1.5
    half_amplitude_speed_mps: 0.25
  # All of paper_markers' waypoints are kept, also those after 15 s, so that the first 15 s
  # are paper_markers' motion exactly (the segment 12.6-15.5 s depends on its end waypoint).
  waypoints:
    # t_s: time; x_m, z_m: body axis in W; yaw_deg, pitch_deg: look direction.
    # At yaw 0 the interface is at (x_m - 0.2, z_m).
    - {t_s: 0.0,  x_m: 0.2, z_m: 0.0, yaw_deg: 0.0, pitch_deg: 0.0}     # the interface at the origin, facing the screen
    - {t_s: 3.0,  x_m: 0.2, z_m: 0.0, yaw_deg: 0.0, pitch_deg: 0.0}     # standing: the filter bootstraps on the screen
    - {t_s: 5.5,  x_m: 0.2, z_m: 0.0, yaw_deg: 35.0, pitch_deg: 5.0}    # look left
    - {t_s: 7.0,  x_m: 0.2, z_m: 0.0, yaw_deg: 35.0, pitch_deg: 5.0}
    - {t_s: 10.0, x_m: 0.2, z_m: 0.0, yaw_deg: -35.0, pitch_deg: 0.0}   # look right
    - {t_s: 11.0, x_m: 0.2, z_m: 0.0, yaw_deg: -35.0, pitch_deg: 0.0}
    - {t_s: 12.6, x_m: 0.2, z_m: 0.0, yaw_deg: 0.0, pitch_deg: -36.0}   # look down at the box (frame ~380)
    - {t_s: 15.5, x_m: 0.45, z_m: 0.25, yaw_deg: -12.0, pitch_deg: -40.0}  # step around it for parallax
    - {t_s: 19.0, x_m: -0.05, z_m: 0.25, yaw_deg: 10.0, pitch_deg: -40.0}
    - {t_s: 22.2, x_m: 0.2, z_m: 0.0, yaw_deg: 0.0, pitch_deg: -36.0}   # back; the box stays in view to frame ~680
    - {t_s: 23.8, x_m: 0.2, z_m: 0.0, yaw_deg: 0.0, pitch_deg: 0.0}     # look up again
    - {t_s: 28.5, x_m: -0.6, z_m: -1.2, yaw_deg: 20.0, pitch_deg: -5.0} # walk around the room
    - {t_s: 31.0, x_m: -0.6, z_m: -1.2, yaw_deg: -30.0, pitch_deg: 0.0}
    - {t_s: 35.5, x_m: 0.6, z_m: -1.5, yaw_deg: 0.0, pitch_deg: 0.0}
    - {t_s: 38.5, x_m: 0.6, z_m: -1.5, yaw_deg: 40.0, pitch_deg: 5.0}
    - {t_s: 42.5, x_m: -0.3, z_m: -0.2, yaw_deg: -10.0, pitch_deg: -5.0}
    - {t_s: 45.0, x_m: -0.3, z_m: -0.2, yaw_deg: 0.0, pitch_deg: -10.0}
    - {t_s: 49.5, x_m: -0.8, z_m: -0.5, yaw_deg: 0.0, pitch_deg: 0.0}   # on marker 1: interface (-1.00, -0.50)
    - {t_s: 53.0, x_m: -0.8, z_m: -0.5, yaw_deg: 0.0, pitch_deg: 0.0}   #   frame 1550 at 51.67 s
    - {t_s: 55.8, x_m: 0.2, z_m: 0.0, yaw_deg: 0.0, pitch_deg: 0.0}     # on marker 2: interface (0.00, 0.00)
    - {t_s: 56.75, x_m: 0.2, z_m: 0.0, yaw_deg: 0.0, pitch_deg: 0.0}     #   frame 1700 at 56.67 s
    - {t_s: 61.55, x_m: 0.2, z_m: -2.0, yaw_deg: 0.0, pitch_deg: 0.0}    # backward onto marker 3: interface (0.00, -2.00)
    - {t_s: 63.5, x_m: 0.2, z_m: -2.0, yaw_deg: 0.0, pitch_deg: 0.0}    #   frame 1850 at 61.67 s

# Table II and Fig. 6. A marker event's position is the interface's horizontal position at that
# frame (the paper measured the right toe, under the shoulder); the loader checks it.
markers:
  max_offset_m: 0.02
  floor_markers:
    - {id: 1, x_m: -1.0, z_m: -0.5}
    - {id: 2, x_m: 0.0, z_m: 0.0}
    - {id: 3, x_m: 0.0, z_m: -2.0}
  # No events: paper_markers' stand on the markers at frames 1550-1850 (51.7-61.7 s), after
  # duration_s, which the loader refuses.
  known_objects:
    - {name: box_corner, position_m: [0.0, -1.45, 1.0]}

# The injected fault (docs/simulator.md, "faults:"): the walking box. yaw 90 deg: it faces +x,
# its direction of walking, so the camera sees its 0.3 m side; its 0.5 m width is along z.
faults:
  occluder:
    size_m: [0.5, 1.75, 0.3]      # width (x of O), height (y, from the floor), depth (z) [m]
    waypoints:                    # the box's centre on the floor (x_m, z_m) in W; times [s]
      - {t_s: 5.0, x_m: -0.4, z_m: 1.3, yaw_deg: 90.0}               # comes in (out of view)
      - {t_s: 7.5, x_m: 1.0, z_m: 1.3, yaw_deg: 90.0, stop: false}   # in front of the screen, walking on
      - {t_s: 10.0, x_m: 2.4, z_m: 1.3, yaw_deg: 90.0}               # goes out (out of view)
