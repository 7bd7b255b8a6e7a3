#!/usr/bin/env python3
"""softlab tried as a hostile or careless user would: every way in, end to end.

usage: hostile_test.py SOFTLAB WORKDIR CASE [CASE ...]   (CASE: one of CASES below, or all)

Each case is one class of fault; it prints "pass: CASE ..." or "FAIL: ..." and the script exits 1
on the first failure. The server cases run a real `softlab view --serve 0` on 127.0.0.1. Nothing
outside WORKDIR is written: victims, devices and FIFOs are made inside it (a character device
with /dev/full's numbers when running as root).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hostile_files  # noqa: E402
import hostile_inputs  # noqa: E402
import hostile_serve  # noqa: E402
import hostile_util  # noqa: E402

CASES = {name[5:]: f for m in (hostile_serve, hostile_files, hostile_inputs)
         for name, f in sorted(vars(m).items()) if name.startswith("case_")}


def main():
    hostile_util.configure(sys.argv[1], sys.argv[2])
    names = sys.argv[3:] or ["all"]
    if names == ["all"]:
        names = list(CASES)
    for n in names:
        if n not in CASES:
            hostile_util.fail(f"no case {n!r} (cases: {', '.join(CASES)})")
        CASES[n]()
    return 0


if __name__ == "__main__":
    sys.exit(main())
