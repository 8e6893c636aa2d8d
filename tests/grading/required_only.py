#!/usr/bin/env python3
"""Writes a submission that does the required tasks only: each lab's reference solution with
every optional task's function (one whose skeleton body calls not_implemented("labNN.xK"))
put back to the skeleton's stub. CI grades it to prove that the required tasks alone give
full marks.

Usage: tests/grading/required_only.py KIT OUT     (KIT holds labs/ and solutions/)
"""
import pathlib
import re
import sys


def functions(text):
    """Top-level function definitions inside the file's namespace: {name: (start, end)}."""
    found, depth, start = {}, 0, None
    line_start = 0
    for i, ch in enumerate(text):
        if ch == "\n":
            line_start = i + 1
        elif ch == "{":
            if depth == 1 and start is None:  # a definition opening inside `namespace labNN {`
                head = text[text.rfind("\n\n", 0, i) + 2 : i]
                m = re.search(r"([A-Za-z_]\w*)\s*\(", head)
                if m:
                    start, name = text.rfind("\n\n", 0, i) + 2, m.group(1)
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth == 1 and start is not None:
                found[name] = (start, i + 1)
                start = None
    return found


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    kit, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    for skeleton in sorted(kit.glob("labs/[0-9][0-9]-*/lab[0-9][0-9].cpp")):
        solution = kit / "solutions" / skeleton.parent.name / skeleton.name
        stub_text, text = skeleton.read_text(), solution.read_text()
        stubs, defs = functions(stub_text), functions(text)
        optional = [n for n, (a, b) in stubs.items()
                    if re.search(r'not_implemented\("lab\d\d\.x\d+"\)', stub_text[a:b])]
        for name in sorted(optional, key=lambda n: -defs[n][0]):  # from the end: offsets hold
            if name not in defs:
                sys.exit(f"{solution}: no definition of {name} to replace")
            a, b = defs[name]
            sa, sb = stubs[name]
            text = text[:a] + stub_text[sa:sb] + text[b:]
        if optional and '#include "kit/task.hpp"' not in text:
            text = text.replace('#include "', '#include "kit/task.hpp"\n#include "', 1)
        dest = out / skeleton.parent.name / skeleton.name
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_text(text)
        print(f"{dest}: optional tasks left as stubs: {', '.join(optional) or 'none'}")


if __name__ == "__main__":
    main()
