#!/usr/bin/env bash
# Regenerates the README's pictures from the demo's output (scripts/demo.sh):
#   docs/operator-view.png  the operator's view (paper Fig. 5): frame 500 of paper_robot's run
#   docs/robot-paths.png    the robot's path against the user's (paper Fig. 10)
#   docs/operator-page.png  the operator page in headless Chromium during the same run
#   bash scripts/pictures.sh            # runs the demo into out/demo first (about 1 minute)
#   bash scripts/pictures.sh DEMO_OUT   # takes an existing demo output folder instead
# The demo's own variables (DEMO_SKIP_SETUP, MIMIC_BIN) pass through. Fails, copying nothing,
# when a picture is missing (the page's needs Chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ge 1 ]; then
  OUT="$1"
else
  OUT="${DEMO_OUT:-out/demo}"
  DEMO_OUT="$OUT" bash scripts/demo.sh
fi
SOURCES=("$OUT/operator_view/frame_000500.png" "$OUT/robot_paths.png" "$OUT/operator_page.png")
TARGETS=(docs/operator-view.png docs/robot-paths.png docs/operator-page.png)
for s in "${SOURCES[@]}"; do
  [ -s "$s" ] || { echo "pictures: $s is missing (run scripts/demo.sh; the page needs chromium)" >&2; exit 2; }
done
for i in "${!SOURCES[@]}"; do
  cp "${SOURCES[$i]}" "${TARGETS[$i]}"
  echo "pictures: ${TARGETS[$i]} <- ${SOURCES[$i]}"
done
