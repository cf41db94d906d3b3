"""Write examples/spatial/meshes/bracket.stl: an L-bracket, a non-convex STL part.

The bracket is an L profile in the xz-plane extruded 30 mm along y: a foot 40 x 5 mm
and an upright 5 x 35 mm at the foot's -x end (all in mm; its frame at the centre of
the foot's bottom face).  Every coordinate is an integer, written as an ASCII STL, so
the file reads back exactly and this script reproduces it byte for byte
(tests/apo3d/test_bracket_example.py checks that).

Run: ``python scripts/bracket_stl.py [OUT]`` (default: the example's path).
"""

from __future__ import annotations

import sys
from pathlib import Path

#: The L profile (x, z), counter-clockwise seen from -y; index 3 is the inner corner.
PROFILE = [(-20, 0), (20, 0), (20, 5), (-15, 5), (-15, 35), (-20, 35)]
#: The extrusion's extent along y.
DEPTH = (-15, 15)
OUT = Path(__file__).resolve().parent.parent / "examples" / "spatial" / "meshes" / "bracket.stl"


def _sub(a, b):
    return tuple(x - y for x, y in zip(a, b, strict=True))


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def triangles() -> list[tuple[tuple[int, int, int], ...]]:
    """The bracket's triangles, counter-clockwise seen from outside."""
    front = [(x, DEPTH[0], z) for x, z in PROFILE]  # the y = -15 cap, seen from -y
    back = [(x, DEPTH[1], z) for x, z in PROFILE]
    # the L is star-shaped from its inner corner: a fan from there covers each cap
    fan = [(3, 4, 5), (3, 5, 0), (3, 0, 1), (3, 1, 2)]
    # (x, z) counter-clockwise has the normal x × z = -y: outward on the front cap
    tris = [(front[a], front[b], front[c]) for a, b, c in fan]
    tris += [(back[a], back[c], back[b]) for a, b, c in fan]
    n = len(PROFILE)
    for i in range(n):
        j = (i + 1) % n
        tris += [(front[j], front[i], back[i]), (front[j], back[i], back[j])]
    return tris


def stl_text() -> str:
    """The ASCII STL text of the bracket (unit normals: every face is axis-aligned)."""
    lines = ["solid bracket"]
    for a, b, c in triangles():
        n = _cross(_sub(b, a), _sub(c, a))
        length = max(abs(x) for x in n)
        unit = [x // length for x in n]
        lines.append(f"  facet normal {unit[0]} {unit[1]} {unit[2]}")
        lines.append("    outer loop")
        lines += [f"      vertex {p[0]} {p[1]} {p[2]}" for p in (a, b, c)]
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid bracket")
    return "\n".join(lines) + "\n"


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else OUT
    out.write_text(stl_text(), encoding="ascii")
    print(f"wrote {out} ({len(triangles())} triangles)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
