%YAML:1.0
# mimic on Davison's MonoSLAM test sequence (../shared/data/davison_testseq, data/README.md):
# 500 frames of a hand-held wide-angle camera over a desk, 320x240 at 30 Hz, no inertial
# sensors, no ground truth. Vision only.
#
#   build/bin/mimic_teleop --dataset ../shared/data/davison_testseq --config configs/davison.yaml --out out/davison
#
# Keys absent here take configs/paper.yaml's defaults (every key is documented there; units
# are in the key names: _m metres, _mps m/s, _mps2 m/s^2, _mps3 m/s^3, _rad radians, _radps
# rad/s, _radps2 rad/s^2, _px pixels, _s seconds, grey 8-bit grey levels). The values below
# differ from the paper's where the sequence needs it, and each says why.
#
# World W is SceneLib's for this sequence: the black rectangle on the monitor lies in the
# plane z = 0 (x left, y up as seen from the camera), and the camera starts about 0.6 m in
# front of it at negative z, looking along +z. The interface frame I is the camera frame
# (x left, y up, z along the optical axis), as everywhere in mimic.
#
# Patch files: "${MIMIC_DATA_DIR}" is the environment variable MIMIC_DATA_DIR, or
# ../shared/data from the working directory when it is unset (run from the project root, as
# the command above). A clone without ../shared: set MIMIC_DATA_DIR to the folder holding
# davison_testseq/. A path without the variable is taken relative to this file's folder.

# SceneLib's "Unibrain wide" camera (data/README.md).
camera:
  camera_model: pinhole
  intrinsics: [195.0, 195.0, 162.0, 125.0]  # fu, fv, u0, v0 in px (f*ku = f*kv = 195 px)
  distortion_model: davison-radial          # r_d = r_u / sqrt(1 + 2 kd1 r_u^2), r in px from (u0, v0)
  distortion_coefficients: [9.0e-6]         # kd1 in px^-2
  resolution: [320, 240]                    # width, height in px
  rate_hz: 30.0                             # frame rate; frame k is at k/30 s

frontend:
  matching:
    # The paper's active search, unchanged.
    search_sigma: 3.0               # search inside the 3-sigma innovation ellipse
    max_normalized_ssd: 0.4         # accept at NSSD <= 0.4 (ncc >= 0.8, MonoSLAM's)
  selection:
    # 16, not MonoSLAM's 10: about 16 points are visible here (the 12 the map keeps visible
    # plus the 4 corners), so every visible point is measured. With 10 and the largest-trace-S
    # first rule, the fixed corners (the smallest S) are the ones left out: measured in only
    # 47-86 % of the frames, although none of their searches failed. Costs < 0.1 ms a frame.
    max_measured_per_frame: 16      # point features measured per frame at most
    min_visible_features: 12        # detect new features while fewer are visible (the paper's)

filter:
  sensors:
    use_vision: true                # camera measurements (the only sensor here)
    use_orientation: false          # no orientation sensor in this sequence
    use_accelerometer: false        # no accelerometer
    use_gyroscope: false            # no gyroscope
  # Process noise for a hand-held camera. SceneLib runs this sequence with a constant-velocity
  # model and white accelerations of 4 m/s^2 (linear) and 6 rad/s^2 (angular) per 1/30 s
  # step. Armesto's model here is one order higher in translation (the acceleration a^W is a
  # state driven by white jerk), and has the same angular acceleration noise in rotation, so:
  #   sigma_angular_accel_radps2 = 6: SceneLib's angular value, which enters ω exactly as in
  #     SceneLib (ω' = ω + ᾱ Δt);
  #   sigma_jerk_mps3 = 40: the acceleration may change by σ_j·sqrt(Δt0·T) = 4 m/s^2
  #     (SceneLib's value) within T = 0.3 s, the time scale of a hand's change of motion.
  # Not critical on this sequence: the acceptance (docs/teleop.md) passes as well with the
  # paper's 6 m/s^3 / 9 rad/s^2 and with 10-100 m/s^3 / 3-9 rad/s^2.
  process_noise:
    sigma_jerk_mps3: 40.0           # m/s^3, Q_j = 40^2 I at the nominal period
    sigma_angular_accel_radps2: 6.0 # rad/s^2, Q_alpha = 6^2 I at the nominal period
    sigma_bias_rate_mps3: 1.0e-5    # m/s^3; no accelerometer: the bias only keeps its prior
    nominal_period_s: 0.033333333333333333  # s, the step the Q above belong to (1/30 s)
  measurement_noise:
    sigma_pixel_px: 1.0             # px, R_y = 1 I on a matched feature's image position
  map:
    known_feature_sigma_m: 0.0      # m; the four rectangle corners are fixed: they define W
  # The start pose: measured by PnP from the four corners' patches found in frame 0. The
  # assumed pose below (SceneLib's start) is the fallback if the PnP fails.
  bootstrap:
    use_pnp: true                   # measure the start pose from the corners' patches
    search_radius_px: 0.0           # px; 0: search the whole first frame, so the start need not
                                    # be near the assumed pose below (40 also works here: SceneLib's
                                    # start projects the corners 9-21 px from where they are)
    max_normalized_ssd: 0.4         # the four corners match at NSSD 0.05-0.07 in frame 0
    candidates_per_feature: 3       # in the whole frame the bottom-right corner's patch matches
                                    # a desk edge at (24, 218) px better (NSSD < 0.07) than the
                                    # corner; of the 3^4 combinations only the true corners fit
    min_features: 4                 # corners that must be found (all four)
    max_reprojection_error_px: 2.0  # px; reject the pose when a match reprojects farther off
    sigma_pixel_px: 1.0             # px; the start pose covariance sigma^2 (J^T J)^-1
    wait_for_pnp: true              # a blurred first frame, retry on the next ones ...
    max_wait_frames: 30             # ... for at most 1 s, then the assumed pose (only with
                                    # verify: false; verified, the start waits for the PnP)
    verify: true                    # the start counts once the PnP succeeds and the corners then
    probation_s: 1.0                # s; keep matching, at least ... in every frame of this time
    probation_min_known_matched: 3  # ... 3 of the 4 corners (docs/filter.md "A verified start")
  initial_p_WI_m: [0.0, 0.0, -0.6]  # m; SceneLib's start: 0.6 m in front of the rectangle ...
  initial_q_WI_wxyz: [1.0, 0.0, 0.0, 0.0]  # ... looking along +z (I = W in orientation)
  initial_sigma_position_m: 0.02    # m; SceneLib's position variance 0.0004 m^2 (used only when
  initial_sigma_orientation_rad: 0.05  # rad; the PnP fails: it replaces both sigmas)
  initial_sigma_velocity_mps: 0.1   # m/s; the camera is hand-held, nearly at rest at the start
  initial_sigma_angular_velocity_radps: 0.1  # rad/s
  initial_sigma_accel_mps2: 1.0     # m/s^2
  initial_sigma_bias_mps2: 0.1      # m/s^2; no accelerometer, never observed
  # The four corners of the black rectangle on the monitor (0.21 m x 0.1485 m), with their
  # 11x11 patches (data/README.md; frame 0 shows them at about (120,112), (178,111),
  # (120,153), (179,153) px).
  known_features:
    -
      name: rectangle_top_left
      p_W_m: [0.105, 0.07425, 0.0]
      patch_file: "${MIMIC_DATA_DIR}/davison_testseq/known_patch0.pgm"
    -
      name: rectangle_top_right
      p_W_m: [-0.105, 0.07425, 0.0]
      patch_file: "${MIMIC_DATA_DIR}/davison_testseq/known_patch1.pgm"
    -
      name: rectangle_bottom_left
      p_W_m: [0.105, -0.07425, 0.0]
      patch_file: "${MIMIC_DATA_DIR}/davison_testseq/known_patch2.pgm"
    -
      name: rectangle_bottom_right
      p_W_m: [-0.105, -0.07425, 0.0]
      patch_file: "${MIMIC_DATA_DIR}/davison_testseq/known_patch3.pgm"
