#!/usr/bin/env bash
# Grades the labs: the engine behind `./labkit grade` and Gradescope's run_autograder. Each
# graded test runs in a process of its own and reports over a channel only the grader holds;
# the points come from the instructor's table. The design: tests/grading/README.md.
#
# Sections: arguments; the instructor's table; the tree to grade (a copy without solutions/);
# build (the include rule, compile errors); run (one process per test, time limits, causes);
# results.json, scores.md, scores.tsv and the terminal.
set -euo pipefail
{  # The whole script is read before it runs: a file the tests write cannot change it midway.

usage() {
    cat <<'EOF'
Usage: ./labkit grade [options] [LAB...]          (tests/grading/grade.sh)

Builds the labs from the student files, runs each graded test in a process of its own and writes
  OUT/scores.md      the table (lab, task, test, points, status), then every failing test:
                     what it checked, expected and actual values, where to read about it
  OUT/results.json   the same for Gradescope (name, score, max_score, status, output)
then prints both to the terminal, ending with "Score: X / Y".

LAB is lab01, 01 or 1 (default: every lab; with --submission, every lab found in it).

Options
  --task TASK        only the tests of one task: t2, x1 or lab01.t2 (one lab)
  --class DIR        a whole class: one folder per submission in DIR (Gradescope's export, or
                     any folder of folders), one build, graded in parallel into out/class/:
                     grades.csv, summary.md (+ .png); --export-similarity OUT for MOSS and
                     JPlag (tests/grading/grade_class.py --help)
  --submission DIR   grade the labNN.cpp files found in DIR (at any depth) instead of your
                     working copy. They are compiled in a copy of the kit without solutions/
                     (WORK/source), so your own files are never touched.
  --out DIR          where scores.md and results.json go (default: out/grade)
  --work DIR         scratch space: the copy, its build, the logs (default: build/grade)
  --timeout SECONDS  the time of all tests of one lab together (default 300, $LABKIT_TIMEOUT)
  --test-timeout S   one test's limit when its tags name none (default 10; a test may carry
                     [timeout=30])
  --jobs N           parallel compile jobs (default 2, or $LABKIT_JOBS)
  --test-jobs N      graded tests run at once, each in its own process and folder (default:
                     2 for your own files, 1 for a --submission, whose time limits stay fair)
  --build-dir DIR    the build folder (default: build/student, or WORK/build for a submission)
  --as-user USER     run the tests as USER (Gradescope: "student", not root)
  --prebuilt BDIR    use the kit already built in BDIR (./labkit grade --class): the student's
                     file is compiled with BDIR's flags and linked with its link line into
                     WORK; BDIR is only read, so several graders can share it
  --metadata FILE    Gradescope's submission_metadata.json, for the late rule (policy.sh)
  --build-only       configure and build the labs' tests, grade nothing (used by setup.sh)
  --quiet            print only the score line
  -h, --help         this text

The rules: a student file may include its own lab header (labNN.hpp), the kit's headers
(src/kit/*.hpp) and the standard library; anything else is refused before compiling. A crash,
exit(), abort(), a stack overflow or a hang fails that one test, with the cause. Optional tasks
(xK) are extra credit: the required tasks (tK) alone give full marks, and the score is the
required score; extra credit is shown beside it (tests/grading/policy.sh can add it instead).
A task whose compiled code calls the engine's own answer (src/kit/reference/), starts a
program or a process, loads code, opens a socket or a file scores 0, with the call named.

Exit status: 0 graded (whatever the score); 3 graded, but a lab file did not compile (its tests
score 0; results.json is written all the same); 1 could not grade (the kit itself did not
configure or build); 2 bad arguments (a lab or task that does not exist, a folder without lab
files).
EOF
}

die() { echo "grade: $*" >&2; exit 2; }
# A whole class: tests/grading/grade_class.py (one build, every submission through this script).
for a in "$@"; do
    [[ $a != --class ]] || exec python3 "$(dirname "${BASH_SOURCE[0]}")/grade_class.py" "$@"
done
say() { [[ $quiet == 1 ]] || echo "$@"; }

# --- arguments -------------------------------------------------------------------------------
kit=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
submission="" out="" work="" build_dir="" as_user="" in_place=0 build_only=0 quiet=0 task=""
prebuilt="" metadata=""
lab_budget=${LABKIT_TIMEOUT:-300}
test_timeout=10
jobs=${LABKIT_JOBS:-2}
test_jobs=""
output_limit_kib=8192   # what one test may print (stdout and stderr), in KiB
labs=()
while [[ $# -gt 0 ]]; do
    case $1 in
        -h|--help) usage; exit 0 ;;
        --submission) [[ $# -ge 2 ]] || die "--submission needs a folder"; submission=$2; shift ;;
        --task) [[ $# -ge 2 ]] || die "--task needs a task (t1, x1 or lab01.t1)"; task=$2; shift ;;
        --out) [[ $# -ge 2 ]] || die "--out needs a folder"; out=$2; shift ;;
        --work) [[ $# -ge 2 ]] || die "--work needs a folder"; work=$2; shift ;;
        --timeout) [[ $# -ge 2 && $2 =~ ^[0-9]+$ && $2 -gt 0 ]] || die "--timeout needs seconds"; lab_budget=$2; shift ;;
        --test-timeout) [[ $# -ge 2 && $2 =~ ^[0-9]+$ && $2 -gt 0 ]] || die "--test-timeout needs seconds"; test_timeout=$2; shift ;;
        --jobs) [[ $# -ge 2 && $2 =~ ^[0-9]+$ ]] || die "--jobs needs a number"; jobs=$2; shift ;;
        --test-jobs) [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || die "--test-jobs needs a number (1 or more)"; test_jobs=$2; shift ;;
        --build-dir) [[ $# -ge 2 ]] || die "--build-dir needs a folder"; build_dir=$2; shift ;;
        --as-user) [[ $# -ge 2 ]] || die "--as-user needs a user name"; as_user=$2; shift ;;
        --prebuilt) [[ $# -ge 2 && -f $2/compile_commands.json ]] || die "--prebuilt needs a built kit (a folder with compile_commands.json)"; prebuilt=$(cd "$2" && pwd); shift ;;
        --metadata) [[ $# -ge 2 ]] || die "--metadata needs a file"; metadata=$2; shift ;;
        --in-place) in_place=1 ;;
        --build-only) build_only=1 ;;
        --quiet) quiet=1 ;;
        -*) die "unknown option $1 (see --help)" ;;
        *) labs+=("$1") ;;
    esac
    shift
done

# The labs of this kit: lab01 -> labs/01-sdf-modeling, with tests/lab01_test.cpp.
declare -A lab_dir=()
kit_labs=()
for f in "$kit"/labs/[0-9][0-9]-*/lab[0-9][0-9].cpp; do
    [[ -f $f ]] || continue
    n=$(basename "$f" .cpp)
    [[ -f "$kit/tests/${n}_test.cpp" ]] || continue
    d=${f%/*}; lab_dir[$n]="labs/${d##*/}"; kit_labs+=("$n")
done
[[ ${#kit_labs[@]} -gt 0 ]] || { echo "grade: this kit has no labs with graded tests" >&2; exit 1; }
named=()
for a in ${labs[@]+"${labs[@]}"}; do
    digits=${a#lab}; digits=${digits%%-*}
    n=""; [[ $digits =~ ^[0-9]{1,2}$ ]] && n="lab$(printf %02d "$((10#$digits))")"
    [[ -n $n && -n ${lab_dir[$n]:-} ]] || die "there is no lab '$a' (the labs: ${kit_labs[*]})"
    named+=("$n")
done
if [[ -n $task ]]; then
    if [[ $task =~ ^(lab[0-9]{2})\.([tx][0-9]+)$ ]]; then
        [[ -n ${lab_dir[${BASH_REMATCH[1]}]:-} ]] || die "there is no lab '${BASH_REMATCH[1]}' (the labs: ${kit_labs[*]})"
        [[ ${#named[@]} -eq 0 || " ${named[*]} " == *" ${BASH_REMATCH[1]} "* ]] || die "--task $task is not in ${named[*]}"
        named=("${BASH_REMATCH[1]}"); task=${BASH_REMATCH[2]}
    elif [[ $task =~ ^[tx][0-9]+$ ]]; then
        [[ ${#named[@]} -eq 1 ]] || die "--task $task needs one lab: ./labkit grade lab01 --task $task"
    else
        die "'$task' is not a task (write t2, x1 or lab01.t2)"
    fi
fi
[[ $in_place == 0 || -n ${LABKIT_AUTOGRADER:-} ]] ||
    die "--in-place copies a submission over this kit's own lab files; only run_autograder uses it"
if [[ -n $submission ]]; then
    [[ -d $submission ]] || die "the submission folder '$submission' does not exist"
    submission=$(cd "$submission" && pwd)
    [[ $submission != "$kit" ]] || die "--submission names this kit itself; to grade your own files, leave it out"
fi
abspath() { mkdir -p "$1" && (cd "$1" && pwd); }
out=$(abspath "${out:-$kit/out/grade}")
work=$(abspath "${work:-$kit/build/grade}")
case "$kit/" in "$work/"*) die "--work $work holds the kit: pick an empty folder" ;; esac
case "$work/" in "$kit/labs/"*|"$kit/src/"*|"$kit/tests/"*|"$kit/solutions/"*) die "--work must not be inside the kit's sources" ;; esac
[[ -z $(ls -A "$work") || -f "$work/.labkit-grade" ]] || die "--work $work is not empty and not a grading folder"
if [[ -n $build_dir ]]; then
    case "$(realpath -m "$build_dir")/" in "$kit/labs/"*|"$kit/src/"*|"$kit/tests/"*|"$kit/solutions/"*)
        die "--build-dir must not be inside the kit's sources" ;; esac
fi
touch "$work/.labkit-grade"
# One grader at a time in a work folder (its copy, its logs).
exec 8> "$work/.labkit-grade"
flock -n 8 || { echo "grade: waiting for the other grader using $work" >&2; flock 8; }
logs="$work/logs"
rm -rf "$logs" && mkdir -p "$logs"

# --- the instructor's table ------------------------------------------------------------------
# One row per graded test: lab, task, name, points, timeout, visibility, kind (required | extra).
# It is read from the test program itself, linked from the kit's tests with no lab code at all
# before any student file is copied in (LABKIT_TABLE_OUT: tests/grading/table.cpp lists every
# test case the program holds), so a name split over string literals or made by a macro is in it as the
# program runs it. Only tests declared in tests/labNN_test.cpp or tests/hidden/labNN_test.cpp
# count. The table is kept in the build (BDIR/table/), stamped with the tests' sources.
table() {  # table LAB LISTING
    LAB=$1 perl -ne '
        chomp; my ($name, $tags, $file) = split /\t/, $_, 3; $tags = lc($tags // "");
        next unless defined $file && $file =~ m{(^|/)tests/(hidden/)?\Q$ENV{LAB}\E_test\.cpp$};
        my ($t) = $tags =~ /\[([tx][0-9]+)\]/; my ($p) = $tags =~ /\[points=([0-9.]+)\]/;
        next unless defined $t && defined $p;
        my ($s) = $tags =~ /\[timeout=([0-9]+)\]/;
        printf "%s\t%s.%s\t%s\t%s\t%s\t%s\t%s\n", $ENV{LAB}, $ENV{LAB}, $t, $name, $p, $s // 0,
            $tags =~ /\[hidden\]/ ? "after_due_date" : "visible", $t =~ /^x/ ? "extra" : "required";' "$2"
}
table_file="$work/table.tsv"
: > "$table_file"

# --- the tree to grade -----------------------------------------------------------------------
tree=$kit
declare -A found=()
if [[ -n $submission ]]; then
    # labNN.cpp at any depth of the submission; the shallowest copy wins.
    while IFS= read -r f; do
        n=$(basename "$f" .cpp)
        [[ -n ${found[$n]:-} ]] || found[$n]=$f
    done < <(find "$submission" -type f -name 'lab[0-9][0-9].cpp' -not -path '*/__MACOSX/*' \
                 -printf '%d %p\n' 2>/dev/null | sort -n | cut -d' ' -f2-)
    if [[ -n $prebuilt ]]; then
        # The kit's sources are the prebuilt build's; the student's files go into WORK/src.
        tree=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$prebuilt/CMakeCache.txt")
        [[ -d $tree/tests/grading ]] || die "--prebuilt $prebuilt: its source folder '$tree' is gone"
    elif [[ $in_place == 0 ]]; then
        # A fresh copy of the kit without solutions/ (tar keeps the times, so the build in
        # WORK/build recompiles only what changed). Nothing the last submission left stays.
        mkdir -p "$work/source"
        find "$work/source" -mindepth 1 -maxdepth 1 ! -name build -exec rm -rf {} +
        tar -C "$kit" --exclude=./build --exclude=./out --exclude=./.git --exclude=./solutions \
            --exclude=./node_modules -cf - . | tar -C "$work/source" -xf -
        tree="$work/source"
    fi
fi
if [[ ${#named[@]} -gt 0 ]]; then
    labs=("${named[@]}")
elif [[ -n $submission && $build_only == 0 ]]; then
    labs=()
    for n in "${kit_labs[@]}"; do [[ -n ${found[$n]:-} ]] && labs+=("$n"); done
    if [[ ${#labs[@]} -eq 0 ]]; then
        echo "grade: no lab file (lab01.cpp, lab02.cpp, ...) in $submission; it holds:" >&2
        (cd "$submission" && find . -type f | sed 's|^\./|  |' | head -n 10) >&2
        exit 2
    fi
else
    labs=("${kit_labs[@]}")
fi

if [[ -n $prebuilt ]]; then bdir=$prebuilt
elif [[ -n $build_dir ]]; then bdir=$(abspath "$build_dir")
elif [[ -n $submission && $in_place == 0 ]]; then bdir="$work/source/build/student"  # as the kit's: ccache hits
else bdir="$tree/build/student"; fi
mkdir -p "$bdir"
# ... and in a build folder (./labkit watch and grade share build/student). A prebuilt build is
# only read: any number of graders share it.
if [[ -z $prebuilt ]]; then
    exec 7> "$bdir/.labkit-grade.lock"
    flock -n 7 || { echo "grade: waiting for the other grader building in $bdir" >&2; flock 7; }
fi
py_helper() { python3 "$tree/tests/grading/$1" "${@:2}"; }

# --- build -----------------------------------------------------------------------------------
if [[ -n $prebuilt ]]; then
    say "grade: using the kit built in $prebuilt"
else
say "grade: configuring and building the kit (${bdir#"$kit"/})"
fi
# Configured once: a build already configured from this tree, for the student files, with the
# tests, is not configured again (its own build step re-runs CMake when a CMake file changes).
# What CMake decides from files that exist (a hidden test, tests/hidden/labNN_test.cpp, joins
# its lab's program) is stamped, so a hidden test added since is configured in.
build_type=${LABKIT_BUILD_TYPE:-RelWithDebInfo}
configure_stamp() { echo "$tree"; ls "$tree/tests/hidden" 2> /dev/null || true; }
configured() {
    local c="$bdir/CMakeCache.txt" want
    [[ -f $c && -f $bdir/compile_commands.json ]] || return 1
    [[ $(cat "$bdir/.labkit-configured" 2> /dev/null) == "$(configure_stamp)" ]] || return 1
    for want in "CMAKE_HOME_DIRECTORY:INTERNAL=$tree" LABKIT_SOLUTIONS:BOOL=OFF LABKIT_TESTS:BOOL=ON \
                "CMAKE_BUILD_TYPE:STRING=$build_type"; do
        grep -qxF "$want" "$c" || return 1
    done
}
kit_failed() {  # the kit's own targets do not build: nothing can be graded
    cat "$logs/configure.log" "$logs/kit.log" 2>/dev/null | tail -n 40 >&2
    echo "grade: the kit itself did not configure or build (logs in $logs); nothing was graded" >&2
    exit 1
}
# (The kit's own targets are built with the first lab's test program; kit_built checks them
# apart only when that build fails, to tell the kit's failure from the student's file's.)
kit_built() { cmake --build "$bdir" -j "$jobs" --target labkit_kit labkit_grading > "$logs/kit.log" 2>&1; }
: > "$logs/configure.log"
if [[ -z $prebuilt ]] && ! configured && ! cmake -S "$tree" -B "$bdir" -DLABKIT_SOLUTIONS=OFF -DLABKIT_TESTS=ON \
        -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_BUILD_TYPE="$build_type" > "$logs/configure.log" 2>&1; then
    kit_failed
fi
[[ -n $prebuilt ]] || configure_stamp > "$bdir/.labkit-configured"

# The test program of LAB (a prebuilt build's are in WORK, the build's own in BDIR/bin).
bin_of() { if [[ -n $prebuilt ]]; then echo "$work/bin/${1}_test"; else echo "$bdir/bin/${1}_test"; fi; }
# The table of LAB, from its test program linked with no lab code (prebuilt.py table): the tests'
# sources alone decide it, whatever the lab file holds, even one that does not compile.
table_stamp() {
    local f
    for f in "$tree/tests/${1}_test.cpp" "$tree/tests/hidden/${1}_test.cpp" "$tree/tests/grading/table.cpp"; do
        [[ ! -f $f ]] || cat "$f"
    done | sha256sum | cut -c1-64
}
ensure_table() {  # ensure_table LAB -> appends LAB's rows to the table
    local lab=$1 stamp cache listing lister
    stamp=$(table_stamp "$lab")
    cache="$bdir/table/$lab.listing"
    if [[ ! -f $cache || $(cat "$cache.stamp" 2> /dev/null) != "$stamp" ]]; then
        [[ -z $prebuilt ]] || cache="$work/table/$lab.listing"   # (a prebuilt build is only read)
        mkdir -p "${cache%/*}"
        if [[ -z $prebuilt ]]; then
            # The test's own object (make -k: also when the lab file in the tree does not compile).
            local keep=(-- -k); grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja' "$bdir/CMakeCache.txt" && keep=(-- -k 0)
            cmake --build "$bdir" -j "$jobs" --target "${lab}_test" "${keep[@]}" > "$logs/$lab.table-build.log" 2>&1 || true
        fi
        lister="${cache%.listing}.bin"
        rm -f "$lister" "$cache"
        if ! py_helper prebuilt.py table "$bdir" "$lab" "$lister" > "$logs/$lab.table-link.log" 2>&1 ||
           ! ( cd "${cache%/*}" && LABKIT_TABLE_OUT="$cache" SDL_VIDEODRIVER=dummy timeout 60 "$lister" ) > "$logs/$lab.table-list.log" 2>&1; then
            [[ -n $prebuilt ]] || kit_built || kit_failed
            cat "$logs/$lab.table-build.log" "$logs/$lab.table-link.log" "$logs/$lab.table-list.log" 2> /dev/null | tail -n 30 >&2
            echo "grade: could not list the tests of $lab from its test program (logs in $logs); nothing was graded" >&2
            exit 1
        fi
        rm -f "$lister"
        echo "$stamp" > "$cache.stamp"
    fi
    table "$lab" "$cache" >> "$table_file"
}
for n in "${labs[@]}"; do ensure_table "$n"; done
# shellcheck disable=SC2034
declare -a T_lab T_task T_name T_points T_timeout T_vis T_kind
while IFS=$'\t' read -r l t nm p s v k; do
    T_lab+=("$l"); T_task+=("$t"); T_name+=("$nm"); T_points+=("$p"); T_timeout+=("$s")
    T_vis+=("$v"); T_kind+=("$k")
done < "$table_file"
for n in "${labs[@]}"; do
    grep -q "^$n"$'\t' "$table_file" || { echo "grade: $n's test program has no graded tests ([tK] or [xK] with [points=N])" >&2; exit 1; }
done
if [[ -n $task ]]; then
    lab=${named[0]}
    tasks=$(awk -F'\t' -v l="$lab" '$1 == l { sub(/^lab[0-9]+\./, "", $2); print $2 }' "$table_file" | sort -u | tr '\n' ' ')
    [[ " $tasks" == *" $task "* ]] || die "$lab has no task $task (its tasks: ${tasks% })"
    task="$lab.$task"
fi

# The records of the results, one per line: lab, task, name, score, max, status, visibility,
# kind (required | extra | note), the file with the output.
records="$work/records.tsv"
: > "$records"
notes="$work/notes"
rm -rf "$notes" && mkdir -p "$notes"
note_n=0
# (A test run beside others records into a file of its own, RUN_RECORD, merged in the table's order.)
record() {  # record LAB TASK NAME SCORE MAX STATUS VISIBILITY KIND TEXT
    local f
    if [[ -n ${RUN_RECORD:-} ]]; then f="$RUN_RECORD.txt"; else note_n=$((note_n + 1)); f="$notes/$note_n.txt"; fi
    printf '%s\n' "$9" > "$f"
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" "$6" "$7" "$8" \
        "$f" >> "${RUN_RECORD:-$records}"
}
# Every test of LAB in the table (of TASK if given) failed with TEXT (the lab could not run).
fail_all() {  # fail_all LAB TEXT
    local i
    for i in "${!T_name[@]}"; do
        [[ ${T_lab[$i]} == "$1" ]] || continue
        [[ -z $task || ${T_task[$i]} == "$task" ]] || continue
        record "$1" "${T_task[$i]}" "${T_name[$i]}" 0 "${T_points[$i]}" failed "${T_vis[$i]}" \
            "${T_kind[$i]}" "$2"
    done
}
lab_max() {  # the required points of LAB (of --task's task alone, when given)
    awk -F'\t' -v l="$1" -v t="$task" '$1 == l && $7 == "required" && (t == "" || $2 == t) { s += $4 }
                                        END { print s + 0 }' "$table_file"
}

# The compiler's flags for the student's file, from the build's compile_commands.json.
student_flags() {  # student_flags SOURCE
    awk -v f="$1" '/"command":/ { c = $0 } /"file":/ && index($0, "\"" f "\"") { print c; exit }' \
        "$bdir/compile_commands.json" |
        grep -oE '(-I|-isystem |-D|-std=)[^ ]+' | sed 's/\\"/"/g'
}
# The rule on includes: only the lab's own header, src/kit/*.hpp and the standard library,
# read from the compiler's own include tree (-H), so a macro or a path trick cannot hide one.
check_includes() {  # check_includes LAB SOURCE [BUILD_SOURCE] -> prints the refused includes
    local lab=$1 src=$2 as=${3:-$2} cxx own kitdir
    cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$bdir/CMakeCache.txt")
    own=$(realpath "$tree/${lab_dir[$lab]}/$lab.hpp")
    kitdir=$(realpath "$tree/src/kit")
    local flags=()
    mapfile -t flags < <(student_flags "$as")
    # (-isystem DIR arrives as one word "-isystem DIR": split it.)
    local args=() a
    for a in "${flags[@]}"; do
        if [[ $a == "-isystem "* ]]; then args+=(-isystem "${a#-isystem }"); else args+=("$a"); fi
    done
    "${cxx:-c++}" "${args[@]}" -E -H "$src" -o /dev/null 2> "$logs/$lab.includes.log" || true
    local line path real
    while IFS= read -r line; do
        path=${line#. }
        real=$(realpath -m "$path")
        [[ $real == "$own" ]] && continue
        [[ ${real%/*} == "$kitdir" && $real == *.hpp ]] && continue
        [[ $real =~ ^/usr/include/c\+\+/[0-9]+/ || $real =~ ^/usr/include/[a-z0-9_-]+-linux-gnu/c\+\+/[0-9]+/ ]] && continue
        [[ $real =~ ^/usr/lib/gcc/[^/]+/[0-9]+/include/ ]] && continue
        [[ $real =~ ^/usr/include/(assert|complex|ctype|errno|fenv|float|inttypes|iso646|limits|locale|math|setjmp|signal|stdalign|stdarg|stdbool|stddef|stdint|stdio|stdlib|string|tgmath|time|uchar|wchar|wctype)\.h$ ]] && continue
        echo "$path"
    done < <(grep -aE '^\. ' "$logs/$lab.includes.log")
    # A missing file is refused as well (fatal error: ...: No such file or directory).
    sed -n 's/^.*fatal error: \([^:]*\): No such file or directory$/\1 (not found)/p' "$logs/$lab.includes.log"
}

copy_in() {  # the submission's file over the tree's (a copy, or Gradescope's source)
    local lab=$1 dst="$tree/${lab_dir[$lab]}/$lab.cpp"
    # (prebuilt: into WORK/src, laid out as the kit, so a relative include finds nothing there)
    [[ -z $prebuilt ]] || { dst="$work/src/${lab_dir[$lab]}/$lab.cpp"; rm -rf "$work/src"; mkdir -p "${dst%/*}"; }
    cp "${found[$lab]}" "$dst"
}
build_lab() {  # build_lab LAB SOURCE: the test program, from the build's own commands
    local lab=$1
    if [[ -z $prebuilt ]]; then
        cmake --build "$bdir" -j "$jobs" --target "${lab}_test"
    else
        mkdir -p "$work/obj" "$work/bin"
        py_helper prebuilt.py compile "$bdir" "$lab" "$2" "$work/obj/$lab.o" &&
            py_helper prebuilt.py link "$bdir" "$lab" "$work/obj/$lab.o" "$(bin_of "$lab")"
    fi
}
object_of() { if [[ -n $prebuilt ]]; then echo "$work/obj/$1.o"; else py_helper prebuilt.py object "$bdir" "$1"; fi; }
# The engine's reference library the test program links (the kit's build, or the student kit's
# prebuilt one): every function it defines is an engine answer, but engine_allowed.txt.
reference_lib() {
    local a
    for a in $(cat "$bdir/CMakeFiles/${1}_test.dir/link.txt"); do
        [[ $a == *labkit_reference*.a ]] || continue
        [[ $a == /* ]] && echo "$a" || echo "$bdir/$a"
        return
    done
}
# What a task may not call, read from the compiled object: each finding zeroes its task (or
# the lab, for code outside every task's function), with the call named.
declare -A zero_reason=()
check_symbols() {  # check_symbols LAB
    local lab=$1 obj ref findings t sym kind why all=""
    obj=$(object_of "$lab") ref=$(reference_lib "$lab")
    findings=$(py_helper symbols.py --lab "$lab" --object "$obj" --header "$tree/${lab_dir[$lab]}/$lab.hpp" \
                   ${ref:+--reference "$ref" --reference-cache "$work/reference.symbols"} --allowed "$tree/tests/grading/engine_allowed.txt" 2> "$logs/$lab.symbols.log") ||
        { findings=""; echo "grade: $lab: could not read the symbols of $obj (see $logs/$lab.symbols.log)" >&2; }
    [[ -n $findings ]] || return 0
    while IFS=$'\t' read -r t sym kind; do
        case $kind in
            engine) why="$t calls $sym, the engine's answer: the task must compute its result itself" ;;
            system) why="$t calls $sym, which a graded task may not: no programs or processes started, no code loaded or compiled at run time, no system calls by number, no sockets, no files opened" ;;
            *) why="$lab.cpp has code that runs before the grader's guard is in place (a constructor with a priority, section $sym)" ;;
        esac
        [[ $t == "$lab" && $kind != startup ]] && why="$lab.cpp: code outside every task's function (run at start-up or through a table of functions) calls $sym; it counts against every task of $lab"
        zero_reason[$t]+="$why"$'\n'
        all+="  $why"$'\n'
    done <<< "$findings"
    record "$lab" "$lab" "$lab: calls the grader does not allow" 0 0 failed visible note "The compiled $lab.cpp calls what a graded task may not; each such task scores 0 (tests/grading/README.md, \"Answers from the engine score nothing\"):
$all"
    say "grade: $lab: calls not allowed: $(cut -f1,2 <<< "$findings" | tr '\t\n' ': ' )"
}

if [[ $build_only == 1 ]]; then
    status=0
    for lab in "${labs[@]}"; do
        say "grade: building ${lab}_test"
        cmake --build "$bdir" -j "$jobs" --target "${lab}_test" > "$logs/$lab.build.log" 2>&1 || {
            tail -n 20 "$logs/$lab.build.log" >&2; status=1; }
    done
    exit $status
fi

# Build every lab before any student code runs: code run by one lab's tests cannot change
# what another lab is built from. A failed build never leaves a binary that could run.
declare -A built=()
not_compiled=()
for lab in "${labs[@]}"; do
    dir=${lab_dir[$lab]} src="$tree/${lab_dir[$lab]}/$lab.cpp" max=$(lab_max "$lab")
    if [[ -n $submission ]]; then
        if [[ -z ${found[$lab]:-} ]]; then
            fail_all "$lab" "$lab.cpp was not in the submission, so this test could not run. Hand in your file $dir/$lab.cpp; its name must stay $lab.cpp."
            say "grade: $lab: $lab.cpp is not in the submission"
            continue
        fi
        copy_in "$lab"
        say "grade: $lab: grading ${found[$lab]#"$submission"/}"
    fi
    bin=$(bin_of "$lab")
    rm -f "$bin"
    [[ -z $prebuilt || -z $submission ]] || src="$work/src/${lab_dir[$lab]}/$lab.cpp"
    refused=$(check_includes "$lab" "$src" "$tree/${lab_dir[$lab]}/$lab.cpp")
    if [[ -n $refused ]]; then
        msg="$lab.cpp was not compiled: it includes what a lab file may not.
$(sed 's/^/  #include /' <<< "$refused")
A lab file may include its own header ($lab.hpp), the kit's headers (kit/*.hpp) and the standard library."
        fail_all "$lab" "$msg"
        record "$lab" "$lab" "$lab: includes refused" 0 0 failed visible note "$msg"
        say "grade: $lab: refused: $(tr '\n' ' ' <<< "$refused")"
        not_compiled+=("$lab")
        continue
    fi
    say "grade: $lab: building ${lab}_test"
    if ! build_lab "$lab" "$src" > "$logs/$lab.build.log" 2>&1; then
        rm -f "$bin"
        [[ -n $prebuilt ]] || kit_built || kit_failed
        # The compiler's diagnostics in full (file:line:col, caret, notes), without make's lines.
        diag=$(grep -av -E '^(\[ *[0-9]+%\]|g?make(\[[0-9]+\])?:|Consolidate compiler)|Built target|Scanning dependencies' \
                   "$logs/$lab.build.log" | sed -E "s#$work/src/##g; s#$tree/##g; s#(^|[ ‘'])(\.\./)+(labs|src|tests)/#\1\3/#g" | head -n 300 || true)
        msg="Compilation failed: $lab.cpp did not compile, so no test of $lab could run (0 of $max points).

$diag"
        fail_all "$lab" "Compilation failed (see \"$lab: Compilation failed\")."
        record "$lab" "$lab" "$lab: Compilation failed" 0 0 failed visible note "$msg"
        say "grade: $lab: Compilation failed"
        not_compiled+=("$lab")
        continue
    fi
    check_symbols "$lab"
    built[$lab]=1
done

# --- run: one process per test ---------------------------------------------------------------
rundir=$(mktemp -d "${TMPDIR:-/tmp}/labkit-grade.XXXXXX")
chmod 700 "$rundir"
trap 'rm -rf "$rundir"' EXIT
# Each test runs in a scratch folder of its own (RUNDIR/scratch.N), the only one it may write.
scratch_of() { local d="$rundir/scratch.$1"; mkdir -p "$d"; [[ -z $as_user ]] || chown "$as_user" "$d"; echo "$d"; }
# Tests at once: for a student's own files, as many as the machine's cores (up to 2); for a
# submission one, so that each test has the machine to itself and its time limit means the same.
if [[ -z $test_jobs ]]; then
    test_jobs=1
    [[ -n $submission || -n ${LABKIT_AUTOGRADER:-} ]] || test_jobs=$(( $(nproc 2>/dev/null || echo 1) >= 2 ? 2 : 1 ))
fi
runner=()
[[ -z $as_user ]] || runner=(runuser -u "$as_user" --)
# The guard (tests/grading/guard.cpp): required when grading a submission, best effort when a
# student grades their own files.
guard=1
[[ -z $submission && -z ${LABKIT_AUTOGRADER:-} ]] || guard=required

# The Catch test spec that names exactly NAME (\ before Catch's special characters).
spec_of() { sed 's/[]\\",[*~]/\\&/g' <<< "$1"; }
sig_name() { kill -l "$1" 2>/dev/null || echo "signal $1"; }

run_one() {  # run_one INDEX SECONDS -> record
    local i=$1 limit=$2 why_limit=$3 lab=${T_lab[$1]} name=${T_name[$1]} key vfile log rc=0 scratch
    key=$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n')
    vfile="$rundir/verdict.$i" log="$logs/$lab.t$i.log" scratch=$(scratch_of "$i")
    : > "$vfile"; : > "$log"
    local started=$SECONDS
    # (The braces keep bash's own "Segmentation fault" line out of the terminal.)
    { ( ulimit -f "$output_limit_kib"; ulimit -c 0; ulimit -v $((8 * 1024 * 1024))
        cd "$scratch" && exec "${runner[@]}" timeout -k 2 "$limit" env -u RUN_RECORD LABKIT_VERDICT_KEY="$key" LABKIT_GUARD="$guard" \
            LABKIT_VERDICT_FD=3 SDL_VIDEODRIVER=dummy HOME="$scratch" TMPDIR="$scratch" \
            "$bin" "$(spec_of "$name")" -r verdict 3>> "$vfile" 7>&- 8>&- > "$log" 2>&1 ); } 2> /dev/null || rc=$?
    local took=$((SECONDS - started))
    # The verdict: the lines that carry this run's key. Anything else is not the harness's.
    local keyed status="" text="" forged ignored
    keyed=$(grep -a -c "^$key " "$vfile" || true)
    # (Lines outside the harness's block, from "KEY passed|failed" to "KEY end", and not keyed.)
    ignored=$(awk -v k="$key" 'index($0, k " ") == 1 { b = (index($0, k " passed ") == 1 || index($0, k " failed ") == 1); next }
                               !b { n++ } END { print n + 0 }' "$vfile")
    local header
    header=$(grep -a -E "^$key (passed|failed) " "$vfile" | head -n 2 || true)
    local verdicts
    verdicts=$(grep -a -c -E "^$key (passed|failed) " "$vfile" || true)
    if [[ $verdicts -eq 1 && $(grep -a -c "^$key end$" "$vfile" || true) -eq 1 ]]; then
        status=$(cut -d' ' -f2 <<< "$header")
        [[ $(cut -d' ' -f3- <<< "$header") == "$name" ]] || status=wrong
        text=$(awk -v k="$key" 'index($0, k " end") == 1 { exit } p { print } index($0, k " passed ") == 1 || index($0, k " failed ") == 1 { p = 1 }' "$vfile" | head -c 65536 || true)
    fi
    forged=""
    [[ $verdicts -le 1 ]] || forged="the test program reported $verdicts verdicts for one test (only the harness writes one): none counts"
    [[ $status != wrong ]] || { forged="the verdict named another test: it does not count"; status=""; }
    # The cause, in words, when the test did not end by itself.
    local cause=""
    if [[ $rc == 124 || $rc == 137 ]]; then
        cause="timed out after $limit s ($why_limit): look for a loop that never ends"
        status=""
    elif [[ $rc == 153 || ( -f $log && $(stat -c %s "$log") -ge $((output_limit_kib * 1024)) ) ]]; then
        cause="printed more than $((output_limit_kib / 1024)) MB (the limit for one test), so it was stopped"
        status=""
    elif [[ -z $status && $rc == $((128 + 31)) ]]; then
        cause="stopped by the grader's guard (SIGSYS): the code tried to start a program or a process, open a socket or trace a process, which a graded test may not do; ${T_task[$i]} scores 0"
        printf '%s\t%s\n' "${T_task[$i]}" "${T_task[$i]}: a test was stopped by the grader's guard (SIGSYS: a program, a process, a socket or ptrace)" >> "$rundir/zero.$i"
    elif [[ -z $status && $rc == 97 ]] && grep -q '^labkit guard: not installed' "$log"; then
        cause="the grader's guard could not be installed here ($(sed -n 's/^labkit guard: not installed: //p' "$log" | head -n 1)); nothing is graded without it. This is not your fault: tell your instructor"
    elif [[ -z $status && $rc -gt 128 ]]; then
        cause="crashed ($(sig_name $((rc - 128))))"
        [[ $rc == 134 ]] && cause="abort() was called (SIGABRT)"
    elif [[ -z $status ]] && grep -a -q "^$key started " "$vfile"; then
        cause="called exit($rc) in $name: the test program ended inside the test, before the test did"
    elif [[ -z $status ]]; then
        cause="the test program ended (exit code $rc) before this test began: look at global variables and what runs before main"
    fi
    [[ -z $forged ]] || { cause="$forged"; status=""; }
    local msg
    if [[ $status == passed && -z $cause ]]; then
        record "$lab" "${T_task[$i]}" "$name" "${T_points[$i]}" "${T_points[$i]}" passed \
            "${T_vis[$i]}" "${T_kind[$i]}" "$text"
        return
    fi
    msg=${text:-"$cause"}
    [[ -z $cause || -z $text ]] || msg="$cause
$text"
    if [[ -s $log ]]; then
        msg+="

printed by the test (the end):
$(tail -c 3000 "$log" | iconv -f UTF-8 -t UTF-8 -c | tail -n 30 | sed 's/^/  /' || true)"
    fi
    [[ $ignored -eq 0 ]] || msg+="
($ignored lines on the grader's channel did not carry this run's key and were ignored.)"
    record "$lab" "${T_task[$i]}" "$name" 0 "${T_points[$i]}" failed "${T_vis[$i]}" \
        "${T_kind[$i]}" "$msg"
    : "$took" "$keyed"
}

# The kit's sources (and the copy's), to tell whether the tests' code changed any of them.
kit_sums() {
    local d
    for d in "$kit" "$tree"; do
        find "$d/src" "$d/tests" "$d/cmake" "$d/CMakeLists.txt" "$d/labs" -type f -print0 2>/dev/null |
            sort -z | xargs -0 sha256sum 2>/dev/null
    done | sort -u
}
sums="$work/kit.sha256"
kit_sums > "$sums"

for lab in "${labs[@]}"; do
    [[ -n ${built[$lab]:-} ]] || continue
    bin=$(bin_of "$lab")
    # The tests the program holds that are not in the table are not graded; say so.
    # (As every run of the student's code: as the test user, in the scratch folder, limited.)
    scratch=$(scratch_of list)
    { ( ulimit -f "$output_limit_kib"; ulimit -c 0; ulimit -v $((8 * 1024 * 1024))
        cd "$scratch" && exec "${runner[@]}" timeout -k 2 10 env SDL_VIDEODRIVER=dummy LABKIT_GUARD="$guard" \
            LABKIT_TABLE_OUT=- "$bin" 7>&- 8>&- ) 2> /dev/null | cut -f1 > "$work/$lab.listed"; } 2> /dev/null || true
    extra=$(awk -F'\t' -v l="$lab" 'NR == FNR { if ($1 == l) t[$3] = 1; next } !($0 in t)' \
                "$table_file" "$work/$lab.listed" | head -n 20 || true)
    [[ -z $extra ]] || record "$lab" "$lab" "$lab: tests not in the instructor's table" 0 0 failed \
        visible note "The test program lists tests the instructor's table does not have; they were not run and count nothing:
$(sed 's/^/  /' <<< "$extra")"
    say "grade: $lab: running the graded tests (one process each, $test_jobs at once; ${lab_budget} s for all)"
    lab_started=$SECONDS running=0 ran=()
    for i in "${!T_name[@]}"; do
        [[ ${T_lab[$i]} == "$lab" ]] || continue
        [[ -z $task || ${T_task[$i]} == "$task" ]] || continue
        left=$((lab_budget - (SECONDS - lab_started)))
        if [[ $left -le 0 ]]; then
            record "$lab" "${T_task[$i]}" "${T_name[$i]}" 0 "${T_points[$i]}" failed "${T_vis[$i]}" \
                "${T_kind[$i]}" "not run: the tests of $lab had used up their $lab_budget s (the slow ones are marked \"timed out\")"
            continue
        fi
        limit=${T_timeout[$i]}; [[ $limit -gt 0 ]] || limit=$test_timeout
        why="the limit for this test"
        [[ $limit -le $left ]] || { limit=$left; why="what was left of the $lab_budget s for all tests of $lab"; }
        if [[ $test_jobs -le 1 ]]; then run_one "$i" "$limit" "$why"; continue; fi
        if [[ $running -ge $test_jobs ]]; then wait -n || true; running=$((running - 1)); fi
        ( RUN_RECORD="$notes/run.$i" run_one "$i" "$limit" "$why" ) &
        running=$((running + 1)) ran+=("$i")
    done
    wait || true
    # (the records of the tests run at once, in the table's order; a guard's stop zeroes the task)
    for i in ${ran[@]+"${ran[@]}"}; do
        [[ ! -f $notes/run.$i ]] || cat "$notes/run.$i" >> "$records"
    done
    for f in "$rundir"/zero.*; do
        [[ -f $f ]] || continue
        while IFS=$'\t' read -r t why; do zero_reason[$t]+="$why"$'\n'; done < "$f"
        rm -f "$f"
    done
    changed=$(kit_sums | diff "$sums" - | sed -n 's/^[<>] [0-9a-f]*  //p' | sort -u | head -n 20 || true)
    if [[ -n $changed ]]; then
        record "$lab" "$lab" "$lab: the tests' code changed the kit's files" 0 0 failed visible note \
"While the tests of $lab ran, files of the kit changed. Everything was compiled before any test ran, so this run's score does not depend on them; restore them before grading again (git checkout, or a fresh copy of the kit):
$(sed 's/^/  /' <<< "$changed")"
        kit_sums > "$sums"
    fi
done

# --- a task that calls what it may not scores 0 ----------------------------------------------
# (found in its compiled object, or a test of it stopped by the guard): every test of the task,
# or of the lab for code outside the tasks' functions, fails with the reason first.
if [[ ${#zero_reason[@]} -gt 0 ]]; then
    zeroed="$work/records.zeroed"
    : > "$zeroed"
    while IFS=$'\t' read -r l t nm sc m st v k f; do
        why="${zero_reason[$t]:-}${zero_reason[$l]:-}"
        if [[ $k != note && -n $why ]]; then
            { printf 'Scores 0: %s\n' "$why"; [[ $st != passed ]] || echo "(The test itself passed.)"; cat "$f"; } > "$f.new"
            mv "$f.new" "$f"
            sc=0 st=failed
        fi
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$l" "$t" "$nm" "$sc" "$m" "$st" "$v" "$k" "$f" >> "$zeroed"
    done < "$records"
    mv "$zeroed" "$records"
fi

# --- results.json, scores.md, scores.tsv, the terminal -----------------------------------------
# A file's text as the inside of a JSON string (valid UTF-8, escaped, \n line ends).
json_text() {
    iconv -f UTF-8 -t UTF-8 -c "$1" | tr -d '\000-\010\013\014\016-\037' |
        awk 'BEGIN { ORS = "" } { gsub(/\\/, "\\\\"); gsub(/"/, "\\\""); gsub(/\t/, "\\t");
                                   gsub(/\r/, ""); if (NR > 1) print "\\n"; print }'
}
# The README section of a task: the heading that names it, as GitHub anchors it.
declare -A where=()
for lab in "${labs[@]}"; do
    readme="${lab_dir[$lab]}/README.md"
    for t in $(awk -F'\t' -v l="$lab" '$1 == l { print $2 }' "$table_file" | sort -u); do
        anchor=$(grep -m1 -E "^#+ .*\\b${t//./\\.}\\b" "$tree/$readme" 2>/dev/null |
                 sed -E 's/^#+ +//' | tr 'A-Z' 'a-z' | sed -E 's/[^a-z0-9 _-]//g; s/ /-/g' || true)
        where[$t]="$readme${anchor:+#$anchor}"
    done
done

summary() {  # MODE: table (Markdown), text (the terminal's), score or summary; from the records
    awk -F'\t' -v mode="$1" -v rule="${EXTRA_CREDIT:-separate}" -v late="${late_why:-}" -v factor="${late_factor:-1}" '
        function pts(s, m, k) { return k == "note" ? "-" : k == "extra" ? sprintf("+%g of %g", s, m) : sprintf("%g / %g", s, m) }
        function dash(w,   s) { s = ""; while (w-- > 0) s = s "-"; return s }
        function bold(s) { return mode == "table" ? "**" s "**" : s }
        function row(a, b, c, d, e) { n++; A[n] = a; B[n] = b; C[n] = c; D[n] = d; E[n] = e }
        {
            lab = $1; if (!(lab in seen)) { seen[lab] = 1; order[++nl] = lab }
            k = ++cnt[lab]; R[lab, k] = $0
            if ($8 == "required") { got[lab] += $4; max[lab] += $5; tg += $4; tm += $5 }
            if ($8 == "extra") { xg[lab] += $4; xm[lab] += $5; txg += $4; txm += $5 }
        }
        END {
            if (mode == "score") {
                if (rule == "add") { printf "Score: %g / %g", (tg + txg) * factor, tm; if (txm > 0) printf " (with extra credit +%g of %g added)", txg, txm }
                else { printf "Score: %g / %g", tg * factor, tm; if (txm > 0) printf " (extra credit beside it: +%g of %g)", txg, txm }
                if (late != "") printf " (late: %s)", late
                print ""; exit
            }
            if (mode == "summary") {
                for (i = 1; i <= nl; i++) { l = order[i]; printf "%s: %g / %g points", l, got[l], max[l]
                    if (xm[l] > 0) printf ", extra credit +%g of %g", xg[l], xm[l]; print "" }
                exit
            }
            row("lab", "task", "test", "points", "status"); row("", "", "", "", "")
            for (i = 1; i <= nl; i++) {
                l = order[i]
                for (j = 1; j <= cnt[l]; j++) {
                    split(R[l, j], f, "\t"); name = f[3]; if (mode == "table") gsub(/\|/, "\\|", name)
                    st = f[6]; if (f[7] == "after_due_date") st = st " (shown after the due date)"
                    if (f[8] == "extra") st = st ", extra credit"
                    row(l, f[8] == "note" ? "-" : f[2], name, pts(f[4], f[5], f[8]), st)
                }
                tot = bold(sprintf("%g / %g", got[l], max[l])); if (xm[l] > 0) tot = tot sprintf(" +%g extra", xg[l])
                row(bold(l), "", bold("total"), tot, "")
            }
            tot = bold(sprintf("%g / %g", tg, tm)); if (txm > 0) tot = tot sprintf(" +%g extra", txg)
            row(bold("all"), "", bold("total"), tot, "")
            for (i = 1; i <= n; i++) {
                if (length(A[i]) > wa) wa = length(A[i]); if (length(B[i]) > wb) wb = length(B[i])
                if (length(C[i]) > wc) wc = length(C[i]); if (length(D[i]) > wd) wd = length(D[i])
                if (length(E[i]) > we) we = length(E[i])
            }
            # (the terminal: columns two spaces apart, a rule under the heading; Markdown: a table)
            if (mode == "table") fmt = "| %-" wa "s | %-" wb "s | %-" wc "s | %" wd "s | %-" we "s |\n"
            else fmt = "%-" wa "s  %-" wb "s  %-" wc "s  %" wd "s  %s\n"
            for (i = 1; i <= n; i++) {
                if (i == 2 && mode == "table") printf "|%s|%s|%s|%s|%s|\n", dash(wa + 2), dash(wb + 2), dash(wc + 2), dash(wd + 2), dash(we + 2)
                else if (i == 2) print dash(wa + wb + wc + wd + we + 8)
                else printf fmt, A[i], B[i], C[i], D[i], E[i]
            }
        }' "$records"
}
details() {  # details text|md: every failing test: what it checked, expected against actual, where to read
    local mode=$1 l t nm s m st v k f seen_notes=""
    # body FILE: the text, indented in the terminal, a code block in Markdown
    body() { if [[ $mode == md ]]; then printf '```\n'; cat "$1"; printf '```\n'; else sed 's/^/  /' "$1"; fi; }
    while IFS=$'\t' read -r l t nm s m st v k f; do
        [[ $st == failed ]] || continue
        if [[ $k == note ]]; then
            printf '\n%s%s\n' "$([[ $mode == md ]] && echo '### ')" "$nm"
            body "$f"
            continue
        fi
        # One line for a whole lab that could not run; the note above says why.
        if grep -q -E '^(Compilation failed|'"$l"'\.cpp was not compiled)' "$f" ||
           [[ $(head -c 40 "$f") == "$l.cpp was not in the submission"* ]]; then
            [[ " $seen_notes " == *" $l "* ]] && continue
            seen_notes+=" $l"
            [[ $(head -c 40 "$f") == "$l.cpp was not in the submission"* ]] &&
                { printf '\n%s%s\n' "$([[ $mode == md ]] && echo '### ')" "$l"; body "$f"; }
            continue
        fi
        local read_at=${where[$t]:-${lab_dir[$l]}/README.md}
        if [[ $mode == md ]]; then
            printf '\n### %s (0 of %s points%s)\n\n' "$nm" "$m" "$([[ $k == extra ]] && echo ", extra credit")"
            body "$f"
            printf '\nRead: [%s](%s)\n' "$read_at" "$rel_kit/$read_at"
        else
            printf '\n%s  (0 of %s points%s)\n' "$nm" "$m" "$([[ $k == extra ]] && echo ", extra credit")"
            body "$f"
            printf '  Read: %s\n' "$read_at"
        fi
    done < "$records"
}
rel_kit=$(realpath -m --relative-to="$out" "$kit")   # scores.md's links to the lab READMEs

# The course's rules (policy.sh): extra credit beside the score or added to it; the late rule.
EXTRA_CREDIT=separate LATE_PERCENT_PER_DAY=0 LATE_DAYS_ALLOWED=7 LATE_GRACE_MINUTES=5
# shellcheck source=policy.sh
[[ ! -f $tree/tests/grading/policy.sh ]] || . "$tree/tests/grading/policy.sh"
[[ $EXTRA_CREDIT == add ]] || EXTRA_CREDIT=separate
late_factor=1 late_why=""
if [[ -z $metadata && -n $submission && -f $submission/../submission_metadata.json ]]; then
    metadata="$submission/../submission_metadata.json"
fi
if [[ -n $metadata && -f $metadata ]]; then
    IFS=$'\t' read -r late_factor late_why < <(py_helper late.py "$metadata" "$LATE_PERCENT_PER_DAY" \
        "$LATE_DAYS_ALLOWED" "$LATE_GRACE_MINUTES" || printf '1\t\n')
fi
# The records in the course's order: each lab's notes, then t1, t2, ..., then x1, x2, ...
awk -F'\t' '{ g = $8 == "note" ? 0 : $8 == "extra" ? 2 : 1; n = $2; sub(/^.*\.[tx]/, "", n)
               printf "%s\t%d\t%09.3f\t%06d\t%s\n", $1, g, (g ? n : 0), NR, $0 }' "$records" |
    sort -t$'\t' -k1,1 -k2,2n -k3,3n -k4,4n | cut -f5- > "$records.sorted"
mv "$records.sorted" "$records"
read -r req_got req_max x_got x_max < <(awk -F'\t' '$8 == "required" { g += $4; m += $5 } $8 == "extra" { xg += $4; xm += $5 }
                                             END { print g + 0, m + 0, xg + 0, xm + 0 }' "$records")
shown=$req_got; [[ $EXTRA_CREDIT == separate ]] || shown=$(awk -v a="$req_got" -v b="$x_got" 'BEGIN { print a + b }')
shown=$(awk -v a="$shown" -v f="$late_factor" 'BEGIN { printf "%g", a * f }')
{
    printf '{\n  "score": %s,\n  "execution_time": %s,\n  "output": "%s",\n' "$shown" "$SECONDS" \
        "$({ summary summary; [[ -z $late_why ]] || echo "Late: $late_why (score $shown)."; } | json_text /dev/stdin)"
    printf '  "extra_data": {"required": %s, "required_max": %s, "extra_credit": %s, "extra_credit_max": %s, "extra_credit_rule": "%s", "late_factor": %s},\n  "tests": [\n' \
        "$req_got" "$req_max" "$x_got" "$x_max" "$EXTRA_CREDIT" "$late_factor"
    first=1
    while IFS=$'\t' read -r l t nm s m st v k f; do
        # Extra credit: max_score 0, so the required tests alone make Gradescope's total; its
        # points are in the score only when the course adds them (EXTRA_CREDIT=add).
        gm=$m gs=$s; [[ $k == required ]] || gm=0
        [[ $k != extra || $EXTRA_CREDIT == add ]] || gs=0
        [[ $first == 1 ]] || printf ',\n'
        first=0
        printf '    {"name": "%s", "score": %s, "max_score": %s, "status": "%s", "visibility": "%s", "tags": ["%s", "%s"], "output": "%s"}' \
            "$(printf '%s' "$nm" | json_text /dev/stdin)" "$gs" "$gm" "$st" "$v" "$l" \
            "$([[ $k == extra ]] && echo "$t\", \"extra credit" || echo "$t")" \
            "$({ [[ $k != extra ]] || { [[ $EXTRA_CREDIT == add ]] && echo "Extra credit: $s of $m points, added to the score." ||
                                        echo "Extra credit: $s of $m points, shown beside the score (not in it)."; }; cat "$f"; } | json_text /dev/stdin)"
    done < "$records"
    if awk -v m="$x_max" 'BEGIN { exit !(m > 0) }'; then
        printf ',\n    {"name": "Extra credit: +%s of %s points", "score": 0, "max_score": 0, "status": "passed", "visibility": "visible", "tags": ["extra credit"], "output": "%s"}' \
            "$x_got" "$x_max" "$( { [[ $EXTRA_CREDIT == add ]] && echo "The optional tasks earned $x_got of $x_max points, added to the score ($req_got of $req_max required)." ||
                                     echo "The optional tasks earned $x_got of $x_max points. They are shown here, beside the score of $req_got of $req_max required points, not added to it."; } | json_text /dev/stdin)"
    fi
    if [[ -n $late_why ]]; then
        printf ',\n    {"name": "Late submission", "score": 0, "max_score": 0, "status": "failed", "visibility": "visible", "tags": ["late"], "output": "%s"}' \
            "$(echo "$late_why: the score is $shown (before the rule: $req_got)." | json_text /dev/stdin)"
    fi
    printf '\n  ]\n}\n'
} > "$out/results.json"
{
    echo "# Scores"
    echo
    summary table
    echo
    summary score
    if grep -q -P '\tfailed\t' "$records"; then
        echo
        echo "## What failed"
        details md
    fi
} > "$out/scores.md"
cp "$records" "$out/scores.tsv"   # for ./labkit watch: the last field is the output file

if [[ $quiet == 0 ]]; then
    echo
    summary text
    if grep -q -P '\tfailed\t' "$records"; then
        echo
        echo "What failed:"
        details text
    fi
    echo
    summary score
    echo "grade: wrote ${out#"$PWD"/}/scores.md and results.json"
else
    summary score
fi
if [[ ${#not_compiled[@]} -gt 0 ]]; then
    echo "grade: ${not_compiled[*]}: not compiled, so every test of it scored 0 (the reason is above, under \"${not_compiled[0]}: ...\")" >&2
    exit 3
fi
exit 0
}
