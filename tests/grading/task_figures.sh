#!/usr/bin/env bash
# Every task visible on its own: builds a lab's program from variants of its student file and
# compares the --headless figures byte for byte.
#   stub       the student file as committed (every task a stub)
#   solution   the reference solution
#   only-tK    the solution's tK, every other task a stub (the engine fills in the rest)
#   bug-tK     the solution with one deliberate bug in tK (solutions/NN-name/task_bugs.txt)
# A task passes when only-tK differs from stub in at least one figure and bug-tK differs from
# solution in at least one. The student file is restored at the end, whatever happens.
#
# Usage: tests/grading/task_figures.sh NN [OUT]     (NN: 05, 06, ...; OUT: /tmp/task_figures)
# Instructors only (needs solutions/). Builds in build/student, one target, -j2.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
[ $# -ge 1 ] || { echo "usage: tests/grading/task_figures.sh NN [OUT]" >&2; exit 2; }
NN="$1"; OUT="${2:-/tmp/task_figures}/lab$NN"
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

# The deliberate bugs, beside the solution (the student kit has neither): one line per task,
# "task @@ text in the solution @@ what it becomes"; lines starting with # are comments.
BUGS=()
[ -f "solutions/$LAB/task_bugs.txt" ] && mapfile -t BUGS < <(grep -v '^#' "solutions/$LAB/task_bugs.txt" | grep .)

# A variant of the student file: $1 = stub | solution | only-tK | bug-tK.
make_variant() {
  python3 - "$STUB" "$SOL" "$NN" "$1" "${BUGS[@]+"${BUGS[@]}"}" <<'EOF'
import difflib, re, sys
stub_path, sol_path, nn, variant, *bugs = sys.argv[1:]
stub, sol = open(stub_path).read().splitlines(True), open(sol_path).read().splitlines(True)
if variant == "stub": out = stub
elif variant == "solution": out = sol
elif variant.startswith("only-"):
    task = variant[5:]
    out = []
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, stub, sol, autojunk=False).get_opcodes():
        ids = set(re.findall(r'lab%s\.([tx]\d+)' % nn, "".join(stub[i1:i2])))
        out += sol[j1:j2] if op != "equal" and ids == {task} else stub[i1:i2]
else:
    task = variant[4:]
    text = "".join(sol)
    for b in bugs:
        t, old, new = b.split(" @@ ", 2)
        if t == task:
            if text.count(old) != 1: sys.exit("task_figures: the bug for %s: %r is not once in %s" % (task, old, sol_path))
            text = text.replace(old, new)
            break
    else: sys.exit("task_figures: no bug listed for %s" % task)
    out = [text]
sys.stdout.write("".join(out))
EOF
}

TASKS="$(grep -oE "not_implemented\(\"lab$NN\.[tx][0-9]+\"\)" "$STUB" | sed -E 's/.*\.([tx][0-9]+).*/\1/' | sort -u)"
[ -d "$BUILD" ] || cmake --preset student >/dev/null
rm -rf "$OUT"; mkdir -p "$OUT"
start=$(date +%s)
run() {  # $1 = variant: build it and write its figures into $OUT/$1
  make_variant "$1" > "$FILE"
  if ! cmake --build "$BUILD" --target "$PROG" -j2 > "$OUT/$1.build.log" 2>&1; then
    echo "task_figures: $1 does not build (see $OUT/$1.build.log)" >&2; exit 1
  fi
  "$BUILD/bin/$PROG" --headless --out "$OUT/$1" > "$OUT/$1.run.log" 2>&1 || { echo "task_figures: $1 failed to run (see $OUT/$1.run.log)" >&2; exit 1; }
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
  [ "$a" -gt 0 ] || fail=1
  if printf '%s\n' "${BUGS[@]+"${BUGS[@]}"}" | grep -q "^$t @@ "; then
    run "bug-$t"
    printf '  bug-%-5s vs solution: ' "$t"; b=$(differ "bug-$t" solution 2>"$OUT/d"); echo "$b ($(cat "$OUT/d"))"
    [ "$b" -gt 0 ] || fail=1
  fi
done
rm -f "$OUT/d"
echo "lab$NN: $( [ $fail = 0 ] && echo "every task changes a figure on its own, and so does its bug" || echo "SOME TASK IS INVISIBLE (0 above)") ($(( $(date +%s) - start )) s; figures in $OUT)"
exit $fail
