#!/usr/bin/env bash
# reference_absent.sh KIT: an exported student kit holds none of the engine code that answers the
# graded tasks in source: no src/kit/reference/ sources, none of the answers' distinctive
# lines in its code (src/, tests/, the lab programs), and no solution line in its slides (the
# students' decks). Task statements (the labs' headers, the skeletons' hints, READMEs) are not
# searched. Lives in .ci/, which export-student leaves out, so the list itself is not shipped;
# the solution lines come from the full kit this script sits in.
set -euo pipefail
kit="$1"
fail=0
left="$(find "$kit/src/kit/reference" -type f ! -path "*/lib/*" ! -name README.md)"
if [ -n "$left" ]; then echo "reference sources left in the student kit:"; echo "$left"; fail=1; fi
ls "$kit"/src/kit/reference/lib/liblabkit_reference-*.a >/dev/null || { echo "no prebuilt reference library"; fail=1; }
patterns=(
  'length(p) - r' 'abs(p) - b' 'length(xz(p)) - t.x' 'max(k - std::abs(a - b)' 'max(k - abs(a - b)'
  'p - c * glm::round(p / c)' 'transpose(R) * (p - t)' 'f(p / s) * s'
  't += d;' 't += d / ' 'float(i + 1) * dt' 'sdf(p + vec3(h, 0, 0)) - sdf(p - vec3(h, 0, 0))'
  '= f(p + e) - f0' '(b.r * b.r) / std::max(' '>= iso) c |= 1 << k' '(f[0] >= iso) | (f[1] >= iso) << 1'
  '< iso) c |= 1 << i' 't = (iso - va) / (vb - va);' 't = (iso - fa) / (fb - fa);'
  'b.lo >= a.hi' 'a.lo >= b.hi' 'a.lo * b.lo' 'sqrt(square(x) + square(y))'
)
args=()
for p in "${patterns[@]}"; do args+=(-e "$p"); done
# Code lines only: a header's comment that states a contract ("t += d") is the task statement.
hits="$(cd "$kit" && grep -rnF -I "${args[@]}" src tests labs/*/program | grep -vE '^[^:]+:[0-9]+:[[:space:]]*//' || true)"
if [ -n "$hits" ]; then echo "answers in source in the student kit:"; echo "$hits"; fail=1; fi
# The slides (the students' decks, audience.lua): no line of a solution (solutions/NN/labNN.cpp)
# of 25 characters or more that the skeleton does not have, anywhere in the kit's slides/.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
answers="$(mktemp)"
trim() { sed -e 's/^[[:space:]]*//' -e 's/[[:space:]]*$//' "$1"; }
for sol in "$root"/solutions/*/lab[0-9][0-9].cpp; do
  skel="$root/labs/$(basename "$(dirname "$sol")")/$(basename "$sol")"
  comm -23 <(trim "$sol" | awk 'length >= 25' | sort -u) <(trim "$skel" | sort -u)
done > "$answers"
[ -s "$answers" ] || { echo "no solution lines found under $root/solutions/ to look for"; fail=1; }
[ -d "$kit/slides" ] || { echo "the student kit has no slides/"; fail=1; }
slide_hits="$(cd "$kit" && grep -rnF -I -f "$answers" slides || true)"
if [ -n "$slide_hits" ]; then
  echo "solution lines in the student kit's slides ($(echo "$slide_hits" | wc -l)):"; echo "$slide_hits"; fail=1
fi
[ "$fail" -eq 0 ] && echo "reference_absent: no reference sources, none of ${#patterns[@]} answer lines in src/, tests/, labs/*/program/, none of $(wc -l < "$answers") solution lines in slides/"
rm -f "$answers"
exit "$fail"
