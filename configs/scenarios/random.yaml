%YAML:1.0
# random: the ranges random scenes are drawn from (issue 17), the built-in defaults of
# `mimic_simulate --random SEED` written out. A scenario file with a `random:` section holds
# only `seed`, `random` and optionally `camera`; everything else is drawn from the ranges:
#   mimic_simulate --random SEED --out DIR [--scenario configs/scenarios/random.yaml]
#   mimic_simulate --scenario configs/scenarios/random.yaml --out DIR [--seed N]
# DIR/scenario.yaml is the drawn scenario as a plain scenario file (read back before rendering:
# mimic_eval --scenario DIR/scenario.yaml). Every range is [min, max], drawn uniformly (counts:
# whole numbers, both ends included). The start and the screen are fixed (the known features of
# configs/*.yaml): the interface starts at W's origin facing the screen 2 m ahead; the room is
# drawn around them. Units are in the key names; docs/simulator.md "Random scenes" explains each.

seed: 1                           # the draw's seed (textures and noise too); --seed / --random replace it

# camera: as in the other scenarios (default: the paper's 320x240, fu = fv = 195 px, 30 Hz)

random:
  room:
    width_m: [5.0, 12.0]          # along x^W
    length_m: [5.0, 12.0]         # along z^W, back from the front wall (the screen's, z = 2)
    height_m: [2.5, 3.5]          # floor to ceiling
    start_height_m: [1.35, 1.6]   # the start (and the screen's centre) above the floor
    left_fraction: [0.3, 0.7]     # the left wall (+x) this fraction of the width from the start
  texture:                        # factors on the paper's densities (16 rectangles, 2 discs, 0.4 checkerboards per m^2)
    rectangles_scale: [0.3333333333333333, 1.5]
    discs_scale: [0.3333333333333333, 1.5]
    checkers_scale: [0.3333333333333333, 1.5]
  lighting:                       # radiance = albedo * (ambient + diffuse * max(0, n . direction))
    ambient: [0.5, 0.9]
    diffuse: [0.1, 0.5]
    azimuth_deg: [-180.0, 180.0]  # the light's direction about the vertical, 0 toward +z
    elevation_deg: [20.0, 90.0]   # above the horizontal
  render:
    noise_sigma_grey: [1.0, 4.0]  # additive image noise [grey levels]
    exposure_s: [0.005, 0.03]     # shutter time (motion blur)
  sensors:                        # each axis drawn on its own
    gyro_bias_radps: [-0.005, 0.005]
    accel_bias_mps2: [-0.1, 0.1]
    yaw_offset_O_deg: [-180.0, 180.0]  # the orientation sensor's reference O about the vertical
  boxes:
    furniture_count: [2, 6]       # textured boxes against a wall (up to: one with no free place is left out)
    furniture_width_m: [0.4, 1.6] # along the wall
    furniture_depth_m: [0.3, 0.8] # away from it
    furniture_height_m: [0.4, 2.0]
    clutter_count: [0, 8]         # plain grey boxes anywhere on the floor, turned
    clutter_size_m: [0.15, 0.6]   # each horizontal side
    clutter_height_m: [0.1, 0.6]
    clutter_yaw_deg: [-45.0, 45.0]
    grey: [60.0, 230.0]           # clutter albedo
    start_keepout_m: 1.0          # no box this close to the start's body axis
    screen_view_margin_m: 0.15    # nor this close to the start's lines of sight to the screen's (and bezel's) corners
    max_place_attempts: 50        # draws of a box's place before it is left out
  walk:                           # stand facing the screen, then actions until duration_s
    duration_s: [20.0, 90.0]
    bootstrap_hold_s: [2.5, 4.0]  # standing still at the start (the filter bootstraps on the screen)
    head_turn_deg: [-90.0, 90.0]  # the look direction's yaw from facing the screen's centre
    pitch_deg: [-35.0, 15.0]      # the look direction's pitch (positive up)
    walk_speed_mps: [0.3, 0.7]    # mean speed of each walk (point to point; the peak is ~2.2x)
    turn_rate_degps: [40.0, 90.0] # mean rate of each turn
    pause_s: [0.3, 1.5]           # standing still after each action
    max_distance_m: 7.0           # the body axis stays within this of its start (horizontally)
    wall_clearance_m: 0.5         # ... and this far from walls and boxes
    away_s: [5.0, 20.0]           # an excursion turned away from the screen: this long facing away
    away_count: [0, 2]            # excursions per walk (up to: one that does not fit is dropped)
    away_spread_deg: [-45.0, 45.0] # yaw about facing straight away from the screen
    marker_count: [0, 3]          # floor-marker stands per walk (up to)
    marker_hold_s: [1.5, 3.0]     # standing still on the marker; the event is half-way
    look_weight: 1.0              # relative odds of the next action: a head turn in place,
    walk_weight: 2.0              # a walk to a free spot,
    away_weight: 1.0              # an excursion (while away_count allows),
    marker_weight: 1.0            # a marker stand (while marker_count allows)
    min_move_s: 0.8               # the shortest move or turn
    max_target_attempts: 100      # draws of a free walk target before the action is dropped
