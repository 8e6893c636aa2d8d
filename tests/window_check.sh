#!/usr/bin/env bash
# The classroom window of every lab, as a lecturer uses it, measured:
#   1. a scripted run of each lab at 1280x720 and 1920x1080 (no display needed): the frames go
#      to OUT/NN-SIZE/, and --latency prints each key's time to its answered, first and final
#      picture; the summary line of each run is collected in OUT/latency.txt;
#   2. with Xvfb and xdotool: each lab's window opened, its heaviest view asked for, and Esc
#      pressed at once; the time from Esc to the end of the process goes to OUT/esc.txt.
# Usage: tests/window_check.sh [BUILD_DIR (build/solutions)] [OUT (out/window-check)]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/solutions}"
out="${2:-out/window-check}"
mkdir -p "$out"
: >"$out/latency.txt"

# lab program | a script through its views and keys | the key that opens its heaviest view
labs=(
  "lab01-sdf-modeling|space space y d y move:300,300 tab + c c h h|End"
  "lab02-ray-marching|space space end home g 5 enter y d y 1 move:300,300 2 tab|1"
  "lab03-gradient-normals|space space y d y move:300,300 tab tab tab end g 2 enter|Up"
  "lab04-metaballs|space space g 200 enter y d y move:300,300 wheel:300,300,1 end tab|1"
  "lab05-marching-cubes|space space g 100 enter end y d y move:300,300 tab|Tab"
  "lab06-pruning|space space end y d y move:300,300 tab|Tab"
)

for entry in "${labs[@]}"; do
  IFS='|' read -r program script heavy <<<"$entry"
  for size in 1280x720 1920x1080; do
    dir="$out/${program%%-*}-$size"
    rm -rf "$dir"
    log="$dir.log"
    if ! SDL_VIDEODRIVER=dummy "$build/bin/$program" --window "$size" --record "$dir" \
      --script "$script" --latency >"$log" 2>&1; then
      echo "window check: $program at $size FAILED; see $log" >&2
      exit 1
    fi
    printf '%-24s %-10s %s\n' "$program" "$size" "$(grep '^latency summary' "$log")" \
      | tee -a "$out/latency.txt"
  done
done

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
