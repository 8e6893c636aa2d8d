#!/usr/bin/env bash
# Every task visible on its own: builds a lab program from variants of the student file and
# compares its --headless figures. Variants: the skeleton, the solution, "only tK" (the skeleton
# with task tK's bodies from the solution) and "bug tK" (the solution with one deliberate bug in
# tK). Each "only tK" must change a figure against the skeleton, each "bug tK" one against the
# solution. Usage: tests/grading/task_figures.sh NN   (needs solutions/ and build/student)
set -euo pipefail
cd "$(dirname "$0")/../.."

lab="${1:-}"
[[ "$lab" =~ ^[0-9][0-9]$ ]] || { echo "usage: $0 NN (a lab number, e.g. 04)" >&2; exit 2; }
src="$(ls labs/"$lab"-*/lab"$lab".cpp 2>/dev/null | head -1)"
sol="$(ls solutions/"$lab"-*/lab"$lab".cpp 2>/dev/null | head -1)"
[ -n "$src" ] && [ -n "$sol" ] || { echo "$0: no labs/$lab-*/lab$lab.cpp or no solutions/ for it" >&2; exit 2; }
git diff --quiet HEAD -- "$src" || { echo "$0: $src has changes not committed; commit or stash them first (this script overwrites it while it runs)" >&2; exit 2; }
target="lab$(basename "$(dirname "$src")")"  # lab04-metaballs
[ -d build/student ] || { echo "$0: no build/student; run ./labkit build first" >&2; exit 2; }

out="${TASK_FIGURES_OUT:-/tmp/task_figures}/lab$lab"
rm -rf "$out" && mkdir -p "$out/src"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
restore() {  # the student file as committed, and its program built from it again (not a variant's)
  git checkout -q HEAD -- "$src"
  cmake --build build/student --target "$target" -j2 >"$out/restore.build.log" 2>&1 \
    || echo "$0: rebuilding $target from $src failed: $out/restore.build.log" >&2
}
trap restore EXIT
trap 'exit 130' INT TERM

# Write the variants into $out/src/<name>.cpp.
python3 - "$lab" "$src" "$sol" "$out/src" <<'EOF'
import re, sys
lab, src, sol, dst = sys.argv[1:]
# One deliberate bug per task: (text in the solution's body, its replacement).
BUGS = {
    "03": {"t1": ("g[i] = ahead - behind;", "g[i] = behind - ahead;"),          # the normal points inward
           "t2": ("g[i] = f(p + e) - f0;", "g[i] = f(p + e) - f(p);"),          # 6 evaluations, not 4
           "x1": ("d(k.x, k.x, k.x)", "d(k.x, k.x, k.y)")},                     # a wrong corner
    "04": {"t1": ("b.r * b.r / max(", "b.r / max("),                            # r, not r^2
           "t2": ("float(i) + 0.5f, float(j) + 0.5f", "float(i), float(j)"),     # a corner, not the centre
           "t3": ("index |= 1 << k;", "index |= 1 << (3 - k);"),                # bits reversed
           "t4": ("(iso - fa) / (fb - fa)", "(iso - fa) / (fb + fa)"),          # a sign
           "t5": ("* 0.25f >= iso;", "* 0.25f < iso;")},                        # saddles the other way
}

def blocks(text):
    """Top-level function definitions: (first, last) lines, from the first line of the
    signature (at column 0) to the line that is exactly '}'."""
    lines = text.split("\n")
    out, start, body = [], None, False
    for i, l in enumerate(lines):
        code = l.split("//")[0].rstrip()
        if start is None:
            if code and not l[0].isspace() and not code.startswith(("#", "namespace", "}", "using")):
                start = i
        if start is not None and not body:
            if code.endswith(";"): start = None       # a declaration, not a definition
            elif code.endswith("{"): body = True
        elif body and l == "}":
            out.append((start, i)); start, body = None, False
    return lines, out

sl, sb = blocks(open(src).read())
ol, ob = blocks(open(sol).read())
assert len(sb) == len(ob), "the student file and the solution have different functions"
task_of = []
for (a, b) in sb:
    m = re.search(r"TODO\(lab%s\.([tx][0-9]+)\)" % lab, "\n".join(sl[a:b + 1]))
    task_of.append(m.group(1) if m else None)
tasks = sorted({t for t in task_of if t}, key=lambda t: (t[0] == "x", int(t[1:])))

def variant(only):
    """The student file with the bodies of the tasks in `only` taken from the solution."""
    out, last = [], 0
    for k, (a, b) in enumerate(sb):
        out += sl[last:a]
        oa, obb = ob[k]
        out += ol[oa:obb + 1] if task_of[k] in only else sl[a:b + 1]
        last = b + 1
    return "\n".join(out + sl[last:])

open(f"{dst}/stub.cpp", "w").write("\n".join(sl))
open(f"{dst}/full.cpp", "w").write(variant(set(tasks)))
for t in tasks:
    open(f"{dst}/only-{t}.cpp", "w").write(variant({t}))
    if t not in BUGS.get(lab, {}): continue
    old, new = BUGS[lab][t]
    full = variant(set(tasks))
    assert full.count(old) == 1, f"bug for {t}: '{old}' is not exactly once in the solution"
    open(f"{dst}/bug-{t}.cpp", "w").write(full.replace(old, new))
EOF

cmake -S . -B build/student -DLABKIT_SOLUTIONS=OFF >/dev/null
run() {  # build the variant as the student file, write its figures into $out/<name>
  local name="$1"
  cp "$out/src/$name.cpp" "$src"
  if ! cmake --build build/student --target "$target" -j2 >"$out/$name.build.log" 2>&1; then
    echo "variant $name does not build: $out/$name.build.log" >&2; exit 1
  fi
  SDL_VIDEODRIVER=dummy "build/student/bin/$target" --headless --out "$out/$name" >"$out/$name.log" 2>&1 \
    || { echo "variant $name: the program failed: $out/$name.log" >&2; exit 1; }
}
differ() {  # the figures of $1 that are not byte-identical to those of $2
  local a="$1" b="$2" f list=""
  for f in "$out/$a"/*.png; do
    cmp -s "$f" "$out/$b/$(basename "$f")" || list+="$(basename "$f" .png) "
  done
  echo "${list% }"
}

start=$SECONDS
run stub
run full
failed=0
printf '%-10s %-6s %s\n' variant result "figures that changed"
for f in "$out"/src/only-*.cpp "$out"/src/bug-*.cpp; do
  name="$(basename "$f" .cpp)"
  run "$name"
  against=stub; [[ "$name" == bug-* ]] && against=full
  changed="$(differ "$name" "$against")"
  if [ -n "$changed" ]; then result=ok; else result=FAIL; failed=1; changed="none (against $against)"; fi
  printf '%-10s %-6s %s\n' "$name" "$result" "$changed"
done
echo "lab$lab: figures in $out/, $((SECONDS - start)) s"
exit $failed
