#!/usr/bin/env bash
# The student kit, tried as a student would, by CI: exported from this kit, then
#   1. every command of its README, as written (the window under Xvfb for a few seconds), and
#      the window following its scene file and the rebuilt code (tests/follow_check.sh);
#   2. a compile error in lab01.cpp: `./labkit build` exits non-zero, shows the compiler's caret,
#      and the lab 01 program refuses to run instead of running the stale one;
#   3. the required tasks only (the solutions with the optional tasks left as stubs) score
#      full marks, the optional ones being extra credit;
#   4. the other machines: the kit holds the reference for x86_64 and aarch64; graded with
#      GCC 11 (Ubuntu 22.04's), Lab 04's required tasks score full marks again; cross-built
#      for aarch64, a lab program runs and the skeleton check passes under qemu-aarch64.
# Usage: tests/student_kit_check.sh [DIR]     (DIR: where to export; default a temporary folder)
set -euo pipefail
KIT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${1:-$(mktemp -d)/student-kit}"
export SDL_VIDEODRIVER=dummy
fail() { printf 'student kit check FAILED: %s\n' "$*" >&2; exit 1; }
step() { printf '\n== student kit: %s\n' "$*"; }

"$KIT/labkit" export-student "$dir"
cd "$dir"
[ ! -e solutions ] || fail "the export has solutions/"
# The engine's answers ship compiled: no reference source, none of the answers' lines.
[ ! -f "$KIT/.ci/reference_absent.sh" ] || bash "$KIT/.ci/reference_absent.sh" "$dir" \
  || fail "the export holds the engine's reference code in source"

step "1. the README's commands, as written"
# Every line of the README's ```sh blocks. A line that opens the window or runs until Ctrl-C
# must still be running after a few seconds (under Xvfb, with the real video driver).
mapfile -t commands < <(awk '/^```sh$/ {on=1; next} /^```$/ {on=0} on && NF' README.md)
[ ${#commands[@]} -ge 5 ] || fail "found only ${#commands[@]} commands in the README's sh blocks"
for line in "${commands[@]}"; do
  cmd="${line%%#*}"
  printf '$ %s\n' "$cmd"
  if [[ "$line" == *"Ctrl-C"* ]] || { [[ "$cmd" == build/student/bin/* ]] && [[ "$cmd" != *--headless* && "$cmd" != *--report* && "$cmd" != *--help* ]]; }; then
    (unset SDL_VIDEODRIVER; exec xvfb-run -a bash -c "$cmd") > "$dir/long.log" 2>&1 &
    pid=$!
    sleep 8
    kill -0 "$pid" 2>/dev/null || { cat "$dir/long.log"; fail "'$cmd' stopped within 8 s"; }
    pkill -P "$pid" 2>/dev/null || true; kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true
    pkill -f "inotifywait" 2>/dev/null || true
  else
    bash -c "$cmd" || fail "'$cmd' exited $?"
  fi
done

step "1b. the window follows the scene file and the code (tests/follow_check.sh, under Xvfb)"
bash "$KIT/tests/follow_check.sh" "$dir" "$KIT/solutions/01-sdf-modeling/lab01.cpp" \
  || fail "the window did not follow its scene file or the rebuilt code"

step "2. a compile error: the build says so and the stale program does not run"
cp labs/01-sdf-modeling/lab01.cpp /tmp/lab01.cpp.orig
sed -i '0,/not_implemented("lab01.t1");/s//return p.x +;/' labs/01-sdf-modeling/lab01.cpp
set +e
./labkit build > build-error.log 2>&1; rc=$?
set -e
cat build-error.log
[ "$rc" -ne 0 ] || fail "./labkit build exited 0 on a compile error"
grep -qE 'labs/01-sdf-modeling/lab01.cpp:[0-9]+:[0-9]+: error' build-error.log || fail "no file:line:col error shown"
grep -qE '^ +\| +\^' build-error.log || fail "no caret line shown"
set +e
build/student/bin/lab01-sdf-modeling --headless --out out/stale > stale.log 2>&1; rc=$?
set -e
cat stale.log
[ "$rc" -ne 0 ] && grep -q "last build" stale.log || fail "the stale lab 01 program ran after the failed build"
[ ! -e out/stale/lab01_render.png ] || fail "the stale program wrote figures"
cp /tmp/lab01.cpp.orig labs/01-sdf-modeling/lab01.cpp
./labkit build > /dev/null || fail "the build did not recover once the error was fixed"
build/student/bin/lab01-sdf-modeling --headless --out out/lab01 > /dev/null || fail "lab 01 does not run again"

step "3. the required tasks alone give full marks"
python3 "$KIT/tests/grading/required_only.py" "$KIT" "$dir/required-only"
./labkit grade --submission "$dir/required-only" > grade.log 2>&1 || { cat grade.log; fail "grade exited $?"; }
cat grade.log
score="$(grep -oE 'Score: [0-9.]+ / [0-9.]+' grade.log | tail -n 1)"
[ -n "$score" ] || fail "grade printed no 'Score: X / Y' line"
got="$(echo "$score" | awk '{print $2}')"; max="$(echo "$score" | awk '{print $4}')"
awk -v g="$got" -v m="$max" 'BEGIN { exit !(g == m && m > 0) }' || fail "required tasks only scored $score, not full marks"

step "4. GCC 11 and aarch64"
for cpu in x86_64 aarch64; do
  [ -f "src/kit/reference/lib/liblabkit_reference-$cpu-linux.a" ] || fail "no reference library for $cpu in src/kit/reference/lib/"
done
# (one lab, for CI's time: the kit and the reference library link as they do for all six)
CXX=g++-11 ./labkit grade --submission "$dir/required-only" --work "$dir/build/grade-gcc11" lab04 > grade-gcc11.log 2>&1 \
  || { cat grade-gcc11.log; fail "grade with GCC 11 exited $?"; }
grep -q 'CMAKE_CXX_COMPILER:[A-Z]*=.*g++-11$' "$dir/build/grade-gcc11/source/build/student/CMakeCache.txt" \
  || fail "the GCC 11 grade was not built with g++-11"
score11="$(grep -oE 'Score: [0-9.]+ / [0-9.]+' grade-gcc11.log | tail -n 1)"
echo "GCC 11, lab 04, the required tasks: $score11"
awk -v g="$(echo "$score11" | awk '{print $2}')" -v m="$(echo "$score11" | awk '{print $4}')" \
  'BEGIN { exit !(g == m && m > 0) }' || fail "graded with GCC 11 lab 04's required tasks scored '$score11', not full marks"
sysroot="${LABKIT_SYSROOT:-$dir/build/sysroot-arm64}"
bash cmake/aarch64-sysroot.sh "$sysroot"
LABKIT_SYSROOT="$sysroot" cmake -S . -B build/aarch64 --toolchain cmake/aarch64-linux-gnu.cmake > aarch64.log 2>&1 \
  || { cat aarch64.log; fail "the aarch64 configure failed"; }
grep "prebuilt for aarch64-linux" aarch64.log || fail "the aarch64 build does not use the aarch64 reference"
cmake --build build/aarch64 -j 2 --target lab04-metaballs lab04_test >> aarch64.log 2>&1 \
  || { tail -40 aarch64.log; fail "the aarch64 cross build failed"; }
qemu-aarch64 -L "$sysroot" build/aarch64/bin/lab04-metaballs --headless --out out/aarch64 > /dev/null \
  || fail "lab 04 built for aarch64 does not run under qemu"
ls out/aarch64/*.png > /dev/null 2>&1 || fail "lab 04 on aarch64 wrote no figures"
qemu-aarch64 -L "$sysroot" build/aarch64/bin/lab04_test -r skeleton-check | tail -n 1 \
  || fail "lab 04's skeleton check fails on aarch64"
echo "student kit check: all passed ($score with the required tasks only; $score11 for Lab 04 with GCC 11; aarch64 builds and runs)"
