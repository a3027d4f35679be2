%YAML:1.0
# Written by mimic in EuRoC's sensor.yaml format.
sensor_type: imu
comment: mimic interface accelerometer and gyroscope

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0,
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 200.0  # 0 = unknown

# inertial sensor noise model parameters (static)
gyroscope_noise_density: 0.002  # [ rad / s / sqrt(Hz) ]
gyroscope_random_walk: 1e-04  # [ rad / s^2 / sqrt(Hz) ]
accelerometer_noise_density: 0.02  # [ m / s^2 / sqrt(Hz) ]
accelerometer_random_walk: 0.001  # [ m / s^3 / sqrt(Hz) ]
