%YAML:1.0
# configs/sensor_spec.yaml with the camera-inertial time offset t_d estimated online
# (docs/filter.md "Time offset"): for a live camera whose stamps are its arrival (a USB camera's
# 30-100 ms of latency), or any input whose camera and inertial clocks are not known to agree.
#   mimic_teleop --camera 0 --imu udp://0.0.0.0:7410 --config configs/time_offset.yaml --out RUN
base: sensor_spec.yaml

filter:
  time_offset:
    estimate: true
