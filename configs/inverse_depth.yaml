%YAML:1.0
# configs/sensor_spec.yaml with Civera et al.'s undelayed inverse-depth features instead of the
# paper's particle initializer, and the frame's matches tested together (1-point RANSAC) before
# the update (docs/filter.md "Feature initialization", "Outliers"). Not the recommended config:
# on the Monte-Carlo set (docs/montecarlo.md) its maps hold far fewer points over 0.2 m, but
# two of nine random walks (standing still after a turn to an unmapped wall) diverge.
#   mimic_teleop --dataset DIR --config configs/inverse_depth.yaml --out RUN
base: sensor_spec.yaml

filter:
  map:
    feature_initialization: "inverse_depth"
  outliers:
    one_point_ransac: true
