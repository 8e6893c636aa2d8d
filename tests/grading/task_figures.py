#!/usr/bin/env python3
"""Every task visible on its own: builds a lab program from variants of the student file and
compares their --headless figures byte for byte.

    tests/grading/task_figures.py 01        (or 02, or lab01 ...)

Variants: the committed skeleton (every task a stub), the reference solution, "only tK" (the
skeleton with one required task's functions taken from the solution) and "bug tK" (the solution
with one deliberate bug in task tK, from BUGS below). Each variant's labNN.cpp is compiled alone
and linked with the objects of build/student (the lab program is built there first), so
labs/NN/labNN.cpp is never touched. Passes when every "only tK" changes at least one figure
against the skeleton and every "bug tK" changes at least one against the solution; exit 1 if not.
Instructors only: it needs solutions/.
"""
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# One deliberate, plausible bug per task: (task, the solution's text, the buggy text, what it is).
BUGS = {
    "lab01": [
        ("t1", "return length(max(q, 0.0f)) + min(max(q.x, max(q.y, q.z)), 0.0f);",
         "return length(max(q, 0.0f));", "sdBox without its inside term (0 everywhere inside)"),
        ("t2", "return max(a, -b);", "return max(-a, b);", "opSubtraction with a and b swapped"),
        ("t3", "return transpose(R) * (p - t);", "return R * (p - t);",
         "opRigid rotating by R instead of its inverse"),
        ("t4", "return min(a, b) - h * h * k * 0.25f;", "return min(a, b) - h * k * 0.25f;",
         "opSmoothUnion with h instead of h * h"),
    ],
    "lab02": [
        ("t1", "if (d <= 0.0f) return {t, i + 1, StopReason::hit};",
         "if (d <= 0.0f) return {t, i, StopReason::hit};", "fixed_step_march counting one step too few on a hit"),
        ("t2", "if (d < s.epsilon) return {t, i + 1, StopReason::hit};",
         "if (d < s.dt) return {t, i + 1, StopReason::hit};", "sphere_trace testing d against dt, not epsilon"),
    ],
}

FUNC_START = re.compile(r"^(?!namespace)[A-Za-z].*\b(\w+)\(.*\)\s*(const\s*)?\{\s*$")


def functions(text):
    """{name: (start line, end line)} of the top-level functions of a lab file."""
    lines, found, name, start = text.split("\n"), {}, None, 0
    for i, line in enumerate(lines):
        m = FUNC_START.match(line)
        if name is None and m:
            name, start = m.group(1), i
        elif name is not None and line == "}":
            found[name] = (start, i)
            name = None
    return found


def task_of(block, lab):
    m = re.search(r'not_implemented\("' + lab + r'\.([tx]\d+)"\)', block)
    return m.group(1) if m else None


def only(skeleton, solution, lab, task):
    """The skeleton with the functions of `task` taken from the solution."""
    sk, so = skeleton.split("\n"), solution.split("\n")
    fs, fo = functions(skeleton), functions(solution)
    out, pos = [], 0
    for name, (a, b) in sorted(fs.items(), key=lambda kv: kv[1][0]):
        if task_of("\n".join(sk[a:b + 1]), lab) != task:
            continue
        if name not in fo:
            sys.exit(f"task_figures: {name} is in the skeleton but not in the solution")
        oa, ob = fo[name]
        out += sk[pos:a] + so[oa:ob + 1]
        pos = b + 1
    return "\n".join(out + sk[pos:])


def make_flags(build, lab):
    flags = {}
    for line in (build / f"CMakeFiles/{lab}_impl.dir/flags.make").read_text().splitlines():
        if " = " in line and not line.startswith("#"):
            k, v = line.split(" = ", 1)
            flags[k] = shlex.split(v)
    return flags.get("CXX_DEFINES", []) + flags.get("CXX_INCLUDES", []) + flags.get("CXX_FLAGS", [])


def main():
    if len(sys.argv) != 2 or not re.fullmatch(r"(lab)?\d\d", sys.argv[1]):
        sys.exit("usage: tests/grading/task_figures.py NN   (a lab number: 01, 02, ...)")
    nn = sys.argv[1][-2:]
    lab = "lab" + nn
    dirs = sorted((ROOT / "labs").glob(nn + "-*"))
    if not dirs:
        sys.exit(f"task_figures: no lab {nn} in labs/ (there are: "
                 + ", ".join(d.name[:2] for d in sorted((ROOT / "labs").glob("[0-9][0-9]-*"))) + ")")
    lab_dir = dirs[0]
    slug = lab_dir.name[3:]
    target = f"{lab}-{slug}"
    solution_file = ROOT / "solutions" / lab_dir.name / f"{lab}.cpp"
    if not solution_file.exists():
        sys.exit(f"task_figures: {solution_file.relative_to(ROOT)} is missing (instructors only)")
    rel = f"labs/{lab_dir.name}/{lab}.cpp"
    committed = subprocess.run(["git", "-C", str(ROOT), "show", f"HEAD:{rel}"], capture_output=True, text=True)
    skeleton = committed.stdout if committed.returncode == 0 else (ROOT / rel).read_text()
    solution = solution_file.read_text()

    build = ROOT / "build" / "student"
    if not (build / "CMakeCache.txt").exists():
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-DLABKIT_SOLUTIONS=OFF",
                        "-DCMAKE_BUILD_TYPE=RelWithDebInfo"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(build), "--target", target, "-j2"], check=True, stdout=subprocess.DEVNULL)
    link = shlex.split((build / f"CMakeFiles/{target}.dir/link.txt").read_text())
    flags = make_flags(build, lab)
    compiler = (["ccache"] if shutil.which("ccache") else []) + [link[0]]

    tasks = sorted({t for t in re.findall(r'not_implemented\("' + lab + r'\.(t\d+)"\)', skeleton)})
    variants = [("stubs", skeleton, ""), ("solution", solution, "")]
    variants += [(f"only {t}", only(skeleton, solution, lab, t), "") for t in tasks]
    for task, old, new, about in BUGS.get(lab, []):
        if old not in solution:
            sys.exit(f"task_figures: the bug of {lab}.{task} no longer applies: '{old}' is not in the solution")
        variants.append((f"bug {task}", solution.replace(old, new, 1), about))

    work = ROOT / "out" / "task_figures" / lab
    shutil.rmtree(work, ignore_errors=True)
    figures, started = {}, time.time()
    for name, text, _ in variants:
        d = work / name.replace(" ", "_")
        d.mkdir(parents=True)
        (d / f"{lab}.cpp").write_text(text)
        obj, exe = d / f"{lab}.o", d / target
        subprocess.run(compiler + flags + ["-c", str(d / f"{lab}.cpp"), "-o", str(obj)], check=True)
        cmd = [str(obj) if a == f"lib{lab}_impl.a" else a for a in link]
        cmd[cmd.index("-o") + 1] = str(exe)
        subprocess.run(cmd, check=True, cwd=build)
        env = dict(os.environ, SDL_VIDEODRIVER="dummy")
        subprocess.run([str(exe), "--headless", "--out", str(d / "figures")], check=True, env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        figures[name] = {p.name: hashlib.sha256(p.read_bytes()).hexdigest()
                         for p in sorted((d / "figures").glob("*.png"))}
        print(f"  built and ran '{name}' ({time.time() - started:.0f} s)", flush=True)

    def changed(a, b):
        return [f for f in figures[a] if figures[a][f] != figures[b].get(f)]

    failed = 0
    print(f"\n{lab}: figures that differ (out of {len(figures['stubs'])} PNGs in {work.relative_to(ROOT)})")
    for name, _, about in variants[2:]:
        base = "stubs" if name.startswith("only") else "solution"
        diff = changed(name, base)
        failed += not diff
        print(f"  {'ok ' if diff else 'NO '} {name:8} vs {base:8}: {', '.join(diff) if diff else 'none'}"
              + (f"   [{about}]" if about else ""))
    print(f"{len(variants) - 2 - failed} passed, {failed} failed ({time.time() - started:.0f} s)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
