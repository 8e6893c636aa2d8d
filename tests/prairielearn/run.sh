#!/usr/bin/env bash
# PrairieLearn's external grader entry point: grades the labNN.cpp files in /grade/student with
# the kit's harness (tests/grading/grade.py, as Gradescope's run_autograder does) and writes
# /grade/results/results.json in PrairieLearn's format (score 0-1, tests with points and
# max_points). Always writes results.json; always exits 0.
#
#   GRADE_ROOT   the grading folder (default /grade; set it to try it locally)
#   LABKIT_KIT   the kit, built ahead (default: the kit this script is in; the image's
#                /opt/implicit-lab)
#   LABKIT_AG_USER  the user the tests run as (default student, when run as root)
set -euo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi

root=${GRADE_ROOT:-/grade}
kit=${LABKIT_KIT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
results="$root/results" work="$root/work"
mkdir -p "$results" "$work"
rm -f "$results/results.json"
log="$work/grade.log"
finish() {
    [[ -s $results/results.json ]] ||
        python3 "$kit/tests/prairielearn/to_prairielearn.py" --error "$log" > "$results/results.json"
}
trap finish EXIT

labs=()
[[ ! -s $kit/autograder_labs ]] || read -r -a labs < "$kit/autograder_labs" || true
opts=(--submission "$root/student" --work "$work/grade" --out "$work/out")
[[ ! -f $kit/build/student/compile_commands.json ]] || opts+=(--prebuilt "$kit/build/student")
user=${LABKIT_AG_USER-student}
if [[ -n $user && $(id -u) == 0 ]] && id "$user" > /dev/null 2>&1; then
    opts+=(--as-user "$user"); chown "$user" "$work" 2> /dev/null || true
fi
rc=0
LABKIT_AUTOGRADER=1 python3 "$kit/tests/grading/grade.py" "${opts[@]}" ${labs[@]+"${labs[@]}"} > "$log" 2>&1 || rc=$?
cat "$log"
if [[ ( $rc == 0 || $rc == 3 ) && -s $work/out/results.json ]]; then  # (3: a lab did not compile; graded)
    python3 "$kit/tests/prairielearn/to_prairielearn.py" "$work/out/results.json" > "$results/results.json.new" &&
        mv "$results/results.json.new" "$results/results.json"
fi
exit 0
