#!/usr/bin/env bash
# The mutation check (docs/testing.md): plants each bug of tests/mutation/mutations.tsv, one at a
# time, in a copy of this tree, builds only the test targets the bug names, runs the unit and
# module tests that must catch it, and prints a table: bug, tests run, tests failed, caught.
#   bash scripts/mutation.sh                      # every bug of the list
#   bash scripts/mutation.sh innovation-sign ...  # only these
#   bash scripts/mutation.sh --list               # the list, nothing built
#   MUTATION_TESTS=REGEX MUTATION_TARGETS="T ..." MUTATION_CTEST_ARGS=-V \
#     bash scripts/mutation.sh NAME                 # other tests against NAME, e.g. an end-to-end
#                                                   # one, with its output (its figures) in the logs
# The copy and its build live in $MUTATION_DIR (default ${TMPDIR:-/tmp}/mimic_mutation); the
# tree itself is never touched. Before any bug is planted the same tests must pass on the
# unmodified copy, or "caught" would mean nothing. Exit status: 0 when every bug was caught,
# 1 when one was not, 2 on a usage or setup error.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
LIST="$ROOT/tests/mutation/mutations.tsv"
WORK="${MUTATION_DIR:-${TMPDIR:-/tmp}/mimic_mutation}"
JOBS="${JOBS:-2}"
SRC="$WORK/src"
# The build sits where the tree's own does (src/build), so that with CCACHE_BASEDIR every
# compile of an unchanged file is a ccache hit of the tree's own build.
BUILD="$SRC/build"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-/}"

die() { echo "mutation.sh: $*" >&2; exit 2; }
[[ -f "$LIST" ]] || die "no mutation list at $LIST"

# The list's rows (comments and blank lines dropped), filtered by the names on the command line.
mapfile -t ROWS < <(grep -v '^#' "$LIST" | grep -v '^[[:space:]]*$')
if [[ "${1:-}" == "--list" ]]; then
  printf '%s\n' "${ROWS[@]}" | awk -F'\t' '{printf "%-24s %-42s %s\n", $1, $2, $7}'
  exit 0
fi
if [[ $# -gt 0 ]]; then
  SELECTED=()
  for name in "$@"; do
    row="$(printf '%s\n' "${ROWS[@]}" | awk -F'\t' -v n="$name" '$1 == n')"
    [[ -n "$row" ]] || die "no bug named '$name' in $LIST (see --list)"
    SELECTED+=("$row")
  done
  ROWS=("${SELECTED[@]}")
fi

# Replaces the one occurrence of OLD by NEW in FILE (\n in either is a line break); fails when
# OLD occurs zero or several times, so a list that no longer matches the code is noticed.
plant() {
  python3 - "$1" "$2" "$3" <<'EOF'
import sys
path, old, new = sys.argv[1], sys.argv[2].replace("\\n", "\n"), sys.argv[3].replace("\\n", "\n")
text = open(path).read()
count = text.count(old)
if count != 1:
    sys.exit(f"mutation.sh: {path}: the text to replace occurs {count} times, expected once: {old!r}")
open(path, "w").write(text.replace(old, new))
EOF
}

# Builds TARGETS and runs ctest -R REGEX; prints "run failed" counts. Returns 3 when the build
# failed, 4 when the regex matched no test.
run_tests() {
  local targets="$1" regex="$2" log="$3"
  # shellcheck disable=SC2086
  if ! cmake --build "$BUILD" -j"$JOBS" --target $targets >"$log.build" 2>&1; then return 3; fi
  # shellcheck disable=SC2086
  ctest --test-dir "$BUILD" -R "$regex" -j"$JOBS" --timeout 600 ${MUTATION_CTEST_ARGS:-} \
    >"$log" 2>&1 || true
  local run failed
  run="$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\2/p' "$log")"
  failed="$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\1/p' "$log")"
  [[ -n "$run" && "$run" -gt 0 ]] || return 4
  echo "$run $failed"
}

echo "mutation.sh: copying $ROOT to $SRC"
mkdir -p "$SRC" "$BUILD"
# The copy becomes the working tree (uncommitted changes included): a file whose content
# differs is copied anew (so it is newer than its objects and is rebuilt), one that is the
# same is left alone (not rebuilt), one the tree no longer has is removed. The build stays.
python3 - "$ROOT" "$SRC" <<'EOF'
import filecmp, os, shutil, sys
root, src = sys.argv[1], sys.argv[2]
def skip(rel):
    top = rel.split(os.sep)[0]
    return top.startswith("build") or top == ".git"
wanted = set()
for d, dirs, files in os.walk(root):
    dirs[:] = [x for x in dirs if not skip(os.path.relpath(os.path.join(d, x), root))]
    for f in files:
        rel = os.path.relpath(os.path.join(d, f), root)
        if skip(rel):
            continue
        wanted.add(rel)
        dst = os.path.join(src, rel)
        if not os.path.exists(dst) or not filecmp.cmp(os.path.join(root, rel), dst, shallow=False):
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            shutil.copyfile(os.path.join(root, rel), dst)
            shutil.copymode(os.path.join(root, rel), dst)
for d, dirs, files in os.walk(src):
    dirs[:] = [x for x in dirs if not skip(os.path.relpath(os.path.join(d, x), src))]
    for f in files:
        rel = os.path.relpath(os.path.join(d, f), src)
        if not skip(rel) and rel not in wanted:
            os.remove(os.path.join(src, rel))
EOF
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$SRC" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" >"$WORK/cmake.log" 2>&1 ||
  die "cmake failed (see $WORK/cmake.log)"

# Other tests than the list's, for every bug run (see the usage above).
if [[ -n "${MUTATION_TESTS:-}" || -n "${MUTATION_TARGETS:-}" ]]; then
  [[ -n "${MUTATION_TESTS:-}" && -n "${MUTATION_TARGETS:-}" ]] ||
    die "MUTATION_TESTS and MUTATION_TARGETS go together"
  for i in "${!ROWS[@]}"; do
    ROWS[i]="$(awk -F'\t' -v OFS='\t' -v t="$MUTATION_TARGETS" -v r="$MUTATION_TESTS" \
      '{$5 = t; $6 = r; print}' <<<"${ROWS[i]}")"
  done
fi

# The clean copy first: every test of the list must pass before any bug is planted.
ALL_TARGETS="$(printf '%s\n' "${ROWS[@]}" | cut -f5 | tr ' ' '\n' | sort -u | paste -sd' ' -)"
ALL_REGEX="$(printf '%s\n' "${ROWS[@]}" | cut -f6 | sort -u | paste -sd'|' -)"
echo "mutation.sh: building and running the clean tests ($ALL_TARGETS)"
if ! clean="$(run_tests "$ALL_TARGETS" "$ALL_REGEX" "$WORK/clean.log")"; then
  die "the clean copy does not build or matches no test (see $WORK/clean.log*)"
fi
read -r clean_run clean_failed <<<"$clean"
[[ "$clean_failed" == 0 ]] ||
  die "$clean_failed of $clean_run tests fail without any bug planted ($WORK/clean.log)"
echo "mutation.sh: clean: $clean_run tests pass"

TABLE=()
missed=0
for row in "${ROWS[@]}"; do
  IFS=$'\t' read -r name file old new targets regex what <<<"$row"
  log="$WORK/$name.log"
  plant "$SRC/$file" "$old" "$new" || exit 2
  echo "mutation.sh: $name planted in $file; building $targets"
  result="$(run_tests "$targets" "$regex" "$log")" && status=0 || status=$?
  cp "$ROOT/$file" "$SRC/$file"  # the next bug starts from the clean tree
  case "$status" in
    0)
      read -r run failed <<<"$result"
      caught=$([[ "$failed" -gt 0 ]] && echo yes || echo NO)
      [[ "$caught" == yes ]] || missed=$((missed + 1))
      failing="$( (grep -o '\- [a-z]*\.[A-Za-z0-9_/.]*' "$log" || true) | sed 's/^- //' | head -3 |
        paste -sd, -)"
      TABLE+=("$(printf '%-24s %-40s %5s %6s  %-6s %s' "$name" "$file" "$run" "$failed" "$caught" "$failing")")
      ;;
    3) TABLE+=("$(printf '%-24s %-40s %5s %6s  %-6s %s' "$name" "$file" - - "build" "does not compile: fix the list")"); missed=$((missed + 1)) ;;
    *) die "$name: no test matched '$regex'" ;;
  esac
done

echo
printf '%-24s %-40s %5s %6s  %-6s %s\n' bug file run failed caught "first failing tests"
printf '%s\n' "${TABLE[@]}"
echo
if [[ "$missed" -gt 0 ]]; then
  echo "mutation.sh: $missed of ${#ROWS[@]} bugs were NOT caught (logs in $WORK)"
  exit 1
fi
echo "mutation.sh: all ${#ROWS[@]} bugs caught (logs in $WORK)"
