#!/usr/bin/env bash
# Sets up and builds (scripts/setup.sh), then runs every test through ctest and prints its
# summary. Exits non-zero on any failure.
#   bash scripts/test.sh                 # all tests
#   bash scripts/test.sh -L core         # ctest arguments pass through (here: one label)
#   BUILD_TYPE=asan bash scripts/test.sh # the suite under AddressSanitizer + UBSan (build-asan/):
#                                        # any report fails its test (docs/testing.md)
# Tests read ../shared/data (override with MIMIC_DATA_DIR); where it is absent they skip,
# except under CI=true, where a missing data folder fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ "${BUILD_TYPE:-}" = asan ]; then
  cd build-asan
  # A report ends the test with an error; leaks are reported at exit too. Slower: a longer
  # timeout per test.
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  ctest --output-on-failure -j"${JOBS:-2}" --timeout 3600 "$@"
else
  cd build
  ctest --output-on-failure -j"${JOBS:-2}" --timeout 600 "$@"
fi
