%YAML:1.0
# random_smoke: the ranges of scripts/montecarlo.sh's smoke test (ctest -L montecarlo): the
# built-in ranges of random scenes (configs/scenarios/random.yaml, docs/simulator.md "Random
# scenes") with short walks, so that two seeds run through the whole pipeline in seconds.
#   mimic_simulate --random SEED --scenario configs/scenarios/random_smoke.yaml --out DIR
seed: 1
random:
  walk:
    duration_s: [8.0, 10.0]        # the walk's length [s]
    bootstrap_hold_s: [2.5, 3.0]   # standing still facing the screen at the start [s]
    away_count: [0, 0]             # no excursion turned away (they need more time)
