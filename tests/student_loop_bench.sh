#!/usr/bin/env bash
# The student's loop, timed in a fresh student kit (the figures of README.student.md):
#   1. the first `./labkit build lab01` of a fresh export (one lab and what it needs);
#   2. save to verdict: an edit of lab01.cpp, then `./labkit grade lab01 --task t1`, N times;
#   3. save to verdict under `./labkit watch lab01 --task t1`: from the save to the round's
#      score line in watch's output, N times.
# Each edit changes the task's function (its body swapped between the skeleton's stub and the
# solution's code), so every round recompiles the file and the verdict changes.
#
# Usage: tests/student_loop_bench.sh [ROUNDS] [DIR]     (default 5 rounds, DIR a fresh temp dir)
# Instructors only (exports from this kit). Run it on a quiet machine: it reports wall times.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
ROUNDS="${1:-5}"
DIR="${2:-$(mktemp -d /tmp/labkit-loop.XXXXXX)}"
mkdir -p "$DIR"
[ -d "$ROOT/solutions" ] || { echo "student_loop_bench: needs the instructor's kit (solutions/)" >&2; exit 2; }
KIT="$DIR/kit"
rm -rf "$KIT"
"$ROOT/labkit" export-student "$KIT" > "$DIR/export.log" 2>&1 || { cat "$DIR/export.log"; exit 1; }
cd "$KIT"
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
stats() {  # min / median / max of the numbers in $@
  printf '%s\n' "$@" | sort -n | awk '{ v[NR] = $1 } END { printf "%.1f s / %.1f s / %.1f s", v[1], v[int((NR + 1) / 2)], v[NR] }'
}
echo "student_loop_bench: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), kit in $KIT"

# 1. the first build of one lab
t0=$(now)
/usr/bin/time -f "%U %S" -o "$DIR/build.cpu" ./labkit build lab01 > "$DIR/build.log" 2>&1 || { cat "$DIR/build.log"; exit 1; }
t1=$(now)
read -r u s < "$DIR/build.cpu"
echo "1. first ./labkit build lab01: $(secs "$t0" "$t1") s wall, $(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.0f", u + s }') s of CPU"

# The edit: lab01.t1's sdSphere, the stub's body and the solution's, in turn.
FILE=labs/01-sdf-modeling/lab01.cpp
python3 - "$FILE" "$ROOT/solutions/01-sdf-modeling/lab01.cpp" "$DIR" <<'EOF'
import re, sys
stub_path, sol_path, out = sys.argv[1:]
def span(text):  # sdSphere's definition, its braces matched
    m = re.search(r"float sdSphere\([^)]*\)\s*\{", text)
    if not m: sys.exit("student_loop_bench: no sdSphere")
    depth, i = 1, m.end()
    while depth: depth += {"{": 1, "}": -1}.get(text[i], 0); i += 1
    return m.start(), i
stub = open(stub_path).read(); sol = open(sol_path).read()
a, b = span(stub), span(sol)
open(out + "/stub.cpp", "w").write(stub)
open(out + "/done.cpp", "w").write(stub[:a[0]] + sol[b[0]:b[1]] + stub[a[1]:])
EOF
edit() { if [ $(($1 % 2)) -eq 1 ]; then cp "$DIR/done.cpp" "$FILE"; else cp "$DIR/stub.cpp" "$FILE"; fi; }

# 2. save, then grade one task
./labkit grade lab01 --task t1 > /dev/null 2>&1 || true  # the table, listed once
grade_times=()
for i in $(seq 1 "$ROUNDS"); do
  edit "$i"
  t0=$(now); ./labkit grade lab01 --task t1 > "$DIR/grade.$i.log" 2>&1 || true; t1=$(now)
  grade_times+=("$(secs "$t0" "$t1")")
  grep -q '^Score:' "$DIR/grade.$i.log" || { cat "$DIR/grade.$i.log"; exit 1; }
done
echo "2. save to verdict, ./labkit grade lab01 --task t1 (min / median / max of $ROUNDS): $(stats "${grade_times[@]}")"

# 3. save to verdict under watch
./labkit watch lab01 --task t1 > "$DIR/watch.log" 2>&1 &
watcher=$!
trap 'kill "$watcher" 2>/dev/null || true; pkill -P "$watcher" 2>/dev/null || true' EXIT
rounds() { grep -c '^== ' "$DIR/watch.log" || true; }
wait_round() {  # wait_round N: until watch has printed N rounds (60 s at most)
  local k=0
  while [ "$(rounds)" -lt "$1" ]; do sleep 0.05; k=$((k + 1)); [ $k -lt 1200 ] || { cat "$DIR/watch.log"; echo "watch printed no round" >&2; exit 1; }; done
}
wait_round 1
sleep 1  # (inotifywait is listening)
watch_times=()
for i in $(seq 1 "$ROUNDS"); do
  edit $((i + 1))
  t0=$(now); wait_round $((i + 1)); t1=$(now)
  watch_times+=("$(secs "$t0" "$t1")")
  sleep 0.5
done
echo "3. save to verdict, ./labkit watch lab01 --task t1 (min / median / max of $ROUNDS): $(stats "${watch_times[@]}")"
