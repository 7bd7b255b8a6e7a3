#!/usr/bin/env python3
"""Fails when an #include crosses softlab's layers the wrong way.

The layers, lowest first (README "Layout"): neighbors/ < solver/ < run/ < lab/ < bench/, tools/.
A file may include its own folder and the folders below it; tests/ may include anything.
Usage: check_layers.py ROOT   (exit 1 and one line per offending include)
       check_layers.py --self-test
"""
import pathlib
import re
import sys
import tempfile

# What each top-level folder may include, besides itself.
ALLOWED = {
    "neighbors": set(),
    "solver": {"neighbors"},
    "run": {"neighbors", "solver"},
    "lab": {"neighbors", "solver", "run"},
    "bench": {"neighbors", "solver", "run"},
    "tools": {"neighbors", "solver", "run", "lab"},
}
LAYERS = set(ALLOWED) | {"tests"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')
SOURCES = (".cpp", ".hpp", ".h", ".cc", ".in")


def violations(root):
    root = pathlib.Path(root)
    found = []
    for folder, allowed in ALLOWED.items():
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in SOURCES or not path.is_file():
                continue
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = m.group(1)
                parts = pathlib.PurePosixPath(target).parts
                where = f"{path.relative_to(root)}:{number}: #include \"{target}\""
                if ".." in parts:
                    found.append(f"{where}: climbs out of its folder with '..'")
                elif len(parts) > 1 and parts[0] in LAYERS and parts[0] != folder and parts[0] not in allowed:
                    found.append(f"{where}: {folder}/ may not include {parts[0]}/ (a layer above it)")
    return found


def self_test():
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        for folder in ALLOWED:
            (root / folder).mkdir()
        (root / "solver" / "ok.hpp").write_text('#include "neighbors/types.hpp"\n#include <vector>\n')
        (root / "run" / "ok.cpp").write_text('#include "solver/world.hpp"\n#include "run/csv.hpp"\n')
        assert violations(root) == [], violations(root)
        (root / "neighbors" / "bad.hpp").write_text('#include <cstdint>\n#include "solver/types.hpp"\n')
        (root / "solver" / "bad.cpp").write_text('  #  include "lab/studies.hpp"\n#include "../run/x.hpp"\n')
        found = violations(root)
        assert len(found) == 3, found
        assert found[0].startswith("neighbors/bad.hpp:2:") and "solver/" in found[0], found
        assert any("solver/bad.cpp:1:" in f and "lab/" in f for f in found), found
        assert any("solver/bad.cpp:2:" in f and ".." in f for f in found), found
    print("check_layers self-test: 1 clean tree passed, 3 planted violations found")


def main():
    if sys.argv[1:] == ["--self-test"]:
        self_test()
        return 0
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    found = violations(sys.argv[1])
    for f in found:
        print(f)
    print(f"check_layers: {len(found)} include(s) crossing a layer the wrong way")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
