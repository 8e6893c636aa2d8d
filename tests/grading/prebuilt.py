#!/usr/bin/env python3
"""The build's own commands for one lab file, for grading without CMake (grade.py --prebuilt,
./labkit grade --class): one build of the kit serves every submission; each submission's lab
file is compiled with exactly the flags the build uses and linked with exactly its link line,
into the submission's own folder. Nothing is written into the build.

    prebuilt.py object  BDIR LAB            the object CMake builds LAB's file into
    prebuilt.py source  BDIR LAB            the lab file the build compiles
    prebuilt.py compile BDIR LAB SRC OBJ    compile SRC (the student's copy) into OBJ
    prebuilt.py link    BDIR LAB OBJ BIN    link LAB's test program with OBJ as the lab's code
    prebuilt.py table   BDIR LAB BIN        link LAB's test program with no lab code at all
                                            (the lab's functions left unresolved, never called):
                                            enough to list its tests (LABKIT_TABLE_OUT)
"""
import json
import os
import shlex
import subprocess
import sys


def entry(bdir, lab):
    with open(os.path.join(bdir, "compile_commands.json")) as f:
        for e in json.load(f):
            if os.path.basename(e["file"]) == lab + ".cpp" and \
               ("/" + lab + "_impl.dir/") in e.get("command", ""):
                return e
    sys.exit(f"prebuilt: {bdir} has no compile command for {lab}.cpp")


def main(argv):
    what, bdir, lab = argv[1], argv[2], argv[3]
    e = entry(bdir, lab)
    args = shlex.split(e["command"])
    out = args.index("-o")
    if what == "object":
        print(os.path.normpath(os.path.join(e["directory"], args[out + 1])))
        return 0
    if what == "source":
        print(e["file"])
        return 0
    if what == "compile":
        src, obj = os.path.abspath(argv[4]), os.path.abspath(argv[5])
        args[out + 1] = obj
        args = [src if a == e["file"] else a for a in args]
        return subprocess.call(args, cwd=e["directory"])
    if what in ("link", "table"):
        obj = os.path.abspath(argv[4]) if what == "link" else None
        binary = os.path.abspath(argv[5] if what == "link" else argv[4])
        with open(os.path.join(bdir, "CMakeFiles", lab + "_test.dir", "link.txt")) as f:
            link = shlex.split(f.read())
        # (the lab's object, as the link line names it: relative to BDIR)
        impl = os.path.relpath(os.path.join(e["directory"], args[out + 1]), bdir)
        if impl not in link:
            sys.exit(f"prebuilt: the link line of {lab}_test has no {impl}")
        link = [obj if a == impl else a for a in link]
        link[link.index("-o") + 1] = binary
        if obj is None:
            # Not position-independent, so the missing functions resolve to nothing at link
            # time and the loader has nothing to look up.
            link = [a for a in link if a is not None]
            # (GNU ld: gold would leave them for the loader to look up, and fail there)
            link[1:1] = ["-no-pie", "-Wl,--unresolved-symbols=ignore-all"]
            link.append("-fuse-ld=bfd")
        return subprocess.call(link, cwd=bdir)
    sys.exit(f"prebuilt: unknown command {what}")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
