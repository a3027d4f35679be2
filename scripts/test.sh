#!/usr/bin/env bash
# Sets up and builds (scripts/setup.sh), then runs every test through ctest and prints its
# summary. Exits non-zero on any failure.
#   bash scripts/test.sh                 # all tests
#   bash scripts/test.sh -L core         # ctest arguments pass through (here: one label)
# Tests read ../shared/data (override with MIMIC_DATA_DIR); where it is absent they skip,
# except under CI=true, where a missing data folder fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cd build
ctest --output-on-failure -j"${JOBS:-2}" --timeout 600 "$@"
