#!/usr/bin/env bash
# Every task visible on its own: builds a lab's program from variants of its student file and
# compares the --headless figures byte for byte.
#   stub       the student file as committed (every task a stub)
#   solution   the reference solution
#   only-tK    the solution's tK, every other task a stub (the engine fills in the rest)
#   bug-tK     the solution with a deliberate bug in tK (solutions/NN-name/task_bugs.txt; bug-tK.2
#              its second, ...)
# A task passes when only-tK differs from stub in at least one figure (an optional xK that no
# --headless figure shows is said, not failed) and each of its bugs differs from solution in at
# least one. The student file is restored at the end, whatever happens.
#
# With --messages, each bug's variant also runs the lab's graded tests (one build: the program
# and the tests share the student's library) and tests/grading/task_messages.py checks that every
# failure names the call, the expected value and the student's; the "tB uses tA" variants check
# that B's failures send the student to A.
#
# Usage: tests/grading/task_figures.sh [--messages] NN [OUT]   (NN: 05, 06, ...; OUT: /tmp/task_figures)
# Instructors only (needs solutions/). Builds in build/student, one target, -j2.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
MESSAGES=0 messages_bad=0; [[ ${1:-} = --messages ]] && { MESSAGES=1; shift; }
[ $# -ge 1 ] || { echo "usage: tests/grading/task_figures.sh [--messages] NN [OUT]" >&2; exit 2; }
NN="${1:-}"; OUT="${2:-/tmp/task_figures}/lab$NN"
LAB="$(cd labs && ls -d "$NN"-* 2>/dev/null | head -1)"
[ -n "$LAB" ] || { echo "task_figures: no lab $NN in labs/ (there are: $(cd labs && ls -d [0-9]* | tr '\n' ' '))" >&2; exit 2; }
FILE="labs/$LAB/lab$NN.cpp"; SOL="solutions/$LAB/lab$NN.cpp"
[ -f "$SOL" ] || { echo "task_figures: $SOL is missing (this needs the instructor kit)" >&2; exit 2; }
git diff --quiet HEAD -- "$FILE" || { echo "task_figures: $FILE has uncommitted changes; commit or stash them first" >&2; exit 2; }
PROG="lab$NN-${LAB#*-}"
BUILD="$ROOT/build/student"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-/work}" SDL_VIDEODRIVER=dummy
STUB="$(mktemp)"
git show "HEAD:$FILE" > "$STUB"
trap 'git checkout -q HEAD -- "$FILE"; rm -f "$STUB"' EXIT

# The deliberate bugs, beside the solution (the student kit has neither): the format is in
# tests/grading/task_variant.py, which makes every variant.
BUGFILE="solutions/$LAB/task_bugs.txt"; [ -f "$BUGFILE" ] || BUGFILE=""
make_variant() { python3 tests/grading/task_variant.py "$STUB" "$SOL" "$NN" "$1" $BUGFILE; }
BUGS="$( [ -z "$BUGFILE" ] || python3 tests/grading/task_variant.py --list "$BUGFILE" | grep '^bug-' || true)"

TASKS="$(grep -oE "not_implemented\(\"lab$NN\.[tx][0-9]+\"\)" "$STUB" | sed -E 's/.*\.([tx][0-9]+).*/\1/' | sort -u)"
[ -d "$BUILD" ] || cmake --preset student >/dev/null
rm -rf "$OUT"; mkdir -p "$OUT"
start=$(date +%s)
run() {  # $1 = variant: build it and write its figures into $OUT/$1 (with --messages, a bug's
         # variant also runs the graded tests, whose failures must explain themselves)
  local targets=("$PROG") tests=0
  [[ $MESSAGES = 1 && $1 =~ ^(bug|uses)- ]] && { targets+=("lab${NN}_test"); tests=1; }
  [[ $1 = uses-* ]] && targets=("lab${NN}_test")
  make_variant "$1" > "$FILE"
  if ! cmake --build "$BUILD" --target "${targets[@]}" -j2 > "$OUT/$1.build.log" 2>&1; then
    echo "task_figures: $1 does not build (see $OUT/$1.build.log)" >&2; exit 1
  fi
  if [[ $1 != uses-* ]]; then
    "$BUILD/bin/$PROG" --headless --out "$OUT/$1" > "$OUT/$1.run.log" 2>&1 || { echo "task_figures: $1 failed to run (see $OUT/$1.run.log)" >&2; exit 1; }
  fi
  if [[ $tests = 1 ]]; then
    timeout 300 "$BUILD/bin/lab${NN}_test" "[lab$NN]" -r verdict > "$OUT/$1.tests.log" 2>&1 || true
    python3 tests/grading/task_messages.py "$NN" "$1" "$OUT/$1.tests.log" >> "$OUT/messages.txt" || messages_bad=1
  fi
}
differ() {  # figures of $1 that differ from $2's
  local n=0 f
  for f in "$OUT/$1"/*.png; do cmp -s "$f" "$OUT/$2/$(basename "$f")" || { n=$((n + 1)); echo -n "$(basename "$f" .png) " >&2; }; done
  echo "$n"
}
run stub; run solution
echo "lab$NN: $(ls "$OUT/stub"/*.png | wc -l) figures per variant; figures that differ:"
fail=0
for t in $TASKS; do
  run "only-$t"
  printf '  only-%-4s vs stub: ' "$t"; a=$(differ "only-$t" stub 2>"$OUT/d"); echo "$a ($(cat "$OUT/d"))"
  # (An optional task, xK, may show in the window or the --report only: said, not a failure.)
  if [ "$a" = 0 ] && [[ $t = x* ]]; then echo "    (lab$NN.$t is optional: no --headless figure shows it)"
  elif [ "$a" = 0 ]; then fail=1; fi
  for v in $(grep -E "^bug-$t(\.[0-9]+)?$" <<< "$BUGS"); do
    run "$v"
    printf '  %-9s vs solution: ' "$v"; b=$(differ "$v" solution 2>"$OUT/d"); echo "$b ($(cat "$OUT/d"))"
    [ "$b" -gt 0 ] || fail=1
  done
done
rm -f "$OUT/d"
if [[ $MESSAGES = 1 ]]; then
  for v in $(grep '^uses-' <<< "$(python3 tests/grading/task_variant.py --list "${BUGFILE:-/dev/null}")" || true); do run "$v"; done
  cat "$OUT/messages.txt"
  echo "lab$NN: $( [ $messages_bad = 0 ] && echo "every failure of every planted bug names the call, the expected value and yours" || echo "SOME FAILURE DOES NOT EXPLAIN ITSELF (BAD above)")"
  [ $messages_bad = 0 ] || fail=1
fi
echo "lab$NN: $( [ $fail = 0 ] && echo "every task changes a figure on its own, and so does its bug" || echo "SOME TASK IS INVISIBLE (0 above)") ($(( $(date +%s) - start )) s; figures in $OUT)"
exit $fail
