#!/usr/bin/env bash
# The window's threads under a sanitizer: every lab's window script (tests/window_scripts.sh)
# run PASSES times at the WINDOW_SIZES in turn (1280x720 1920x1080), frames recorded, on a build made
# with ThreadSanitizer (LABKIT_TSAN) or AddressSanitizer (LABKIT_SANITIZE). Any report of the
# sanitizer, a crash or a non-zero exit fails; the reports are in OUT/NN-pass-P.log.
# Usage: tests/window_sanitize.sh BUILD_DIR [PASSES (3)] [OUT (out/window-sanitize)]
#   cmake -S . -B build/tsan -DLABKIT_TSAN=ON -DLABKIT_SOLUTIONS=ON -DLABKIT_TESTS=OFF \
#     -DLABKIT_ENGINE_CHECKS=OFF && cmake --build build/tsan --target lab01-sdf-modeling ...
set -euo pipefail
cd "$(dirname "$0")/.."
build="$(realpath -m "${1:?usage: tests/window_sanitize.sh BUILD_DIR [PASSES] [OUT]}")"
passes="${2:-3}"
out="$(realpath -m "${3:-out/window-sanitize}")"
source tests/window_scripts.sh
mkdir -p "$out"
export SDL_VIDEODRIVER=dummy
# halt_on_error=0: every race of a run is reported, then the run exits with 66.
export TSAN_OPTIONS="halt_on_error=0 exitcode=66 second_deadlock_stack=1 history_size=4 ${TSAN_OPTIONS:-}"
export ASAN_OPTIONS="detect_leaks=0 abort_on_error=0 ${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1 ${UBSAN_OPTIONS:-}"
started=$SECONDS failed=0 runs=0
read -r -a sizes <<<"${WINDOW_SIZES:-1280x720 1920x1080}"  # the passes take them in turn
for pass in $(seq 1 "$passes"); do
  size="${sizes[$(((pass - 1) % ${#sizes[@]}))]}"
  for entry in "${labs[@]}"; do
    IFS='|' read -r program script heavy <<<"$entry"
    log="$out/${program%%-*}-pass-$pass.log"
    rc=0
    "$build/bin/$program" --window "$size" --record "$out/frames" --script "$script" \
      >"$log" 2>&1 || rc=$?
    runs=$((runs + 1))
    reports=$(grep -c -E 'WARNING: ThreadSanitizer|ERROR: AddressSanitizer|runtime error:' "$log" || true)
    printf 'window sanitize: pass %d %-24s %-10s exit %d, %d reports\n' "$pass" "$program" "$size" "$rc" "$reports"
    if [ "$rc" -ne 0 ] || [ "$reports" -gt 0 ]; then
      failed=1
      grep -A30 -E 'WARNING: ThreadSanitizer|ERROR: AddressSanitizer|runtime error:' "$log" | head -80 | sed 's/^/  | /'
    fi
  done
done
rm -rf "$out/frames"
echo "window sanitize: $runs runs in $((SECONDS - started)) s, $([ $failed = 0 ] && echo 'no reports' || echo FAILED)"
exit $failed
