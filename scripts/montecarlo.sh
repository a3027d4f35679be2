#!/usr/bin/env bash
# The Monte-Carlo benchmark (docs/montecarlo.md): for every scene and config, simulate ->
# teleop -> eval -> refine -> eval of the refined run, then one table (markdown + CSV) and the
# CDF plot of map-point error (mimic_montecarlo).
#
#   scripts/montecarlo.sh --seeds 1-20 --config configs/paper.yaml [--config FILE ...]
#       [--paper_markers_seeds 1-10] [--ranges SCENARIO_WITH_RANDOM_SECTION] [--jobs N]
#       [--bin DIR] --out DIR
#
# --seeds: random scenes (mimic_simulate --random SEED), e.g. 1-20 or 1,4,7 or 1-3,9 (may be
#   empty with --paper_markers_seeds); --config: one or more, each flag may list several files;
#   --paper_markers_seeds: configs/scenarios/paper_markers.yaml rendered with these seeds;
#   --ranges: draw the random scenes from this file's `random:` section (default: the
#   built-in ranges, configs/scenarios/random.yaml); --jobs: scenes in parallel (default: the
#   core count); --bin: the executables (default build/bin).
# OUT/data/SCENE is each dataset (with scenario.yaml for a random one), OUT/runs/CONFIG/SCENE
# each run (run/, eval/, refine/, eval_refined/, *.log, status). A scene or run already
# complete in OUT is kept, so an interrupted set resumes where it stopped.
# Exit status: 0 when the table is written (failed runs are rows with their failure), 2 on bad
# arguments.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
fail() { echo "montecarlo.sh: $*" >&2; exit 2; }

# "1-3,7" -> "1 2 3 7"
expand_seeds() {
  local out=() part
  IFS=',' read -ra parts <<< "$1"
  for part in "${parts[@]}"; do
    if [[ "$part" =~ ^([0-9]+)-([0-9]+)$ ]]; then
      (( BASH_REMATCH[1] <= BASH_REMATCH[2] )) || fail "$2 $1: range $part runs backwards"
      out+=($(seq "${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}"))
    elif [[ "$part" =~ ^[0-9]+$ ]]; then
      out+=("$part")
    else
      fail "$2 $1: expected seeds like 1-20 or 1,4,7"
    fi
  done
  echo "${out[@]}"
}

SEEDS="" PM_SEEDS="" RANGES="" OUT="" BIN="build/bin" JOBS="$(nproc)"
CONFIGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) [ $# -ge 2 ] || fail "--seeds: needs a value"; SEEDS="$(expand_seeds "$2" --seeds)"; shift 2 ;;
    --paper_markers_seeds) [ $# -ge 2 ] || fail "--paper_markers_seeds: needs a value"
      PM_SEEDS="$(expand_seeds "$2" --paper_markers_seeds)"; shift 2 ;;
    --config) shift; [ $# -ge 1 ] && [[ "$1" != --* ]] || fail "--config: needs at least one file"
      while [ $# -gt 0 ] && [[ "$1" != --* ]]; do CONFIGS+=("$1"); shift; done ;;
    --ranges) [ $# -ge 2 ] || fail "--ranges: needs a file"; RANGES="$2"; shift 2 ;;
    --jobs) [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || fail "--jobs: needs a positive number"; JOBS="$2"; shift 2 ;;
    --bin) [ $# -ge 2 ] || fail "--bin: needs a folder"; BIN="$2"; shift 2 ;;
    --out) [ $# -ge 2 ] || fail "--out: needs a folder"; OUT="$2"; shift 2 ;;
    -h|--help) usage ;;
    *) fail "unknown argument '$1' (see --help)" ;;
  esac
done
[ -n "$OUT" ] || fail "--out: required"
[ ${#CONFIGS[@]} -gt 0 ] || fail "--config: required (one or more config files)"
[ -n "$SEEDS$PM_SEEDS" ] || fail "--seeds or --paper_markers_seeds: at least one scene"
for c in "${CONFIGS[@]}"; do [ -f "$c" ] || fail "--config $c: no such file"; done
[ -z "$RANGES" ] || [ -f "$RANGES" ] || fail "--ranges $RANGES: no such file"
for tool in simulate teleop eval refine montecarlo; do
  [ -x "$BIN/mimic_$tool" ] || fail "--bin $BIN: no mimic_$tool (build first: cmake --build build)"
done
PAPER_MARKERS=configs/scenarios/paper_markers.yaml
mkdir -p "$OUT/data" "$OUT/runs"

# The scenario a scene's dataset was rendered from (for mimic_eval --scenario).
scenario_of() { case "$1" in random_*) echo "$OUT/data/$1/scenario.yaml" ;; *) echo "$PAPER_MARKERS" ;; esac; }

simulate() {  # simulate SCENE
  local scene="$1" data="$OUT/data/$1" seed="${1##*_}"
  [ -f "$data/mav0/cam0/data.csv" ] && return 0
  case "$scene" in
    random_*) "$BIN/mimic_simulate" --random "$seed" ${RANGES:+--scenario "$RANGES"} --out "$data" --overwrite ;;
    *) "$BIN/mimic_simulate" --scenario "$PAPER_MARKERS" --seed "$seed" --out "$data" --overwrite ;;
  esac > "$OUT/data/$scene.log" 2>&1
}

# One config on one scene: teleop, eval, refine, eval of the refined run; `status` says "ok"
# or which stage failed.
run_config() {  # run_config SCENE CONFIG
  local scene="$1" config="$2" name data dir scenario
  name="$(basename "$config" .yaml)"
  data="$OUT/data/$scene"
  dir="$OUT/runs/$name/$scene"
  scenario="$(scenario_of "$scene")"
  [ "$(cat "$dir/status" 2>/dev/null)" = ok ] && return 0
  rm -rf "$dir"
  mkdir -p "$dir"
  stage() {  # stage NAME COMMAND...: runs it, logging to NAME.log; on failure notes it in status
    local stage_name="$1"; shift
    "$@" > "$dir/$stage_name.log" 2>&1 || {
      local rc=$?
      echo "failed at $stage_name (exit $rc; $dir/$stage_name.log)" > "$dir/status"
      return 1
    }
  }
  # teleop exits 1 when some frame failed its health check; its run folder is still complete
  # and is scored (the lost frames show in the table).
  "$BIN/mimic_teleop" --dataset "$data" --config "$config" --out "$dir/run" > "$dir/teleop.log" 2>&1 \
    || [ -f "$dir/run/summary.json" ] || { echo "failed at teleop ($dir/teleop.log)" > "$dir/status"; return 0; }
  stage eval "$BIN/mimic_eval" --run "$dir/run" --dataset "$data" --scenario "$scenario" --out "$dir/eval" || return 0
  stage refine "$BIN/mimic_refine" --run "$dir/run" --dataset "$data" --config "$config" --scenario "$scenario" \
    --out "$dir/refine" || return 0
  stage eval_refined "$BIN/mimic_eval" --run "$dir/refine" --dataset "$data" --scenario "$scenario" \
    --out "$dir/eval_refined" || return 0
  echo ok > "$dir/status"
}

run_scene() {  # run_scene SCENE
  local scene="$1" config
  if ! simulate "$scene"; then
    for config in "${CONFIGS[@]}"; do
      mkdir -p "$OUT/runs/$(basename "$config" .yaml)/$scene"
      echo "failed at simulate ($OUT/data/$scene.log)" > "$OUT/runs/$(basename "$config" .yaml)/$scene/status"
    done
    return 0
  fi
  for config in "${CONFIGS[@]}"; do run_config "$scene" "$config"; done
  echo "$(date +%H:%M:%S) $scene done"
}

SCENES=()
for s in $SEEDS; do SCENES+=("random_$s"); done
for s in $PM_SEEDS; do SCENES+=("paper_markers_$s"); done
start=$(date +%s)
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet HEAD 2>/dev/null || echo ' (with local changes)')"
echo "montecarlo.sh: ${#SCENES[@]} scenes x ${#CONFIGS[@]} configs, $JOBS in parallel, into $OUT"
# Children of this script only; an interrupt stops them and the set can be resumed.
trap 'kill $(jobs -p) 2>/dev/null; exit 130' INT TERM
running=0
for scene in "${SCENES[@]}"; do
  if [ "$running" -ge "$JOBS" ]; then wait -n || true; running=$((running - 1)); fi
  run_scene "$scene" &
  running=$((running + 1))
done
wait

title="# Monte-Carlo set: ${#SCENES[@]} scenes x ${#CONFIGS[@]} configs

$(date -u +%Y-%m-%d) at commit $commit; random seeds: ${SEEDS:-none}; paper_markers seeds: ${PM_SEEDS:-none};
configs: ${CONFIGS[*]}; ranges: ${RANGES:-built-in}; $(( $(date +%s) - start )) s."
"$BIN/mimic_montecarlo" --runs "$OUT/runs" --out "$OUT" --title "$title"
echo "table: $OUT/montecarlo.md, $OUT/montecarlo.csv; plot: $OUT/map_error_cdf.png"
