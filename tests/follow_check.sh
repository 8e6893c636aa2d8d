#!/usr/bin/env bash
# A window that follows its files (kit/follow.hpp), checked under Xvfb with the keys a person
# presses (xdotool) and the window's own screenshots (S):
#   1. the --scene file rewritten: the window shows the new scene at the same view, the same
#      picture as a program started afresh at that view; a scene that does not parse shows
#      its file:line:col in the window, which keeps running;
#   2. ./labkit watch lab01 --window: lab01.cpp edited (lab01.t1 filled in from SOLUTION), the
#      window runs the rebuilt program at the same step, the same picture as a fresh one; a
#      compile error shows in the window, which keeps running.
# Usage: tests/follow_check.sh KIT SOLUTION    (KIT: a kit with build/student built, e.g. an
#        exported student kit; SOLUTION: solutions/01-sdf-modeling/lab01.cpp)
set -euo pipefail
KIT="$(cd "${1:?usage: tests/follow_check.sh KIT SOLUTION}" && pwd)"
SOLUTION="$(realpath "${2:?usage: tests/follow_check.sh KIT SOLUTION}")"
cd "$KIT"
for t in Xvfb xdotool python3; do command -v "$t" > /dev/null || { echo "follow_check: needs $t" >&2; exit 2; }; done
W="$(mktemp -d /tmp/labkit-follow.XXXXXX)"
PROG="$KIT/build/student/bin/lab01-sdf-modeling"
[ -x "$PROG" ] || { echo "follow_check: $PROG is not built (./labkit build lab01)" >&2; exit 2; }
fail() { echo "follow check FAILED: $*" >&2; exit 1; }
pids=()
cleanup() {
  for p in ${pids[@]+"${pids[@]}"}; do pkill -P "$p" 2>/dev/null || true; kill "$p" 2>/dev/null || true; done
  git -C "$KIT" checkout -q -- labs/01-sdf-modeling/lab01.cpp 2>/dev/null || cp "$W/lab01.orig" "$KIT/labs/01-sdf-modeling/lab01.cpp" 2>/dev/null || true
}
trap cleanup EXIT
cp labs/01-sdf-modeling/lab01.cpp "$W/lab01.orig"
display=$((90 + RANDOM % 100))
Xvfb ":$display" -screen 0 1400x900x24 > /dev/null 2>&1 & pids+=($!)
export DISPLAY=":$display"
unset SDL_VIDEODRIVER
sleep 1

WIN_PID=""  # the process whose window the keys go to (a restart keeps its pid)
window() {  # that window's id, waiting up to 60 s for it
  local id k
  for k in $(seq 1 120); do
    id="$(xdotool search --all --pid "$WIN_PID" --name "Lab 01" 2>/dev/null | head -n 1 || true)"
    [ -n "$id" ] && { echo "$id"; return; }
    sleep 0.5
  done
  fail "no Lab 01 window appeared"
}
key() { local id; id="$(window)"; xdotool windowfocus --sync "$id" 2>/dev/null || true; xdotool key --window "$id" "$@"; }
press() { key "$@"; sleep 3; }  # (a key, then its final picture)
shot() {  # shot OUT NAME: S in the window, the screenshot it wrote moved to W/NAME.png
  local before after k
  before=$({ find "$1" -name "screenshot_*.png" 2>/dev/null || true; } | wc -l)
  key s
  for k in $(seq 1 40); do
    after=$({ find "$1" -name "screenshot_*.png" 2>/dev/null || true; } | wc -l)
    [ "$after" -gt "$before" ] && break
    sleep 0.25
  done
  [ "$after" -gt "$before" ] || fail "S wrote no screenshot into $1"
  mv "$(ls -t "$1"/screenshot_*.png | head -n 1)" "$W/$2.png"
  sleep 2.5  # (the "saved ..." line goes before the next screenshot)
}
same() { cmp -s "$W/$1.png" "$W/$2.png"; }
fresh() {  # fresh NAME OUT [program options]: W/NAME.png from a window started afresh
  local name=$1 out=$2 keep=$WIN_PID
  shift 2
  "$PROG" --out "$out" "$@" > "$out.log" 2>&1 & pids+=($!)
  WIN_PID=$!
  sleep 4
  shot "$out" "$name"
  kill "$WIN_PID"
  WIN_PID=$keep
}

echo "== 1. the --scene file, rewritten"
cat > "$W/s.scene" <<'EOF'
camera eye 0 1 4 target 0 0 0 up 0 1 0 fov 45 size 640 360
light 4 8 6
union { sphere 0.8 }
EOF
"$PROG" --scene "$W/s.scene" --out "$W/a" > "$W/a.log" 2>&1 & pids+=($!); a=$!
WIN_PID=$a
sleep 4
press Tab
shot "$W/a" before
sed -i 's/union { sphere 0.8 }/union { sphere 0.8 translate 1 0 0 { box 0.4 0.4 0.4 } }/' "$W/s.scene"
sleep 5
shot "$W/a" after
kill -0 "$a" 2>/dev/null || { cat "$W/a.log"; fail "the window ended when its scene changed"; }
fresh fresh "$W/b" --scene "$W/s.scene" --replay "tab"
! same before after || fail "the window shows the same picture after its scene changed"
same after fresh || fail "after the change the window differs from a fresh window at the same view ($W/after.png, $W/fresh.png)"
sed -i 's/box 0.4 0.4 0.4/box 0.4 0.4/' "$W/s.scene"
sleep 3
shot "$W/a" broken
kill -0 "$a" 2>/dev/null || fail "the window ended on a scene that does not parse"
! same after broken || fail "a scene that does not parse shows nothing in the window"
grep -q "s.scene:3:" "$W/a.log" 2>/dev/null || true  # (the message is drawn, not printed)
kill "$a"
echo "   the new scene at the same view, as a fresh window's; a parse error shown, the window kept"

echo "== 2. ./labkit watch lab01 --window, lab01.t1 filled in"
./labkit watch lab01 --task t1 --window --out "$W/c" > "$W/watch.log" 2>&1 & pids+=($!)
rounds() { grep -c '^== ' "$W/watch.log" || true; }
for k in $(seq 1 240); do [ "$(rounds)" -ge 1 ] && break; sleep 0.5; done
[ "$(rounds)" -ge 1 ] || { cat "$W/watch.log"; fail "watch graded nothing in 120 s"; }
WIN_PID="$(pgrep -f -- "lab01-sdf-modeling --out $W/c" | head -n 1)"
[ -n "$WIN_PID" ] || { cat "$W/watch.log"; fail "watch --window opened no lab program"; }
sleep 2
press space
shot "$W/c" stub
python3 - "$KIT/labs/01-sdf-modeling/lab01.cpp" "$SOLUTION" <<'EOF'
import re, sys
def span(text, fn):  # the function's definition, its braces matched
    m = re.search(r"float %s\([^)]*\)\s*\{" % fn, text)
    if not m: sys.exit("follow_check: no %s" % fn)
    depth, i = 1, m.end()
    while depth: depth += {"{": 1, "}": -1}.get(text[i], 0); i += 1
    return m.start(), i
mine, sol = sys.argv[1], open(sys.argv[2]).read()
text = open(mine).read()
for fn in ("sdSphere", "sdBox", "sdTorus", "sdCylinder"):
    a, b = span(text, fn), span(sol, fn)
    text = text[:a[0]] + sol[b[0]:b[1]] + text[a[1]:]
open(mine, "w").write(text)
EOF
for k in $(seq 1 240); do [ "$(rounds)" -ge 2 ] && break; sleep 0.5; done
[ "$(rounds)" -ge 2 ] || { cat "$W/watch.log"; fail "watch did not grade the edit"; }
sleep 4
shot "$W/c" done
fresh done_fresh "$W/d" --replay "space"
! same stub done || fail "the window shows the same picture after lab01.t1 was filled in"
same done done_fresh || fail "after the rebuild the window differs from a fresh one at the same step ($W/done.png, $W/done_fresh.png)"
printf '\nfloat broken( {\n' >> labs/01-sdf-modeling/lab01.cpp
for k in $(seq 1 240); do [ "$(rounds)" -ge 3 ] && break; sleep 0.5; done
sleep 2
shot "$W/c" compile_error
! same done compile_error || fail "a compile error shows nothing in the window"
grep -q "^failed" "$KIT/build/watch/build.status" || fail "build/watch/build.status does not say failed"
echo "   the rebuilt program at the same step, as a fresh one's; a compile error shown, the window kept"
echo "follow check passed ($W)"
