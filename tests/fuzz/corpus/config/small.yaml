%YAML:1.0
filter:
  sigma: 2.5
  v: [1, 2.5, -3]
  known_features:
    - {name: a, p_W_m: [0.61, 0.455, 2.0]}
base: x.yaml
