#!/usr/bin/env bash
# Gradescope image setup (runs once, as root, on Ubuntu 22.04): installs the kit's packages,
# adds the unprivileged "student" user, and builds the kit and the skeleton's tests ahead.
set -euo pipefail

if [[ ${1:-} == -h || ${1:-} == --help ]]; then
    cat <<'HELP'
Usage: setup.sh     (Gradescope runs it from the autograder zip while building the image)

Installs cmake g++ make pkg-config libsdl2-dev libcairo2-dev libglm-dev libopenimageio-dev
catch2 with apt-get, creates the user "student" that run_autograder runs the tests as, and
builds the kit and every labNN_test from the skeleton in build/, so grading a submission only
recompiles the student's files. Ubuntu 22.04 has CMake 3.22 and OpenImageIO 2.2, the oldest
the kit supports.
HELP
    exit 0
fi

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)   # /autograder/source
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends \
    cmake g++ make pkg-config ca-certificates \
    libsdl2-dev libcairo2-dev libglm-dev libopenimageio-dev catch2

id student > /dev/null 2>&1 ||
    adduser student --no-create-home --disabled-password --gecos ""

# Build ahead; if this fails the image still works, run_autograder builds at grading time.
if ! bash "$here/tests/grading/grade.sh" --build-only --build-dir "$here/build/student" \
        --work "$here/build/grade"; then
    echo "setup.sh: warning: building the kit ahead failed; run_autograder will try again" >&2
fi
chmod -R a+rX "$here"
