#!/usr/bin/env python3
"""softlab's structure rules, as tests (README "Layout", "Where to add").

  check_structure.py layers ROOT   an #include that crosses a layer the wrong way: the layers,
                                   lowest first, are core/ < neighbors/ < solver/ < run/ < lab/ < bench/,
                                   harness/, tools/; a file may include its own folder and those below it,
                                   tests/ anything
  check_structure.py sizes ROOT    a source file over 400 lines or a function over 80, unless a
                                   comment holding "long:" says why (above the function, or in
                                   the file's first lines)
  check_structure.py format ROOT   a C++ file that clang-format (.clang-format at ROOT) would
                                   change; CLANG_FORMAT names the program
  check_structure.py --self-test   plants violations of each rule and checks they are found

Each prints one line per finding, then a count, and exits 1 when there is any.
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

# What each top-level folder may include, besides itself.
ALLOWED = {
    "core": set(),
    "neighbors": {"core"},
    "solver": {"core", "neighbors"},
    "run": {"core", "neighbors", "solver"},
    "lab": {"core", "neighbors", "solver", "run"},
    "bench": {"core", "neighbors", "solver", "run"},
    "harness": {"core", "neighbors", "solver", "run"},
    "tools": {"core", "neighbors", "solver", "run", "lab"},
}
LAYERS = set(ALLOWED) | {"tests"}
# The rooms of solver/, lowest first: a file may include its own room and those below it. A room
# above may reach a room's names through its table alone (TABLES): the scene reader checks an
# added force term's or
# integrator's name, never builds one.
ROOMS = ("kernels", "mesh", "scene", "model", "forces", "collision", "integrators", "measures", "world")
TABLES = {"solver/integrators/table.hpp", "solver/forces/added_term.hpp"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')
SOURCES = (".cpp", ".hpp", ".h", ".cc", ".in")


MAX_FILE, MAX_FUNCTION = 400, 80
FOLDERS = ("core", "neighbors", "solver", "run", "lab", "bench", "harness", "tools", "tests")
START = re.compile(r"^\s*[\w:<>,~&*\[\]\s]+\([^;]*\)\s*(const)?\s*(override)?\s*(noexcept)?\s*(->\s*[\w:<>]+\s*)?\{\s*$")
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|else|do|return)\b")


def violations(root):
    root = pathlib.Path(root)
    found = []
    for folder, allowed in ALLOWED.items():
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in SOURCES or not path.is_file():
                continue
            rel = path.relative_to(root)
            if folder == "solver" and (len(rel.parts) < 3 or rel.parts[1] not in ROOMS):
                found.append(f"{rel}: a file outside solver/'s rooms ({', '.join(ROOMS)})")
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
                elif folder == "solver" and parts[0] == "solver":
                    found += room_violation(path.relative_to(root), number, target)
    return found


def room_violation(rel, number, target):
    """An include from one room of solver/ into a room above it (not through its table)."""
    here = rel.parts[1] if len(rel.parts) > 2 else None
    there = pathlib.PurePosixPath(target).parts
    where = f"{rel}:{number}: #include \"{target}\""
    if here not in ROOMS:
        return []  # the file itself is reported
    if len(there) < 3 or there[1] not in ROOMS:
        return [f"{where}: names no room of solver/"]
    if ROOMS.index(there[1]) > ROOMS.index(here) and target not in TABLES:
        return [f"{where}: solver/{here}/ may not include solver/{there[1]}/ (a room above it)"]
    return []


def function_lengths(lines):
    """(first line, length) of each function body, by brace depth from a definition line."""
    out = []
    k = 0
    while k < len(lines):
        line = lines[k]
        # A signature over several lines: join it back up to the line that opens its '('.
        back = 0
        while line.count("(") < line.count(")") and back < 6 and k - back > 0:
            back += 1
            line = lines[k - back].strip() + " " + line.strip()
        if START.match(line) and not CONTROL.match(line) and "=" not in line.split("(")[0]:
            depth, j = 0, k
            while j < len(lines):
                code = re.sub(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])*\'|//.*', "", lines[j])
                depth += code.count("{") - code.count("}")
                if depth <= 0:
                    break
                j += 1
            out.append((k - back, j - k + 1 + back))
            k = j + 1
        else:
            k += 1
    return out


def oversized(root):
    root = pathlib.Path(root)
    problems = []
    for folder in FOLDERS:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".cpp", ".hpp", ".py") or "data" in path.parts:
                continue
            lines = path.read_text(errors="replace").splitlines()
            rel = path.relative_to(root)
            if len(lines) > MAX_FILE and not any("long:" in l for l in lines[:5]):
                problems.append(f"{rel}: {len(lines)} lines (more than {MAX_FILE}, and no 'long:' reason at the top)")
            if path.suffix == ".py":
                continue
            for start, length in function_lengths(lines):
                if length > MAX_FUNCTION and not (start > 0 and "long:" in lines[start - 1]):
                    problems.append(f"{rel}:{start + 1}: a function of {length} lines (more than {MAX_FUNCTION})")
    return problems


def unformatted(root):
    """The C++ files that `clang-format` (CLANG_FORMAT, the .clang-format at root) would change."""
    root = pathlib.Path(root)
    tool = os.environ.get("CLANG_FORMAT") or shutil.which("clang-format")
    if not tool:
        return ["clang-format not found (tools/install-deps.sh installs it; CLANG_FORMAT names another)"]
    paths = [p for folder in FOLDERS if (root / folder).is_dir() for p in sorted((root / folder).rglob("*"))
             if p.is_file() and p.suffix in (".cpp", ".hpp", ".h", ".cc") and "node_modules" not in p.parts]
    problems = []
    for k in range(0, len(paths), 64):
        r = subprocess.run([tool, "--dry-run", "--Werror", f"--style=file:{root / '.clang-format'}",
                            *map(str, paths[k:k + 64])], capture_output=True, text=True)
        problems += sorted({str(pathlib.Path(line.split(":", 1)[0]).relative_to(root)) + ": not formatted (clang-format -i it)"
                            for line in r.stderr.splitlines() if ": error:" in line})
    return problems


def self_test():
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        for folder in ALLOWED:
            (root / folder).mkdir()
        (root / "solver" / "mesh").mkdir()
        (root / "solver" / "mesh" / "ok.hpp").write_text('#include "neighbors/types.hpp"\n#include <vector>\n')
        (root / "run" / "ok.cpp").write_text('#include "solver/world/world.hpp"\n#include "run/csv.hpp"\n')
        assert violations(root) == [], violations(root)
        (root / "neighbors" / "bad.hpp").write_text('#include <cstdint>\n#include "solver/types.hpp"\n')
        (root / "core" / "bad.hpp").write_text('#include "neighbors/types.hpp"\n')
        (root / "solver" / "bad.cpp").write_text('  #  include "lab/studies.hpp"\n#include "../run/x.hpp"\n')
        (root / "solver" / "model").mkdir(exist_ok=True)
        (root / "solver" / "scene").mkdir()
        (root / "solver" / "model" / "ok.hpp").write_text('#include "solver/scene/scene.hpp"\n')
        (root / "solver" / "scene" / "ok.cpp").write_text('#include "solver/integrators/table.hpp"\n')
        (root / "solver" / "scene" / "bad.cpp").write_text('#include "solver/forces/spring_force.hpp"\n')
        found = violations(root)
        assert len(found) == 6, found
        assert any(f.startswith("solver/scene/bad.cpp:1:") and "room above" in f for f in found), found
        assert any(f.startswith("solver/bad.cpp: a file outside") for f in found), found
        assert any(f.startswith("core/bad.hpp:1:") and "neighbors/" in f for f in found), found
        assert any(f.startswith("neighbors/bad.hpp:2:") and "solver/" in f for f in found), found
        assert any("solver/bad.cpp:1:" in f and "lab/" in f for f in found), found
        assert any("solver/bad.cpp:2:" in f and ".." in f for f in found), found
        long_body = "\n".join(["int f() {"] + ["  ++x;"] * 85 + ["}"])
        (root / "run" / "long.cpp").write_text(long_body + "\n")
        (root / "run" / "reasoned.cpp").write_text("// long: a table\n" + long_body + "\n")
        found = oversized(root)
        assert len(found) == 1 and found[0].startswith("run/long.cpp:1:"), found
    if os.environ.get("CLANG_FORMAT") or shutil.which("clang-format"):
        with tempfile.TemporaryDirectory() as d:
            root = pathlib.Path(d)
            (root / "core").mkdir()
            shutil.copy(pathlib.Path(__file__).resolve().parent.parent / ".clang-format", root / ".clang-format")
            (root / "core" / "neat.hpp").write_text("int f() { return 1; }\n")
            (root / "core" / "messy.cpp").write_text("int  g( ){return 2;}\n")
            found = unformatted(root)
            assert found == ["core/messy.cpp: not formatted (clang-format -i it)"], found
    print("check_structure self-test: clean trees pass; 4 planted layer violations, 2 room violations, 1 long function"
          " and (with clang-format) 1 unformatted file found")



def main():
    if sys.argv[1:] == ["--self-test"]:
        self_test()
        return 0
    checks = {"layers": (violations, "include(s) crossing a layer the wrong way"),
              "sizes": (oversized, "file(s) or function(s) over the limits"),
              "format": (unformatted, "file(s) clang-format would change")}
    if len(sys.argv) != 3 or sys.argv[1] not in checks:
        print(__doc__, file=sys.stderr)
        return 2
    check, what = checks[sys.argv[1]]
    found = check(sys.argv[2])
    for f in found:
        print(f)
    print(f"check_structure {sys.argv[1]}: {len(found)} {what}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
