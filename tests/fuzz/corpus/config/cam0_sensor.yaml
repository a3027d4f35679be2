%YAML:1.0
# Written by mimic in EuRoC's sensor.yaml format.
sensor_type: camera
comment: mimic interface camera

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0,
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]

# Camera specific definitions.
rate_hz: 30.0  # 0 = unknown
resolution: [320, 240]
camera_model: pinhole
intrinsics: [195.0, 195.0, 162.0, 125.0]  # fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.1, 0.015, 0.0, 0.0]  # k1, k2, p1, p2

# Image formation (0 = unknown).
exposure_s: 0.02  # shutter time [s]
noise_sigma_grey: 2.0  # additive image noise std [grey levels]
