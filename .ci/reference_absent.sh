#!/usr/bin/env bash
# reference_absent.sh KIT: an exported student kit holds none of the engine code that answers the
# graded tasks in source: no src/kit/reference/ sources, and none of the answers' distinctive
# lines in its code (src/, tests/, the lab programs). Task statements (the labs' headers, the
# skeletons' hints, READMEs) and the slides' lecture code are not searched. Lives in .ci/, which
# export-student leaves out, so the list itself is not shipped.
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
[ "$fail" -eq 0 ] && echo "reference_absent: no reference sources, none of ${#patterns[@]} answer lines in src/, tests/, labs/*/program/"
exit "$fail"
