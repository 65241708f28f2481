#!/usr/bin/env python3
"""Checks the include graph between the library's areas (docs/architecture.md).

    scripts/check_includes.py [ROOT] [--graph]

Reads every `#include "mova/<area>/..."` (and `#include "../<area>/..."`) in ROOT/include/mova/
and ROOT/src/ (ROOT: this repository by default) and fails, exit 1, naming file, line and arrow,
on an include that does not point down the layers of LAYERS, on an area LAYERS does not name,
and on a cycle between areas. --graph prints the arrows between areas with their counts.
Standard library only: it runs before anything is built.
"""
import argparse
import pathlib
import re
import sys
from collections import defaultdict

# The one layering table, lowest first. A file of an area may include its own area and the areas
# of lower levels; areas on one level do not use each other. A new area, or an arrow this table
# forbids, is a decision: put the area on a level here and say why in docs/architecture.md.
LAYERS = [
    ("core",),                                         # recordings, errors, rotations, statistics
    ("signal", "io"),                                  # filters and spectra; files in and out
    ("orientation", "control"),                        # the EKF; linear systems, multisines, FRF
    ("calibration", "joint", "biomech", "sysid"),      # the methods built on them (generic)
    ("balance", "tremor"),                             # the experiments: Paper III, Paper IV
    ("sim",),                                          # simulators of everything below
]
LEVEL = {area: level for level, areas in enumerate(LAYERS) for area in areas}

INCLUDE = re.compile(r'^\s*#\s*include\s*"(?:mova/|\.\./)([A-Za-z0-9_]+)/')


def area_files(root):
    """(area, path) of every source file under include/mova/<area>/ and src/<area>/."""
    for top in (root / "include" / "mova", root / "src"):
        if not top.is_dir():
            continue
        for path in sorted(top.rglob("*")):
            if path.is_file() and path.suffix in (".hpp", ".cpp", ".h", ".cc", ".ipp"):
                relative = path.relative_to(top)
                if len(relative.parts) > 1:  # include/mova/version.hpp belongs to no area
                    yield relative.parts[0], path


def arrows(root):
    """{(from_area, to_area): [(path, line), ...]} for includes between different areas."""
    found = defaultdict(list)
    for area, path in area_files(root):
        with open(path, encoding="utf-8", errors="replace") as text:
            for number, line in enumerate(text, 1):
                match = INCLUDE.match(line)
                if match and match.group(1) != area:
                    found[(area, match.group(1))].append((path, number))
    return found


def cycles(edges):
    """Every elementary cycle's areas (each cycle once), by depth-first search from each area."""
    successors = defaultdict(set)
    for source, target in edges:
        successors[source].add(target)
    found = []
    for start in sorted(successors):
        # Cycles through `start` whose other areas all sort after it: each cycle is found once.
        stack = [(start, [start])]
        while stack:
            node, path = stack.pop()
            for nxt in sorted(successors[node]):
                if nxt == start:
                    found.append(path)
                elif nxt > start and nxt not in path:
                    stack.append((nxt, path + [nxt]))
    return found


def problems(root):
    """The messages of every violation, in a stable order."""
    found = arrows(root)
    messages = []
    areas = {area for pair in found for area in pair} | {area for area, _ in area_files(root)}
    for area in sorted(areas - LEVEL.keys()):
        messages.append(f"area '{area}' is not in the layering table: add it to LAYERS in "
                        f"scripts/check_includes.py and to docs/architecture.md")
    for (source, target), where in sorted(found.items()):
        if source not in LEVEL or target not in LEVEL or LEVEL[target] < LEVEL[source]:
            continue
        kind = "sideways (same level)" if LEVEL[target] == LEVEL[source] else "upward"
        for path, number in where:
            messages.append(f"{path.relative_to(root)}:{number}: {kind} include {source} -> "
                            f"{target} (level {LEVEL[source]} may use levels < {LEVEL[source]} "
                            f"only; move the code down or into {source})")
    for cycle in cycles(found):
        steps = []
        for source, target in zip(cycle, cycle[1:] + cycle[:1]):
            path, number = found[(source, target)][0]
            steps.append(f"{source} -> {target} ({path.relative_to(root)}:{number})")
        messages.append("cycle between areas: " + ", ".join(steps))
    return messages


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", nargs="?", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parents[1])
    parser.add_argument("--graph", action="store_true", help="print the arrows between areas")
    args = parser.parse_args()
    root = args.root.resolve()
    if not (root / "src").is_dir() and not (root / "include").is_dir():
        print(f"error: {root} has neither src/ nor include/", file=sys.stderr)
        return 2
    if args.graph:
        for (source, target), where in sorted(arrows(root).items()):
            print(f"{source} -> {target}: {len(where)}")
    messages = problems(root)
    for message in messages:
        print(f"error: {message}", file=sys.stderr)
    if messages:
        return 1
    count = len(arrows(root))
    print(f"include graph: {count} arrows between areas, all pointing down the layers, no cycle")
    return 0


if __name__ == "__main__":
    sys.exit(main())
