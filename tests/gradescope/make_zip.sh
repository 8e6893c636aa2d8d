#!/usr/bin/env bash
# Builds the Gradescope autograder zip: setup.sh and run_autograder at its root, beside the kit's
# source without solutions/ (and without build/, out/, .git).
set -euo pipefail

usage() {
    cat <<'HELP'
Usage: tests/gradescope/make_zip.sh [--out FILE] [LAB...]

Writes FILE (default out/autograder.zip) to upload as a Gradescope "Zip file upload" autograder.
LAB (lab01, 01 or 1): the labs this assignment grades. They are written to autograder_labs in
the zip; a listed lab the student does not hand in scores 0. Without LAB, every labNN.cpp
handed in is graded.

The kit's labs/ files go in as they are in this tree and must be the untouched skeleton: they
are what a lab that is not handed in is built from. Hidden tests ([hidden] tag) are shown to
students only after the due date; keep their sources out of the student kit.
HELP
}

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
zipfile="$root/out/autograder.zip"
labs=()
while [[ $# -gt 0 ]]; do
    case $1 in
        -h|--help) usage; exit 0 ;;
        --out) [[ $# -ge 2 ]] || { echo "make_zip: --out needs a file" >&2; exit 2; }; zipfile=$2; shift ;;
        -*) echo "make_zip: unknown option $1 (see --help)" >&2; exit 2 ;;
        *)
            digits=${1#lab}; digits=${digits%%-*}
            [[ $digits =~ ^[0-9]{1,2}$ ]] || { echo "make_zip: '$1' is not a lab" >&2; exit 2; }
            lab="lab$(printf %02d "$((10#$digits))")"
            [[ -f $root/tests/${lab}_test.cpp ]] || { echo "make_zip: no tests/${lab}_test.cpp" >&2; exit 2; }
            labs+=("$lab") ;;
    esac
    shift
done
mkdir -p "$(dirname "$zipfile")"
zipfile="$(cd "$(dirname "$zipfile")" && pwd)/$(basename "$zipfile")"

if git -C "$root" rev-parse --git-dir > /dev/null 2>&1 &&
   ! git -C "$root" diff --quiet HEAD -- labs 2>/dev/null; then
    echo "make_zip: warning: labs/ differs from the last commit; the zip should carry the untouched skeleton" >&2
fi

stage=$(mktemp -d "${TMPDIR:-/tmp}/labkit-zip.XXXXXX")
trap 'rm -rf "$stage"' EXIT
tar -C "$root" --exclude=./build --exclude=./out --exclude=./.git --exclude=./solutions \
    --exclude=./node_modules --exclude=./slides/figures --exclude=./slides/build -cf - . |
    tar -C "$stage" -xf -
cp "$root/tests/gradescope/setup.sh" "$root/tests/gradescope/run_autograder" "$stage/"
chmod +x "$stage/setup.sh" "$stage/run_autograder"
[[ ${#labs[@]} -eq 0 ]] || echo "${labs[*]}" > "$stage/autograder_labs"

rm -f "$zipfile"
if command -v zip > /dev/null; then
    (cd "$stage" && zip -qr "$zipfile" .)
elif command -v python3 > /dev/null; then
    (cd "$stage" && python3 -m zipfile -c "$zipfile" $(ls -A))
else
    (cd "$stage" && cmake -E tar cf "$zipfile" --format=zip $(ls -A))
fi
echo "make_zip: wrote $zipfile (${labs[*]:-every lab handed in})"
