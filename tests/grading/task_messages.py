#!/usr/bin/env python3
"""Checks that every failure of a planted bug explains itself (tests/grading/task_figures.sh
--messages runs it on the graded tests' verdict output, one variant at a time).

Usage: task_messages.py NN VARIANT VERDICT_OUTPUT

  bug-tK      some test of tK fails, only tests of tK fail, and every failure names the call and
              says "expected ..., got ..." (no Catch "with expansion", no "{?}")
  uses-tA-tB  task B calls task A's function and A has a bug: every failing test of B says
              "uses your ... (labNN.tA), which is wrong here: ... — fix labNN.tA first"
Prints each failure it read (the first of each test in full) and exits 1 when one does not hold.
"""
import re, sys

nn, variant, path = sys.argv[1:4]
text = open(path, errors="replace").read()

# The verdict reporter, without the grader's channel: "failed NAME", the failures, " end".
blocks = re.findall(r"^failed (.*?)\n(.*?)^ end$", text, re.S | re.M)
passed = re.findall(r"^passed (?!\()(.*)$", text, re.M)
loc = re.compile(r"^\S+:\d+: ", re.M)
bad = []


def task_of(name):
    m = re.match(r"lab%s\.([tx]\d+) " % nn, name)
    return m.group(1) if m else "?"


if variant.startswith("bug-"):
    task = variant[4:].split(".")[0]
    allowed = {task}
else:
    a, b = variant[5:].split("-")
    a = a.split(".")[0]  # uses-t1.2-t2: t1's second bug
    task, allowed = b, {a, b}

print("  %s: %d tests failed, %d passed" % (variant, len(blocks), len(passed)))
if not any(task_of(n) == task for n, _ in blocks):
    bad.append("no test of lab%s.%s fails: the bug goes unnoticed" % (nn, task))
for name, body in blocks:
    if task_of(name) not in allowed:
        bad.append("%s fails, but the bug is in lab%s.%s: a test of one task only" % (name, nn, task))
    starts = [m.start() for m in loc.finditer(body)] + [len(body)]
    failures = [body[starts[i]:starts[i + 1]].strip() for i in range(len(starts) - 1)]
    if not failures:
        bad.append("%s: a failure without a location and message:\n%s" % (name, body))
    for i, f in enumerate(failures):
        if i == 0:
            print("    %s\n      %s" % (name, f.replace("\n", "\n      ")))
        why = []
        if "{?}" in f:
            why.append("a value printed as {?}")
        if "with expansion" in f:
            why.append("Catch's raw 'with expansion'")
        if "is not implemented yet" in f or "threw an exception" in f or "crashed" in f:
            why.append("an exception or crash, not a checked value")
        if variant.startswith("uses-") and task_of(name) == task:
            if not re.search(r"uses your \w+ \(lab%s\.%s\), which is wrong here: .* = .*, "
                             r"expected .* — fix lab%s\.%s first" % (nn, a, nn, a), f):
                why.append("does not send the student to lab%s.%s" % (nn, a))
        elif not re.search(r"\w\(.*\).*: expected .+, got .+", f, re.S):
            why.append("no 'call(inputs): expected ..., got ...'")
        if why:
            bad.append("%s: %s:\n      %s" % (name, "; ".join(why), f.replace("\n", "\n      ")))

for b in bad:
    print("  BAD " + b)
sys.exit(1 if bad else 0)
