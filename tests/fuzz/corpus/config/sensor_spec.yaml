%YAML:1.0
# configs/paper.yaml with noise models that describe the sensors rather than the paper's
# tuning, and a tracker that warps its patches; every other key is paper.yaml's (`base:`,
# README "Configuration"). Measured with the smoother's consistency monitor in
# docs/smoother.md ("Verdicts") and docs/filter.md ("a drifting map"): the filter's NEES
# against the truth is consistent on the simulated runs, and the clean runs of faults_clean,
# paper_markers, paper_robot, map_growth and paper_rapid raise no inconsistent report.
#   mimic_teleop --dataset DIR --config configs/sensor_spec.yaml --out RUN --smoother
base: paper.yaml

frontend:
  matching:
    # Match each mapped feature's patch in the shape the view gives it (docs/frontend.md
    # "Patch warping"): the tracks then stay on their corner, and mimic_refine's map of
    # paper_markers is 0.007 m instead of 0.039 m.
    warp_patches: true

filter:
  measurement_noise:
    # The orientation sensor's error as its spec (the paper's Table I) gives it: 1 deg RMS
    # about the vertical, 0.25 deg about the horizontal axes [rad]. The paper's isotropic R_q
    # (0.34 deg per axis) gives an orientation NIS of 3.7 per dof on faults_clean.
    sigma_orientation_heading_rad: 0.01745
    sigma_orientation_tilt_rad: 0.004363
  process_noise:
    # The motion model's noise for the paper's rapid shake (configs/scenarios/paper_rapid.yaml).
    # It changes the acceleration by 7.7 m/s^2 and the angular rate by 0.65 rad/s RMS per 5 ms
    # accelerometer step. The model allows sigma * sqrt(nominal_period_s * dt) per step, so
    # these allow about half of that (3.9 m/s^2, 0.39 rad/s). With 100 and the paper's 9
    # (1.3 m/s^2, 0.12 rad/s) the accelerometer and gyro innovations reach 10-18 sigma there
    # and the monitor calls the clean run inconsistent. Larger values leave single map points
    # metres off (docs/filter.md). [m/s^3, rad/s^2]
    sigma_jerk_with_accelerometer_mps3: 300.0
    sigma_angular_accel_radps2: 30.0
    # The tracker's patch drift as a random walk of each mapped point [m/sqrt(s)]: the map's
    # covariance then does not shrink below its real error (docs/filter.md).
    sigma_point_drift_m_per_sqrt_s: 0.01
