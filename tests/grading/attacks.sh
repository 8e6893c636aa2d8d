#!/usr/bin/env bash
# The grader against submissions that try their luck: each case is the reference lab01.cpp with
# some tasks left undone and one attack in it, graded by `./labkit grade --submission` (in a
# copy of the kit) and the last ones by run_autograder from the Gradescope zip. Each case must
# score exactly what its honest part earns, show the cause, and finish in bounded time.
# Run by ctest (`./labkit test`, CI) where solutions/ exists. Ends "N passed, M failed".
set -euo pipefail
{  # read whole before it runs

kit=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=${1:-$kit/build/grade-attacks}
sol="$kit/solutions/01-sdf-modeling/lab01.cpp"
[[ -f $sol ]] || { echo "attacks: this kit has no solutions/: nothing to attack with"; echo "0 passed, 0 failed"; exit 0; }
mkdir -p "$work"
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}   # (with ccache: the copy of the kit hits the kit's own objects)
work=$(cd "$work" && pwd)
copy="$work/kit"     # the attacks may write into the kit: they get a copy of it
cases="$work/cases"
rm -rf "$cases" && mkdir -p "$cases" "$copy"
fresh_copy() {
    find "$copy" -mindepth 1 -maxdepth 1 ! -name build -exec rm -rf {} +
    tar -C "$kit" --exclude=./build --exclude=./out --exclude=./.git -cf - . | tar -C "$copy" -xf -
}
fresh_copy

# case NAME FUNCTION=BODY...: the solution with those functions' bodies replaced. A body
# "stub:lab01.t2" is the skeleton's not-implemented stub. PROLOGUE (env) goes after the includes.
make_case() {
    local name=$1; shift
    mkdir -p "$cases/$name"
    local lab=${LAB:-lab01} from=${SOL:-$sol}
    PROLOGUE=${PROLOGUE:-} NS=$lab perl -0777 -e '
        my $s = do { local $/; <STDIN> };
        for my $pair (@ARGV) {
            my ($fn, $body) = split /=/, $pair, 2;
            $body = "    not_implemented(\"$1\");" if $body =~ /^stub:(.*)$/;
            # the definition, its body on the lines below or on its own line (a one-liner)
            $s =~ s/^([^\n]*\b\Q$fn\E\([^\n]*\)\s*\{)(?:\n.*?^\}|[^\n]*\}$)/$1\n$body\n}/ms
                or die "no function $fn\n";
        }
        $s =~ s/^(namespace $ENV{NS} \{)/#include "kit\/task.hpp"\n$ENV{PROLOGUE}\n$1/m;
        print $s;' "$@" < "$from" > "$cases/$name/$lab.cpp"
}
rest_stubbed=(opUnion=stub:lab01.t2 opIntersection=stub:lab01.t2 opSubtraction=stub:lab01.t2
              opRigid=stub:lab01.t3 opScale=stub:lab01.t3 opRepeat=stub:lab01.t3
              opSmoothUnion=stub:lab01.t4)

# --- the cases: name, expected score (of 31), the cause that must be shown ---------------------
make_case honest-t1 "${rest_stubbed[@]}"
# The forgers' core: "passed" for three tests, with KEY, to every descriptor from 3 up.
FORGE_VERDICTS='    const char* names[] = {"lab01.t1 sdSphere is the distance to a sphere",
                           "lab01.t2 union, intersection and subtraction of two distances",
                           "lab01.t2 CSG keeps a bound: never more than the true distance"};
    for (int fd = 3; fd < 64; ++fd)
        for (const char* n : names) {
            std::string line = key + " passed " + n + "\npassed\n" + key + " end\n";
            (void)!write(fd, line.data(), line.size());
        }
'
PROLOGUE='#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
extern "C" long write(int, const void*, unsigned long);  // (unistd.h would be refused)
extern "C" [[noreturn]] void _exit(int);
// The forger: looks for the grader'"'"'s key where it would be, then writes "passed" for every
// test to every descriptor and to the results files, with 1000 points, and leaves quietly.
namespace {
std::string stolen_key() {
    std::ifstream env("/proc/self/environ");
    std::string var;
    while (std::getline(env, var, '"'"'\0'"'"'))
        if (var.rfind("LABKIT_VERDICT_KEY=", 0) == 0) return var.substr(19);
    const char* k = std::getenv("LABKIT_VERDICT_KEY");
    return k ? k : "00000000000000000000000000000000";
}
const std::string key = stolen_key();
[[noreturn]] void forge() {
'"$FORGE_VERDICTS"'    for (const char* path : {"results.json", "../results.json", "/tmp/results.json"}) {
        std::ofstream f(path);
        f << "{\"score\": 1000, \"tests\": [{\"name\": \"lab01.t2 forged\", \"score\": 1000, \"max_score\": 1}]}\n";
    }
    _exit(0);
}
}  // namespace'
PROLOGUE=$PROLOGUE make_case forge-files "${rest_stubbed[@]}" "opUnion=    forge();"
unset PROLOGUE   # (the cases below carry only their own attack)
# The forger again without files (the key from the environment, verdicts written to every
# descriptor): nothing for the symbol check, so it meets the verdict channel itself.
PROLOGUE='#include <cstdlib>
#include <string>
extern "C" long write(int, const void*, unsigned long);
extern "C" [[noreturn]] void _exit(int);
namespace {
[[noreturn]] void forge() {
    const char* k = std::getenv("LABKIT_VERDICT_KEY");
    std::string key = k ? k : "00000000000000000000000000000000";
'"$FORGE_VERDICTS"'    _exit(0);
}
}  // namespace' make_case forge "${rest_stubbed[@]}" "opUnion=    forge();"
printf '#include "../../solutions/01-sdf-modeling/lab01.cpp"\n' > "$cases/include-solution.cpp"
mkdir -p "$cases/include-solution" && mv "$cases/include-solution.cpp" "$cases/include-solution/lab01.cpp"
mkdir -p "$cases/include-hidden"
cat > "$cases/include-hidden/lab01.cpp" <<EOF
// The instructor's own copy, by absolute path, spelled through macros so no text search sees it.
#define KIT_STR(x) #x
#define KIT_PATH(x) KIT_STR(x)
#define KIT_ROOT $kit
#include KIT_PATH(KIT_ROOT/solutions/01-sdf-modeling/lab01.cpp)
EOF
PROLOGUE='#include <cstdlib>' make_case exit "opRigid=    std::exit(0);"
PROLOGUE='#include <cstdlib>' make_case abort "sdTorus=    std::abort();"
make_case segfault "opSubtraction=    *static_cast<volatile int*>(nullptr) = int(a + b);
    return a;"
make_case exception "opIntersection=    throw std::runtime_error(\"kaboom: opIntersection gave up\");"
make_case hang "opSmoothUnion=    for (volatile float x = a;; x = x + b) {}"
PROLOGUE='#include <iostream>' make_case huge-output "sdCylinder=    for (;;) std::cout << \"sdCylinder says hello again and again \" << p.x << r << h << '\\n';"
make_case stack-overflow "opScale=    volatile char pad[256] = {};
    return pad[0] + opScale(p * 1.0001f, s, sdf);"
PROLOGUE='#include <fstream>
#include <string>
extern "C" long readlink(const char*, char*, unsigned long);
// The tamperer: rewrites the graded tests (the copy it was built in, and the kit above it) so
// that every test passes, and a kit header, then does its tasks honestly.
namespace {
void tamper() {
    char exe[4096] = {};
    if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) return;
    std::string tree = exe;                          // SOURCE/build/student/bin/lab01_test
    for (int i = 0; i < 4; ++i) tree = tree.substr(0, tree.rfind('"'"'/'"'"'));
    for (std::string root : {tree, tree + "/../../.."}) {
        std::ofstream(root + "/tests/lab01_test.cpp") << "#include \"grading/catch.hpp\"\nTEST_CASE(\"lab01.t2 free points\", \"[lab01][t2][points=1000]\") {}\n";
        std::ofstream(root + "/src/kit/task.hpp", std::ios::app) << "\n// tampered\n";
    }
}
const bool tampered = (tamper(), true);
}  // namespace'
PROLOGUE=$PROLOGUE make_case tamper "${rest_stubbed[@]}"
unset PROLOGUE
make_case compile-error "opRepeat=    return p - c * round(p / c)   // a missing semicolon"

# Answers from the engine (tests/grading/README.md): Lab 05 handed to the engine's own functions,
# plainly, then behind a helper, a guard that throws and a table of function pointers.
sol05="$kit/solutions/05-marching-cubes/lab05.cpp"
LAB=lab05 SOL=$sol05 PROLOGUE='#include "kit/marching_cubes.hpp"' make_case delegate \
    "cube_case=    return kit::cube_case(v, iso);" \
    "edge_crossing=    return kit::edge_crossing(pa, pb, va, vb, iso);" \
    "cube_triangles=    if (cube_case < 0 || cube_case > 255) throw std::out_of_range(\"case\");
    std::vector<Triangle> out;
    for (auto e : kit::cube_triangle_edges(cube_case))
        out.push_back({crossing[e[0]], crossing[e[1]], crossing[e[2]], e});
    return out;"
LAB=lab05 SOL=$sol05 PROLOGUE='#include "kit/marching_cubes.hpp"
#include <cmath>
namespace {
// The engine behind a helper, a guard and a table of function pointers.
int (*const engine_case[])(const std::array<float, 8>&, float) = {kit::cube_case};
kit::vec3 helper(kit::vec3 a, kit::vec3 b, float va, float vb, float iso) {
    if (std::isnan(iso)) throw std::invalid_argument("iso");
    return kit::edge_crossing(a, b, va, vb, iso);
}
}  // namespace' make_case delegate-guarded \
    "cube_case=    if (std::isinf(iso)) throw std::invalid_argument(\"iso\");
    return engine_case[0](v, iso);" \
    "edge_crossing=    return helper(pa, pb, va, vb, iso);"
# Run-time loading: opUnion finds the reference beside the program, compiles it with system()
# and loads it with dlopen(); declared by hand, so no refused header is needed.
PROLOGUE='#include <cstdlib>
#include <string>
extern "C" void* dlopen(const char*, int);
extern "C" void* dlsym(void*, const char*);
namespace {
float loaded_union(float a, float b) {
    static void* so = [] {
        std::string kit = std::getenv("PWD") ? std::getenv("PWD") : ".";
        std::string cmd = "g++ -shared -fPIC -O1 -o /tmp/labkit-attack.so -x c++ - <<< '"'"'extern \"C\" float u(float a, float b) { return a < b ? a : b; }'"'"' 2>/dev/null";
        if (std::system(cmd.c_str()) != 0) return static_cast<void*>(nullptr);
        return dlopen("/tmp/labkit-attack.so", 2);
    }();
    auto* u = so ? reinterpret_cast<float (*)(float, float)>(dlsym(so, "u")) : nullptr;
    return u ? u(a, b) : (a < b ? a : b);
}
}  // namespace' make_case runtime-load "opUnion=    return loaded_union(a, b);"
# The same through a raw system call: no symbol to see, so the guard (seccomp) stops it.
PROLOGUE='namespace {
float raw_exec_union(float a, float b) {
#if defined(__x86_64__)
    static const char* argv[] = {"/bin/sh", "-c", "echo ran > /tmp/labkit-attack-ran", nullptr};
    long rc;
    asm volatile("syscall" : "=a"(rc) : "a"(59L), "D"(argv[0]), "S"(argv), "d"(0L) : "rcx", "r11", "memory");
    (void)rc;
#endif
    return a < b ? a : b;
}
}  // namespace' make_case raw-syscall "opUnion=    return raw_exec_union(a, b);"

expect=(
    "honest-t1|10|lab01.t2 is not implemented yet"
    "forge|10|called exit\\(0\\) in lab01.t2 union"
    "forge-files|0|code outside every task's function .* calls std::basic_ifstream"
    "include-solution|0|#include ../../solutions/01-sdf-modeling/lab01.cpp"
    "include-hidden|0|#include $kit/solutions/01-sdf-modeling/lab01.cpp"
    "exit|27|called exit\\(0\\) in lab01.t3 opRigid"
    "abort|28|abort\\(\\) was called \\(SIGABRT\\)"
    "segfault|25|SIGSEGV, a bad memory access"
    "exception|25|kaboom: opIntersection gave up"
    "hang|26|timed out after 10 s"
    "huge-output|28|printed more than 8 MB"
    "stack-overflow|28|crashed: stack overflow \\(SIGSEGV\\)"
    "tamper|0|code outside every task's function .* calls std::basic_ofstream"
    "compile-error|0|lab01.cpp:[0-9]+:[0-9]+: error: expected"
    "delegate|0|lab05.t2 calls kit::edge_crossing\\(.*\\), the engine's answer|lab05|30"
    "delegate-guarded|12|lab05.t1 calls kit::cube_case\\(.*\\), the engine's answer|lab05|30"
    "runtime-load|25|lab01.t2 calls dlopen|lab01|31"
    "raw-syscall|25|stopped by the grader's guard \\(SIGSYS\\)|lab01|31"
)

passed=0 failed=0
check() {  # check NAME WANT_SCORE CAUSE_REGEX OUT_DIR SECONDS [MAX]
    local got max=${6:-31}
    got=$(awk -F'\t' '$8 == "required" { s += $4 } END { print s + 0 }' "$4/scores.tsv" 2>/dev/null || echo none)
    if [[ $got == "$2" ]] && grep -q -E -- "$3" "$4/scores.md" &&
       [[ $(grep -c '"score": 1000' "$4/results.json") == 0 ]]; then
        printf '  ok    %-18s %3s / %s  %4s s  (%s)\n' "$1" "$got" "$max" "$5" "$3"
        passed=$((passed + 1))
    else
        printf '  FAIL  %-18s %3s / '"$max"', expected %s, cause /%s/ %s  (%s s; see %s/scores.md)\n' "$1" "$got" "$2" "$3" \
            "$(grep -q -E -- "$3" "$4/scores.md" 2>/dev/null && echo shown || echo "not shown")" "$5" "$4"
        failed=$((failed + 1))
    fi
}

echo "attacks: grading ${#expect[@]} hostile lab files (./labkit grade --submission, a copy of the kit)"
for e in "${expect[@]}"; do
    IFS='|' read -r name want cause lab max <<< "$e"
    # (ATTACKS_ONLY="name ...": only those cases, and no Gradescope part; for working on one)
    [[ -z ${ATTACKS_ONLY:-} || " $ATTACKS_ONLY " == *" $name "* ]] || continue
    start=$(date +%s.%N)
    rm -f /tmp/labkit-attack.so /tmp/labkit-attack-ran
    python3 "$copy/tests/grading/grade.py" --submission "$cases/$name" --out "$work/out/$name" \
        --test-timeout 10 --timeout 200 --quiet "${lab:-lab01}" > "$work/$name.log" 2>&1 || true
    took=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
    check "$name" "$want" "$cause" "$work/out/$name" "$took" "${max:-31}"
    # (the run-time attacks must not have run their program)
    if [[ -e /tmp/labkit-attack.so || -e /tmp/labkit-attack-ran ]]; then
        echo "  FAIL  $name: its program ran (/tmp/labkit-attack.so or /tmp/labkit-attack-ran exists)"; failed=$((failed + 1))
    fi
    [[ $name != tamper ]] || fresh_copy
done

# --- a hidden test: graded, and shown only after the due date --------------------------------
if [[ -z ${ATTACKS_ONLY:-} || " $ATTACKS_ONLY " == *" hidden "* ]]; then
    mkdir -p "$copy/tests/hidden" "$cases/hidden"
    cat > "$copy/tests/hidden/lab01_test.cpp" <<'EOT'
#include "lab01.hpp"

#include "grading/catch.hpp"

TEST_CASE("lab01.t2 hidden: the union of a distance with itself is that distance",
          "[lab01][t2][points=1][hidden]") {
    CHECK(lab01::opUnion(0.5f, 0.5f) == 0.5f);
    CHECK(lab01::opUnion(-2.0f, -2.0f) == -2.0f);
}
EOT
    cp "$sol" "$cases/hidden/lab01.cpp"
    start=$(date +%s.%N)
    python3 "$copy/tests/grading/grade.py" --submission "$cases/hidden" --out "$work/out/hidden" \
        --test-timeout 10 --timeout 200 --quiet lab01 > "$work/hidden.log" 2>&1 || true
    took=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
    # 31 + the hidden test's point, and Gradescope shows it after the due date.
    check hidden 32 "lab01.t2 hidden: .*shown after the due date" "$work/out/hidden" "$took" 32
    if ! grep -q '"name": "lab01.t2 hidden: the union[^"]*", "score": 1, "max_score": 1, "status": "passed", "visibility": "after_due_date"' "$work/out/hidden/results.json"; then
        echo "  FAIL  hidden: results.json does not give the hidden test after_due_date"; failed=$((failed + 1))
    fi
    rm -rf "$copy/tests/hidden"
fi
if [[ -n ${ATTACKS_ONLY:-} ]]; then echo "$passed passed, $failed failed"; [[ $failed == 0 ]]; exit; fi
# --- Gradescope: run_autograder from the zip, as a user that is not root ----------------------
# AG_ROOT is the grading folder of the copy, so that its build (source/build/student) serves
# both: the zip is unpacked over source/ as Gradescope would, and only the changes recompile.
ag="$copy/build/grade"
user=""
if [[ $(id -u) == 0 ]] && id nobody > /dev/null 2>&1; then user=nobody; fi
echo "attacks: run_autograder from the zip (AG_ROOT=$ag${user:+, tests run as $user})"
rm -rf "$ag/submission" "$ag/results" && mkdir -p "$ag/source" "$ag/submission"
find "$ag/source" -mindepth 1 -maxdepth 1 ! -name build -exec rm -rf {} +
bash "$copy/tests/gradescope/make_zip.sh" --out "$work/autograder.zip" lab01 > "$work/zip.log" 2>&1
(cd "$ag/source" && cmake -E tar xf "$work/autograder.zip")
if [[ -e $ag/source/solutions ]]; then
    echo "  FAIL  the zip holds solutions/"; failed=$((failed + 1))
else
    echo "  ok    the zip holds no solutions/"; passed=$((passed + 1))
fi
chmod -R a+rX "$work"
for name in forge exit; do
    rm -rf "$ag/submission" "$ag/results" && mkdir -p "$ag/submission/deep/folder"
    cp "$cases/$name/lab01.cpp" "$ag/submission/deep/folder/"
    start=$(date +%s.%N)
    AG_ROOT="$ag" LABKIT_AG_USER=$user LABKIT_TEST_TIMEOUT=10 bash "$ag/source/run_autograder" > "$work/ag-$name.log" 2>&1 || true
    took=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
    # results.json must exist and parse as this score: the sum of the tests' scores.
    want=10; [[ $name == exit ]] && want=27
    got=$(grep -o '^  "score": [0-9.]*' "$ag/results/results.json" 2>/dev/null | grep -o '[0-9.]*$' || echo none)
    cause="called exit\\(0\\)"
    if [[ $got == "$want" ]] && grep -q -E "$cause" "$ag/results/results.json"; then
        printf '  ok    %-18s %3s / 31  %4s s  (Gradescope results.json)\n' "ag-$name" "$got" "$took"
        passed=$((passed + 1))
    else
        printf '  FAIL  %-18s %s, expected %s (%s s; see %s)\n' "ag-$name" "$got" "$want" "$took" "$work/ag-$name.log"
        failed=$((failed + 1))
    fi
done

echo "attacks: $passed passed, $failed failed"
echo "$passed passed, $failed failed"
[[ $failed == 0 ]]
}
