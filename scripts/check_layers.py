#!/usr/bin/env python3
"""The include arrows point one way (docs/architecture.md).

The library's rooms, lowest first: the top-level headers (error, limits,
version, parallel), io, signal, assess, road, model, tire, solve, study. A
file in a room includes from its own room or a lower one; nothing in the
library includes from apps/ or python/, and the Python bindings do not
include the command line's files. Prints every arrow against the order and
exits 1 if there is one that is not in KNOWN (the leaks still to be
removed, each named; one that is gone must be struck from KNOWN too).
The Python package's modules import one another without a circle (a
function's own imports included: a lazy import still ties two modules).

    python3 scripts/check_layers.py [--count]
"""
import ast
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ORDER = ["(top)", "io", "signal", "assess", "road", "tire", "model", "solve", "study"]
RANK = {r: i for i, r in enumerate(ORDER)}
# Leaks still to be removed: (file, included header).
KNOWN = set()
# The Python bindings once shared the command line's set-up; now nothing
# in python/src may include from apps/.
KNOWN_PYTHON_CLI = False

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def room_of(path):
    """(front end or room) of a file, relative to ROOT."""
    parts = path.split("/")
    if parts[0] in ("src", "include") and len(parts) > 2 and parts[1] == "roughride":
        return parts[2] if len(parts) > 3 else "(top)"
    if parts[0] == "apps":
        return "apps"
    if parts[0] == "python":
        return "python"
    return None


def room_of_header(header, including_room):
    if header.startswith("roughride/"):
        parts = header.split("/")
        return parts[1] if len(parts) > 2 else "(top)"
    if header.startswith("apps/") or header.startswith("../apps") or "cli_common" in header:
        return "apps"
    return including_room  # a relative include: the same room


def arrows():
    out = []
    for top in ("src", "include", "apps", "python/src"):
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for name in files:
                if not name.endswith((".cpp", ".hpp", ".h")):
                    continue
                path = os.path.relpath(os.path.join(dirpath, name), ROOT)
                room = room_of(path)
                with open(os.path.join(ROOT, path), errors="replace") as f:
                    for line in f:
                        m = INCLUDE.match(line)
                        if m:
                            out.append((path, room, m.group(1), room_of_header(m.group(1), room)))
    return out


def against_the_order(path, room, header, target):
    if room in RANK:
        return target in ("apps", "python") or (target in RANK and RANK[target] > RANK[room])
    if room == "python":
        return target == "apps"
    return False


def python_imports():
    """{module: set of the package's modules it imports} for python/roughride."""
    folder = os.path.join(ROOT, "python", "roughride")
    modules = {n[:-3] for n in os.listdir(folder) if n.endswith(".py")}
    graph = {}
    for m in sorted(modules):
        with open(os.path.join(folder, m + ".py")) as f:
            tree = ast.parse(f.read(), m)
        deps = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level == 1:
                    names = [node.module] if node.module else [a.name for a in node.names]
                elif node.module and node.module.startswith("roughride."):
                    names = [node.module.split(".")[1]]
                elif node.module == "roughride":
                    names = [a.name for a in node.names]
                else:
                    names = []
            elif isinstance(node, ast.Import):
                names = [a.name.split(".")[1] for a in node.names if a.name.startswith("roughride.")]
            else:
                continue
            deps |= {n.split(".")[0] for n in names if n and n.split(".")[0] in modules and n.split(".")[0] != m}
        graph[m] = deps
    return graph


def python_circles():
    """The import circles of the Python package, each as a list of modules."""
    graph, circles, seen = python_imports(), [], set()
    def visit(m, path):
        for d in sorted(graph[m]):
            if d in path:
                circle = path[path.index(d):]
                key = frozenset(circle)
                if key not in seen:
                    seen.add(key)
                    circles.append(circle + [d])
            elif len(path) < len(graph):
                visit(d, path + [d])
    for m in sorted(graph):
        visit(m, [m])
    return circles


def main():
    circles = python_circles()
    for c in circles:
        print("import circle in the Python package: " + " -> ".join(c), file=sys.stderr)
    bad = [(p, h) for p, r, h, t in arrows() if against_the_order(p, r, h, t)]
    known = [(p, h) for p, h in bad if (p, h) in KNOWN or (KNOWN_PYTHON_CLI and p.startswith("python/src/"))]
    new = [x for x in bad if x not in known]
    stale = sorted(KNOWN - set(bad))
    if "--count" in sys.argv:
        print(f"{len(bad)} include arrows against the layer order ({len(known)} known leaks)")
    for p, h in known:
        print(f"known leak: {p} includes {h}")
    for p, h in new:
        print(f"against the layer order: {p} includes {h}", file=sys.stderr)
    for p, h in stale:
        print(f"gone, strike it from KNOWN: {p} includes {h}", file=sys.stderr)
    return 1 if new or stale or circles else 0


if __name__ == "__main__":
    sys.exit(main())
