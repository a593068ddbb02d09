#!/usr/bin/env python3
"""Holds the source tree to its layers (docs/architecture.md): each folder includes only the
folders this table lets it, so the folders form no cycle; the public headers include only
each other; the CLI, the Python module and the example pipeline include only the public API;
no source file is longer than MAX_LINES (one concept a file). Prints each breach on one line
and exits 1 if there is any.

    tools/check_layers.py [REPO]"""
import pathlib
import re
import sys

# What each folder of src/ may include, besides itself; "zeta" is the public API (include/zeta).
ALLOWED = {
    "core": {"zeta"},
    "simd": {"core", "zeta"},
    "vdb": {"core", "simd", "zeta"},
    "generate": {"core", "zeta"},
    "integrate": {"core", "zeta"},
    "scene": {"core", "zeta"},
    "image": {"core", "zeta"},
    "render": {"core", "simd", "vdb", "integrate", "scene", "image", "zeta"},
    "vdb_render": {"core", "simd", "vdb", "render", "image", "zeta"},
    "accuracy": {"core", "vdb", "render", "image", "zeta"},
    "api": {"core", "vdb", "render", "vdb_render", "accuracy", "image", "scene", "zeta"},
    "cli": {"zeta"},
}
# Trees outside src/ and what they may include.
OUTSIDE = {
    "include/zeta": {"zeta"},
    "python": {"zeta"},
    "examples": {"zeta"},
}
# Longest file in src/ and include/: past it a file holds more than one concept.
MAX_LINES = 450
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([a-z_]+)/[^">]+[">]', re.M)


def folders_of(text):
    return {m.group(1) for m in INCLUDE.finditer(text)}


def check(repo):
    breaches = []
    sources = lambda d: [p for p in d.rglob("*") if p.suffix in (".h", ".cpp")]
    src = repo / "src"
    for folder in sorted(p.name for p in src.iterdir() if p.is_dir()):
        if folder not in ALLOWED:
            breaches.append(f"src/{folder}: a folder the layer table (tools/check_layers.py) does not know")
            continue
        for path in sources(src / folder):
            for used in folders_of(path.read_text()):
                # Only zeta's own folders are layers; <openvdb/...>, <tbb/...> are not.
                known = used in ALLOWED or used == "zeta"
                if known and used != folder and used not in ALLOWED[folder]:
                    breaches.append(f"{path.relative_to(repo)}: includes {used}/ (src/{folder} may include "
                                    f"{', '.join(sorted(ALLOWED[folder]))})")
    for tree, allowed in OUTSIDE.items():
        for path in sources(repo / tree):
            for used in folders_of(path.read_text()):
                if used in ALLOWED and used not in allowed:
                    breaches.append(f"{path.relative_to(repo)}: includes {used}/ (only the public API, zeta/)")
    for tree in ("src", "include"):
        for path in sources(repo / tree):
            lines = path.read_text().count("\n")
            if lines > MAX_LINES:
                breaches.append(f"{path.relative_to(repo)}: {lines} lines, over {MAX_LINES}")
    # A cycle in the table itself would let two folders include each other.
    def reaches(a, b, seen=()):
        return any(n == b or (n not in seen and n in ALLOWED and reaches(n, b, seen + (n,))) for n in ALLOWED[a])
    for folder in ALLOWED:
        if folder != "cli" and reaches(folder, folder):
            breaches.append(f"the layer table lets src/{folder} reach itself: a cycle")
    return breaches


if __name__ == "__main__":
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    found = check(repo)
    for line in found:
        print(line)
    print(f"layers: {len(found)} breaches")
    sys.exit(1 if found else 0)
