#!/usr/bin/env bash
# Grades the labs: builds the student build, runs each labNN_test with the "gradescope" reporter,
# writes OUT/results.json (Gradescope) and OUT/scores.md. The engine behind `./labkit grade`.
#
# Sections: arguments; small helpers (lab_points, json_text, synth); the tree to grade (copy,
# submission files); build and run each lab (compile errors, crashes and timeouts become
# results; a crash reruns the tests it cut off); results.json and scores.md.
set -euo pipefail

usage() {
    cat <<'EOF'
Usage: tests/grading/grade.sh [options] [LAB...]
       (normally run as: ./labkit grade [--submission DIR] [--out DIR] [LAB...])

Builds the labs from the student files, runs their graded tests and writes
  OUT/results.json   Gradescope's format (name, score, max_score, status, output, visibility)
  OUT/scores.md      a Markdown table: lab, task, test, points, status; totals per lab and overall
then prints the table and "Score: X / Y".

LAB is lab01, 01 or 1 (default: every lab; with --submission, every lab found in it).

Options
  --submission DIR   grade the labNN.cpp files found in DIR (at any depth) instead of your
                     working copy. They are copied into a copy of the kit (WORK/tree), so your
                     own files are never touched. A LAB named but not found in DIR scores 0.
  --out DIR          where results.json and scores.md go (default: out/grade)
  --work DIR         scratch space for the copy and the per-lab logs (default: build/grade)
  --timeout SECONDS  time limit for the tests of one lab (default: 120, or $LABKIT_TIMEOUT)
  --jobs N           parallel compile jobs (default: 2, or $LABKIT_JOBS)
  --in-place         with --submission: copy the files into THIS tree (Gradescope's
                     /autograder/source), not into a copy
  --build-dir DIR    build there with plain cmake (-DCMAKE_BUILD_TYPE=Release) instead of the
                     "student" preset in build/student
  --as-user USER     run the tests as USER (Gradescope runs them as "student", not root)
  --build-only       configure and build the labs' tests, grade nothing (used by setup.sh)
  --quiet            do not print the table
  -h, --help         this text

Exit status: 0 graded (whatever the score); 1 could not grade (the kit did not configure or
build, no labs); 2 bad arguments. A lab that does not compile, crashes or runs out of time is
graded (0 points, with the reason), not an error.
EOF
}

die() { echo "grade: $*" >&2; exit 2; }
say() { [[ $quiet == 1 ]] || echo "$@"; }

# --- arguments -------------------------------------------------------------------------------
tree=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
submission="" out="" work="" build_dir="" as_user="" in_place=0 build_only=0 quiet=0
timeout_s=${LABKIT_TIMEOUT:-120}
jobs=${LABKIT_JOBS:-2}
max_restarts=5
labs=()
named_labs=0
while [[ $# -gt 0 ]]; do
    case $1 in
        -h|--help) usage; exit 0 ;;
        --submission) [[ $# -ge 2 ]] || die "--submission needs a folder"; submission=$2; shift ;;
        --out) [[ $# -ge 2 ]] || die "--out needs a folder"; out=$2; shift ;;
        --work) [[ $# -ge 2 ]] || die "--work needs a folder"; work=$2; shift ;;
        --timeout) [[ $# -ge 2 && $2 =~ ^[0-9]+$ ]] || die "--timeout needs seconds"; timeout_s=$2; shift ;;
        --jobs) [[ $# -ge 2 && $2 =~ ^[0-9]+$ ]] || die "--jobs needs a number"; jobs=$2; shift ;;
        --build-dir) [[ $# -ge 2 ]] || die "--build-dir needs a folder"; build_dir=$2; shift ;;
        --as-user) [[ $# -ge 2 ]] || die "--as-user needs a user name"; as_user=$2; shift ;;
        --in-place) in_place=1 ;;
        --build-only) build_only=1 ;;
        --quiet) quiet=1 ;;
        -*) die "unknown option $1 (see --help)" ;;
        *)
            digits=${1#lab}; digits=${digits%%-*}
            [[ $digits =~ ^[0-9]{1,2}$ ]] || die "'$1' is not a lab (write lab01, 01 or 1)"
            labs+=("lab$(printf %02d "$((10#$digits))")"); named_labs=1 ;;
    esac
    shift
done
[[ -z $submission || -d $submission ]] || die "submission folder '$submission' does not exist"
[[ -n $submission ]] && submission=$(cd "$submission" && pwd)
abspath() { mkdir -p "$1" && (cd "$1" && pwd); }
out=$(abspath "${out:-$tree/out/grade}")
work=$(abspath "${work:-$tree/build/grade}")
logs="$work/logs"
rm -rf "$logs" && mkdir -p "$logs"

# --- small helpers ---------------------------------------------------------------------------
# lab_dir lab01 -> labs/01-sdf-modeling (relative to the tree), "" when there is none.
lab_dir() {
    local d
    for d in "$tree"/labs/"${1#lab}"-*/; do
        [[ -f "$d/$1.cpp" ]] && { d=${d%/}; echo "labs/${d##*/}"; return; }
    done
}
all_labs() {
    local f n
    for f in "$tree"/labs/[0-9][0-9]-*/lab[0-9][0-9].cpp; do
        [[ -f $f ]] || continue
        n=$(basename "$f" .cpp)
        [[ -f "$tree/tests/${n}_test.cpp" ]] && echo "$n"
    done
}
# The points a lab's tests carry: what a lab that could not run scores out of. From the tags of
# its test program when one was built before (setup.sh builds them on the skeleton), else from
# the [points=N] tags in its source.
lab_points() {
    local bin="$bdir/bin/$1_test"
    rm -f "$work/tags.txt"
    # (Catch's --list-tags exits with the number of tags, not 0.)
    [[ -x $bin ]] && { "$bin" --list-tags > "$work/tags.txt" 2>/dev/null || true; }
    if grep -q '^All available tags' "$work/tags.txt" 2>/dev/null; then
        awk '$2 ~ /^\[points=[0-9.]+\]$/ { split($2, p, /[=\]]/); s += $1 * p[2] } END { print s + 0 }' \
            "$work/tags.txt"
    else
        grep -o '\[points=[0-9.]*\]' "$tree/tests/$1_test.cpp" 2>/dev/null |
            awk -F'[=\\]]' '{ s += $2 } END { print s + 0 }'
    fi
}
# A file's text as the inside of a JSON string (valid UTF-8, escaped, \n line ends).
json_text() {
    iconv -f UTF-8 -t UTF-8 -c "$1" | tr -d '\000-\010\013\014\016-\037' |
        awk 'BEGIN { ORS = "" } { gsub(/\\/, "\\\\"); gsub(/"/, "\\\""); gsub(/\t/, "\\t");
                                   gsub(/\r/, ""); if (NR > 1) print "\\n"; print }'
}
# One Gradescope test entry on one line, for a result made here (no test binary ran).
# synth NAME MAX_SCORE OUTPUT_FILE [TAG...]
synth() {
    local name=$1 max=$2 file=$3 tags="" t
    shift 3
    for t in "$@"; do tags+="${tags:+, }\"$t\""; done
    printf '{"name": "%s", "score": 0, "max_score": %s, "status": "failed", "visibility": "visible", "tags": [%s], "output": "%s"}\n' \
        "$name" "$max" "$tags" "$(json_text "$file")"
}
# The test entries of a reporter file, one per line.
entries() { sed -n 's/^    \({.*}\),\{0,1\}$/\1/p' "$1"; }

# --- the tree to grade -----------------------------------------------------------------------
declare -A found=()
if [[ -n $submission ]]; then
    if [[ $in_place == 0 ]]; then
        # A copy of the kit in WORK/tree; tar keeps the times of unchanged files, so only what
        # changed is rebuilt. The student files are touched so that one left over from an
        # earlier submission is always rebuilt.
        mkdir -p "$work/tree"
        tar -C "$tree" --exclude=./build --exclude=./out --exclude=./.git \
            --exclude=./node_modules -cf - . | tar -C "$work/tree" -xf -
        tree="$work/tree"
        touch "$tree"/labs/[0-9][0-9]-*/lab[0-9][0-9].cpp 2>/dev/null || true
    fi
    # labNN.cpp at any depth of the submission; the shallowest copy wins.
    while IFS= read -r f; do
        n=$(basename "$f" .cpp)
        [[ -n ${found[$n]:-} ]] || found[$n]=$f
    done < <(find "$submission" -type f -name 'lab[0-9][0-9].cpp' -not -path '*/__MACOSX/*' \
                 -printf '%d %p\n' 2>/dev/null | sort -n | cut -d' ' -f2-)
fi
if [[ $named_labs == 0 ]]; then
    mapfile -t labs < <(all_labs)
    if [[ -n $submission && $build_only == 0 ]]; then
        handed_in=()
        for lab in "${labs[@]}"; do [[ -n ${found[$lab]:-} ]] && handed_in+=("$lab"); done
        labs=("${handed_in[@]}")
    fi
fi

build_rel=${build_dir:-build/student}
if [[ $build_rel = /* ]]; then bdir=$build_rel; else bdir="$tree/$build_rel"; fi

configure() {
    local minor
    minor=$(cmake --version | sed -n 's/^cmake version 3\.\([0-9]*\).*/\1/p')
    if [[ -z $build_dir && -f "$tree/CMakePresets.json" && ${minor:-0} -ge 25 ]]; then
        (cd "$tree" && cmake --preset student)
    elif [[ -n $build_dir ]]; then
        cmake -S "$tree" -B "$bdir" -DLABKIT_SOLUTIONS=OFF -DCMAKE_BUILD_TYPE=Release
    else
        # The preset's settings, for a CMake older than 3.25 (Ubuntu 22.04 has 3.22).
        cmake -S "$tree" -B "$bdir" -DLABKIT_SOLUTIONS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
    fi
}
build() { cmake --build "$bdir" -j "$jobs" --target "$@"; }

say "grade: configuring and building the kit (student build in ${bdir#"$tree"/})"
if ! configure > "$logs/configure.log" 2>&1 ||
   ! build labkit_kit labkit_grading > "$logs/kit.log" 2>&1; then
    cat "$logs/configure.log" "$logs/kit.log" 2>/dev/null | tail -n 40 >&2
    echo "grade: the kit itself did not configure or build (logs in $logs); nothing was graded" >&2
    exit 1
fi
if [[ $build_only == 1 ]]; then
    status=0
    for lab in "${labs[@]}"; do
        say "grade: building ${lab}_test"
        build "${lab}_test" > "$logs/$lab.build.log" 2>&1 || {
            tail -n 20 "$logs/$lab.build.log" >&2; status=1; }
    done
    exit $status
fi
if [[ ${#labs[@]} -eq 0 ]]; then
    if [[ -n $submission ]]; then
        echo "grade: no labNN.cpp (lab01.cpp, lab02.cpp, ...) found in $submission" >&2
    else
        echo "grade: this kit has no labs with graded tests" >&2
    fi
    exit 1
fi

# --- build and run each lab ------------------------------------------------------------------
entries_file="$work/entries.txt"
: > "$entries_file"
rundir=$(mktemp -d "${TMPDIR:-/tmp}/labkit-grade.XXXXXX")
trap 'rm -rf "$rundir"' EXIT
[[ -z $as_user ]] || chown "$as_user" "$rundir"
note="$work/note.txt"

for lab in "${labs[@]}"; do
    dir=$(lab_dir "$lab")
    if [[ -z $dir || ! -f "$tree/tests/${lab}_test.cpp" ]]; then
        echo "This kit has no $lab with graded tests." > "$note"
        synth "$lab: no such lab" 0 "$note" "$lab" >> "$entries_file"
        continue
    fi
    max=$(lab_points "$lab")
    if [[ -n $submission ]]; then
        src=${found[$lab]:-}
        if [[ -z $src ]]; then
            printf '%s.cpp was not found in the submission, so none of the tests of %s could run (0 of %s points).\nHand in your file %s/%s.cpp; its name must stay %s.cpp.\n' \
                "$lab" "$lab" "$max" "$dir" "$lab" "$lab" > "$note"
            synth "$lab: $lab.cpp not found" "$max" "$note" "$lab" >> "$entries_file"
            say "grade: $lab.cpp not found in the submission"
            continue
        fi
        cp "$src" "$tree/$dir/$lab.cpp"
        say "grade: $lab: grading ${src#"$submission"/}"
    fi

    say "grade: $lab: building ${lab}_test"
    if ! build "${lab}_test" > "$logs/$lab.build.log" 2>&1; then
        # Course words first (which file, which line), then the compiler's own.
        clean="$work/$lab.build.clean"
        grep -v -E '^(\[ *[0-9]+%\]|gmake|make)|Consolidate compiler|Built target' \
            "$logs/$lab.build.log" | sed "s#$tree/##g" > "$clean" || true
        {
            if grep -q 'Error running test executable' "$logs/$lab.build.log"; then
                echo "$lab.cpp compiled, but the test program stopped before any test could run (it crashed while starting: look at global variables and static initialisers)."
            else
                echo "$lab.cpp did not compile, so none of the tests of $lab could run (0 of $max points)."
            fi
            if grep -q -E '(error|undefined reference)' "$clean"; then
                echo
                echo "The first errors:"
                grep -E '(error|undefined reference)' "$clean" | head -n 8
            fi
            echo
            echo "The end of the compiler output:"
            tail -n 40 "$clean"
        } > "$note"
        synth "$lab: Compilation failed" "$max" "$note" "$lab" >> "$entries_file"
        say "grade: $lab: compilation failed"
        [[ $quiet == 1 ]] || grep -E '(error|undefined reference)' "$clean" | head -n 5 | sed 's/^/  /'
        continue
    fi

    say "grade: $lab: running the graded tests (time limit ${timeout_s} s)"
    # After a crash or a timeout the reporter marks the tests it did not reach "not run"; those
    # run again in a new process (up to $max_restarts times), so one crash costs one test.
    result="$rundir/$lab.json" spec="$rundir/$lab.spec"
    restarts=0 rc=0
    rm -f "$result" "$spec"
    : > "$work/$lab.entries"
    while true; do
        run=(timeout -k 10 "$timeout_s" env SDL_VIDEODRIVER=dummy
             "$bdir/bin/${lab}_test" -r gradescope -o "$result")
        [[ -f $spec ]] && run+=(-f "$spec")
        [[ -z $as_user ]] || run=(runuser -u "$as_user" -- "${run[@]}")
        rc=0
        # (The braces keep bash's own "Segmentation fault" line out of the terminal.)
        { (cd "$rundir" && "${run[@]}") >> "$logs/$lab.run.log" 2>&1; } 2> /dev/null || rc=$?
        [[ -s $result && $(tail -n 1 "$result") == "}" ]] || break
        entries "$result" > "$rundir/round"
        not_run='"output": "not run: the test program '
        if grep -q -F "$not_run" "$rundir/round" && [[ $restarts -lt $max_restarts ]]; then
            grep -v -F "$not_run" "$rundir/round" >> "$work/$lab.entries" || true
            # The names, unescaped from JSON, escaped for Catch's --input-file.
            grep -F "$not_run" "$rundir/round" |
                sed -E 's/^\{"name": "(([^"\\]|\\.)*)", .*$/\1/' |
                awk '{ out = ""; for (i = 1; i <= length($0); i++) { c = substr($0, i, 1)
                         if (c == "\\") { i++; c = substr($0, i, 1)
                             c = (c == "t") ? "\t" : (c == "n") ? " " : c }
                         out = out c } print out }' |
                sed 's/[]\\",[*~]/\\&/g' > "$spec"
            [[ -z $as_user ]] || chown "$as_user" "$spec"
            rm -f "$result"
            restarts=$((restarts + 1))
            continue
        fi
        cat "$rundir/round" >> "$work/$lab.entries"
        rm -f "$result"
        touch "$result.done"
        break
    done
    if [[ -f $result.done ]]; then
        rm -f "$result.done"
        cat "$work/$lab.entries" >> "$entries_file"
    else
        # The reporter writes its file even after a crash or a timeout; no file means the
        # program died hard (SIGKILL, a crash inside the crash handler, a broken binary).
        if [[ $rc == 124 || $rc == 137 ]]; then
            why="ran out of time (the limit is ${timeout_s} s for all tests of $lab): look for a loop that never ends"
        elif [[ $rc -gt 128 ]]; then
            why="crashed (signal $(kill -l $((rc - 128)) 2>/dev/null || echo $((rc - 128))))"
        else
            why="stopped with exit code $rc before it wrote its results"
        fi
        # Tests reported before the program died keep their result; the rest score 0.
        cat "$work/$lab.entries" >> "$entries_file"
        max=$(sed -E 's/^\{"name": "([^"\\]|\\.)*", "score": [^,]*, "max_score": ([^,]*),.*$/\2/' \
                  "$work/$lab.entries" | awk -v m="$max" '{ m -= $1 } END { print (m > 0 ? m : 0) }')
        { echo "The test program of $lab $why, so its tests could not be graded (0 of $max points)."
          if [[ -s "$logs/$lab.run.log" ]]; then echo; echo "Its last output:"; tail -n 30 "$logs/$lab.run.log"; fi
        } > "$note"
        synth "$lab: the tests did not finish" "$max" "$note" "$lab" >> "$entries_file"
    fi
done

# --- results.json and scores.md --------------------------------------------------------------
# Each entry line starts {"name": "...", "score": S, "max_score": M, "status": "...",
# "visibility": "..." (the reporter and synth() write them so); pull those out, tab-separated.
fields() {
    sed -E 's/^\{"name": "(([^"\\]|\\.)*)", "score": ([^,]*), "max_score": ([^,]*), "status": "([a-z]*)", "visibility": "([a-z_]*)".*$/\3\t\4\t\5\t\6\t\1/' "$entries_file"
}
# MODE=summary: "lab01: 5 / 6 points" lines; MODE=table: the Markdown table, columns aligned.
tabulate() {
    fields | awk -F'\t' -v mode="$1" '
        function unescape(s) { gsub(/\\"/, "\"", s); gsub(/\\t/, " ", s); gsub(/\\\\/, "\\", s); return s }
        function cell(s) { gsub(/\|/, "\\|", s); return s }
        function pts(s, m) { return m > 0 ? sprintf("%g / %g", s, m) : "info" }
        function row(a, b, c, d, e) { n++; A[n] = a; B[n] = b; C[n] = c; D[n] = d; E[n] = e }
        {
            name = unescape($5)
            lab = match(name, /^lab[0-9]+/) ? substr(name, RSTART, RLENGTH) : "-"
            task = "-"; if (match(name, /^lab[0-9]+\.[tx][0-9]+/)) task = substr(name, RSTART, RLENGTH)
            status = $3 (($4 == "visible") ? "" : ($4 == "after_due_date") ? " (shown after the due date)" : " (" $4 ")")
            if (!(lab in seen)) { seen[lab] = 1; order[++nlabs] = lab }
            rows[lab] = rows[lab] + 0; key = lab SUBSEP (++rows[lab])
            RA[key] = task; RC[key] = cell(name); RD[key] = pts($1, $2); RE[key] = status
            got[lab] += $1; max[lab] += $2; total += $1; totalmax += $2
        }
        END {
            if (mode == "summary") {
                for (i = 1; i <= nlabs; i++) printf "%s: %g / %g points\n", order[i], got[order[i]], max[order[i]]
                exit
            }
            row("lab", "task", "test", "points", "status"); row("---", "---", "---", "---", "---")
            for (i = 1; i <= nlabs; i++) {
                l = order[i]
                for (j = 1; j <= rows[l]; j++) { k = l SUBSEP j; row(l, RA[k], RC[k], RD[k], RE[k]) }
                row("**" l "**", "", "**total**", sprintf("**%g / %g**", got[l], max[l]), "")
            }
            row("**all**", "", "**total**", sprintf("**%g / %g**", total, totalmax), "")
            for (i = 1; i <= n; i++) {
                if (length(A[i]) > wa) wa = length(A[i]); if (length(B[i]) > wb) wb = length(B[i])
                if (length(C[i]) > wc) wc = length(C[i]); if (length(D[i]) > wd) wd = length(D[i])
                if (length(E[i]) > we) we = length(E[i])
            }
            fmt = "| %-" wa "s | %-" wb "s | %-" wc "s | %" wd "s | %-" we "s |\n"
            for (i = 1; i <= n; i++) {
                if (i == 2) printf "|%s|%s|%s|%s|%s|\n", dash(wa + 2), dash(wb + 2), dash(wc + 2), dash(wd + 2), dash(we + 2)
                else printf fmt, A[i], B[i], C[i], D[i], E[i]
            }
            printf "\nScore: %g / %g\n", total, totalmax
        }
        function dash(w,   s) { s = ""; while (w-- > 0) s = s "-"; return s }'
}

{
    printf '{\n  "execution_time": %s,\n  "output": "%s",\n  "tests": [\n' \
        "$SECONDS" "$(tabulate summary | awk 'BEGIN { ORS = "" } { if (NR > 1) print "\\n"; print }')"
    sed '$!s/$/,/; s/^/    /' "$entries_file"
    printf '  ]\n}\n'
} > "$out/results.json"
{
    echo "# Scores"
    echo
    tabulate table
} > "$out/scores.md"

if [[ $quiet == 0 ]]; then
    echo
    tabulate table
    echo
    echo "grade: wrote $out/results.json and $out/scores.md"
fi
exit 0
