#!/usr/bin/env bash
# Fuzzes the scene parser for a fixed time budget with libFuzzer + ASan + UBSan (clang-14 from
# Debian; libclang-rt-14-dev has the fuzzer runtime), from the seed corpus of the kit's scenes
# (tests/fuzz/seeds) and the committed finds (tests/fuzz/corpus). Prints the executions and the
# crashes; exits 1 when there was a crash (its input is kept in build/fuzz/crashes/).
#
#   tests/fuzz/run.sh [SECONDS]      # default 60
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SECONDS_BUDGET="${1:-60}"
OUT="$ROOT/build/fuzz"
CXX="${FUZZ_CXX:-clang++-14}"
if ! command -v "$CXX" >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "ok installed"; then
  if [ "$(id -u)" -eq 0 ] && [ -z "${FUZZ_CXX:-}" ]; then
    echo "fuzz: installing clang-14 and libclang-rt-14-dev (Debian)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev >/dev/null \
      || { apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
           clang-14 libclang-rt-14-dev >/dev/null; } || { echo "fuzz: apt-get install clang-14 failed" >&2; exit 2; }
  fi
  command -v "$CXX" >/dev/null || { echo "fuzz: $CXX not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
fi
mkdir -p "$OUT/work" "$OUT/crashes"

# The kit sources a scene tree goes through, wherever under src/ they live; every folder that
# holds a kit/ header folder is an include path.
sources=()
for name in scene_file scene scene_bounds camera glsl interval vm_file sdf; do
  f="$(find "$ROOT/src" -name "$name.cpp" | head -1)"
  [ -n "$f" ] || { echo "fuzz: src/**/$name.cpp not found" >&2; exit 2; }
  sources+=("$f")
done
includes=()
while IFS= read -r d; do includes+=("-I$(dirname "$d")"); done < <(find "$ROOT/src" -type d -name kit)

echo "fuzz: building $OUT/scene_fuzz ($CXX, -fsanitize=fuzzer,address,undefined)"
"$CXX" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -DGLM_FORCE_CTOR_INIT -DGLM_FORCE_SILENT_WARNINGS "${includes[@]}" -I"$ROOT/tests/fuzz" \
  "$ROOT/tests/fuzz/scene_fuzz.cpp" "${sources[@]}" -o "$OUT/scene_fuzz"

log="$OUT/fuzz.log"
set +e
(cd "$OUT" && ./scene_fuzz -max_total_time="$SECONDS_BUDGET" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -dict="$ROOT/tests/fuzz/scene.dict" -print_final_stats=1 -artifact_prefix="$OUT/crashes/" "$OUT/work" "$ROOT/tests/fuzz/seeds" \
  "$ROOT/tests/fuzz/corpus") >"$log" 2>&1
rc=$?
set -e
execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)"
crashes="$(find "$OUT/crashes" -type f -newer "$OUT/scene_fuzz" | wc -l)"
echo "fuzz: scene parser, ${SECONDS_BUDGET} s: ${execs:-0} executions, $crashes crashes (log: $log)"
if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
  grep -E "ERROR|SUMMARY|scene_fuzz:|runtime error" "$log" | head -20 >&2
  echo "fuzz: FAILED (exit $rc); the inputs are in $OUT/crashes/: add them to tests/fuzz/corpus/ once fixed" >&2
  exit 1
fi
[ "${execs:-0}" -gt 0 ] || { echo "fuzz: no execution counted (see $log)" >&2; exit 1; }
