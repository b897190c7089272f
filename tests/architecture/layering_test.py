#!/usr/bin/env python3
"""The module map of docs/architecture.md, checked on every #include of the sources.

Each folder may include only the folders listed for it; PETSc and SLEPc headers appear only
in stability's sources and its internal petsc_error.hpp. Exit status 1 lists every include
that breaks the rule (file, line, the include and what the folder may use).
"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))

# folder -> folders its files may include (besides itself and the standard and third-party libraries)
ALLOWED = {
    "sim/core": [],
    "sim/mechanics": ["sim/core"],
    "sim/minimize": ["sim/core", "sim/mechanics"],
    "sim/chemistry": ["sim/core", "sim/mechanics"],
    "sim/run": ["sim/core", "sim/mechanics", "sim/minimize", "sim/chemistry"],
    "stability": ["sim/core", "sim/mechanics"],
    "analysis": ["sim/core"],
    "io": ["sim/core", "sim/mechanics", "sim/minimize", "sim/chemistry", "sim/run", "analysis"],
    "apps": ["sim/core", "sim/mechanics", "sim/minimize", "sim/chemistry", "sim/run", "stability", "analysis", "io",
             "cytoquake"],
}
PETSC_ALLOWED = re.compile(r"^stability/([^/]+\.cpp|petsc_error\.hpp)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')


def folder_of(rel):
    best = None
    for f in ALLOWED:
        if rel.startswith(f + "/") and (best is None or len(f) > len(best)):
            best = f
    return best


def target_folder(path):
    for f in sorted(ALLOWED, key=len, reverse=True):
        if path.startswith(f + "/"):
            return f
    if path.startswith("cytoquake/"):
        return "cytoquake"
    return None


def main():
    problems = []
    checked = 0
    for top in ("sim", "stability", "analysis", "io", "apps"):
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for name in files:
                if not name.endswith((".hpp", ".cpp")):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, name), ROOT)
                own = folder_of(rel)
                if own is None:
                    problems.append("%s: not in any folder of the module map" % rel)
                    continue
                with open(os.path.join(ROOT, rel)) as f:
                    for lineno, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        checked += 1
                        path = m.group(2)
                        if re.match(r"^(petsc|slepc)", path) and not PETSC_ALLOWED.match(rel):
                            problems.append("%s:%d: includes %s (PETSc/SLEPc headers belong to stability's sources)"
                                            % (rel, lineno, path))
                        if m.group(1) != '"':
                            continue
                        target = target_folder(path)
                        if target is None or target == own or target in ALLOWED[own]:
                            continue
                        problems.append("%s:%d: includes %s; %s may include only %s" %
                                        (rel, lineno, path, own, ", ".join([own] + ALLOWED[own])))
    for p in problems:
        print(p)
    print("%d includes checked, %d break the module map" % (checked, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
