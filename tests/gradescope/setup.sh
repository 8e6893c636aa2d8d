#!/usr/bin/env bash
# Gradescope image setup (runs once, as root, on Ubuntu 22.04): installs the kit's packages,
# adds the unprivileged "student" user, and builds the kit and the skeleton's tests ahead.
set -euo pipefail

if [[ ${1:-} == -h || ${1:-} == --help ]]; then
    cat <<'HELP'
Usage: setup.sh     (Gradescope runs it from the autograder zip while building the image)

Installs the packages of packages.txt (the kit's one list) with apt-get, creates the user
"student" that run_autograder runs the tests as, and builds the kit and the test programs of
the labs this autograder grades (autograder_labs, written by make_zip.sh LAB...; every lab when
it names none) in build/, so grading a submission only recompiles the student's files. Ubuntu 22.04 has CMake 3.22 and OpenImageIO 2.2, the oldest
the kit supports.
HELP
    exit 0
fi

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)   # /autograder/source
export DEBIAN_FRONTEND=noninteractive
apt-get update
# packages.txt: one package a line, # comments. (python3: the grader's helpers; runuser: util-linux.)
mapfile -t packages < <(sed 's/#.*//; s/[[:space:]]//g; /^$/d' "$here/packages.txt")
apt-get install -y --no-install-recommends ca-certificates python3 binutils "${packages[@]}"

id student > /dev/null 2>&1 ||
    adduser student --no-create-home --disabled-password --gecos ""

# Build ahead, only the labs this autograder grades; if this fails the image still works,
# run_autograder builds at grading time.
labs=()
[[ ! -f $here/autograder_labs ]] || read -r -a labs < "$here/autograder_labs" || true
if ! python3 "$here/tests/grading/grade.py" --build-only --build-dir "$here/build/student" \
        --work "$here/build/grade" ${labs[@]+"${labs[@]}"}; then
    echo "setup.sh: warning: building the kit ahead failed; run_autograder will try again" >&2
fi
chmod -R a+rX "$here"
