#!/usr/bin/env bash
# The classroom window of every lab, as a lecturer uses it, measured:
#   1. a scripted run of each lab at 1280x720 and 1920x1080, in normal and high contrast (C),
#      no display needed: the frames go to OUT/NN-SIZE[-hc]/, and --latency prints each key's
#      time to its answered, first and final picture (the summary lines: OUT/latency.txt).
#      The text check is on (LABKIT_TEXT_CHECK): any text drawn past its box fails the run
#      (OUT/clipped.txt counts them per run), and so does the "your code has not returned"
#      banner when the build is the solutions' (the engine's and the solutions' code never
#      raise it); each run's measured margin is in OUT/alarm.txt;
#   2. with Xvfb and xdotool: each lab's window opened, its heaviest view asked for, and Esc
#      pressed at once; the time from Esc to the end of the process goes to OUT/esc.txt.
# Usage: tests/window_check.sh [BUILD_DIR (build/solutions)] [OUT (out/window-check)]
set -euo pipefail
cd "$(dirname "$0")/.."
build="$(realpath -m "${1:-build/solutions}")"
out="$(realpath -m "${2:-out/window-check}")"
mkdir -p "$out"
: >"$out/latency.txt"; : >"$out/clipped.txt"; : >"$out/alarm.txt"
export LABKIT_TEXT_CHECK=1
solutions=0
grep -q '^LABKIT_SOLUTIONS:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null && solutions=1
started=$SECONDS

# labs=(lab program | a script through its views and keys | the key that opens its heaviest view)
source tests/window_scripts.sh

# scripted PROGRAM SIZE DIR LOG SCRIPT: one scripted run, with core dumps on; a crash prints the
# backtrace of every thread (gdb, from the core) into the log. Exit status: the program's.
scripted() {
  local program="$1" size="$2" dir="$3" log="$4" script="$5" rc=0 cores
  rm -rf "$dir" && mkdir -p "$dir.core"
  (cd "$dir.core" && ulimit -c unlimited 2>/dev/null
   SDL_VIDEODRIVER=dummy exec "$build/bin/$program" --window "$size" \
     --record "$dir" --script "$script" --latency) >"$log" 2>&1 || rc=$?
  cores=$(ls "$dir.core"/core* 2>/dev/null | head -n 1 || true)
  if [ -n "$cores" ] && command -v gdb >/dev/null; then
    gdb -q -batch -ex "thread apply all bt 25" "$build/bin/$program" "$cores" >>"$log" 2>&1 || true
  fi
  rm -rf "$dir.core"
  return "$rc"
}

failed=0
for entry in "${labs[@]}"; do
  IFS='|' read -r program script0 heavy <<<"$entry"
  for run in 1280x720 1920x1080 1280x720-hc 1920x1080-hc; do
    size="${run%-hc}" script="$script0"
    [ "$run" = "$size" ] || script="c $script0"  # high contrast from the first frame on
    dir="$out/${program%%-*}-$run"
    log="$dir.log"
    rc=0
    scripted "$program" "$size" "$dir" "$log" "$script" || rc=$?
    if [ "$rc" -gt 128 ]; then
      # A rare crash in the window's threads (issue "The lecture hall": seen once in about 140
      # runs, never reproduced on demand) kills the run by a signal: it is reported, with its
      # backtrace, and the run is made once more. A second crash, or any other failure, fails.
      echo "window check: $program at $size CRASHED (signal $((rc - 128))); its log and backtrace:" >&2
      sed 's/^/  | /' "$log" >&2
      cp "$log" "$dir.crash.log"
      rc=0
      scripted "$program" "$size" "$dir" "$log" "$script" || rc=$?
      [ "$rc" -ne 0 ] || echo "window check: $program at $size passed when run again" >&2
    fi
    if [ "$rc" -ne 0 ]; then
      echo "window check: $program at $run FAILED; see $log" >&2
      exit 1
    fi
    printf '%-24s %-13s %s\n' "$program" "$run" "$(grep '^latency summary' "$log")" \
      | tee -a "$out/latency.txt"
    clipped=$(grep -c '^clipped text' "$log" || true)
    printf '%-24s %-13s %s clipped texts\n' "$program" "$run" "$clipped" >>"$out/clipped.txt"
    if [ "$clipped" -gt 0 ]; then
      echo "window check: $program at $run drew $clipped texts past their boxes:" >&2
      grep '^clipped text' "$log" | sed 's/^/  | /' >&2
      failed=1
    fi
    printf '%-24s %-13s %s\n' "$program" "$run" "$(grep '^alarm margin' "$log" || echo 'alarm margin: no pass timed both')" \
      >>"$out/alarm.txt"
    if [ "$solutions" = 1 ] && grep -q '^alarm shown' "$log"; then
      echo "window check: $program at $run showed the 'has not returned' banner with the solutions' code:" >&2
      grep '^alarm shown' "$log" | sed 's/^/  | /' >&2
      failed=1
    fi
  done
done
echo "window check: the scripted runs took $((SECONDS - started)) s"
[ "$failed" = 0 ] || { echo "window check: FAILED (clipped text or a false alarm, above)" >&2; exit 1; }

if command -v xvfb-run >/dev/null && command -v xdotool >/dev/null; then
  : >"$out/esc.txt"
  for entry in "${labs[@]}"; do
    IFS='|' read -r program script heavy <<<"$entry"
    key="$heavy"
    # A real (virtual) display: SDL's own choice of driver, whatever the caller exported.
    env -u SDL_VIDEODRIVER xvfb-run -a -s "-screen 0 1280x720x24" bash -c '
      "$1" & pid=$!
      timeout 20 xdotool search --sync --onlyvisible --name "Lab" windowactivate --sync \
        >/dev/null 2>&1 || true
      sleep 1
      if ! kill -0 $pid 2>/dev/null; then echo "the window did not open"; exit 1; fi
      xdotool key "$2"; sleep 0.2
      t0=$(date +%s.%N); xdotool key Escape
      for i in $(seq 1 100); do kill -0 $pid 2>/dev/null || break; sleep 0.02; done
      if kill -0 $pid 2>/dev/null; then echo "still running 2 s after Esc"; kill -9 $pid; exit 1; fi
      echo "quit $(echo "$(date +%s.%N) - $t0" | bc) s after Esc"
    ' _ "$build/bin/$program" "$key" 2>/dev/null | sed "s/^/$program after key $heavy: /" \
      | tee -a "$out/esc.txt"
  done
fi
echo "window check: frames in $out/, latencies in $out/latency.txt"
