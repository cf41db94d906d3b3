"""The bytes of a mesh file checked before trimesh reads them, to name what is wrong.

trimesh reads leniently: a vertex that is not finite, a face index 0 or beyond the
vertices, a vertex with two coordinates are dropped, wrapped round or read as
something else, and the mesh then looks merely "not closed" (or loads as the wrong
solid).  :func:`check_obj` and :func:`check_stl` find these first and say, in words,
which line, vertex or face is at fault; a file they pass is then read by trimesh.

Examples
--------
>>> check_obj(b"v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 4\\n")
'line 4: face 1 refers to vertex 4, but only 3 vertices come before it'
>>> check_obj(b"v 1/3 0 0\\n")
"line 1: vertex 1: coordinate '1/3' is not a decimal number (write e.g. 0.333)"
>>> check_stl(b"\\0" * 80 + (5).to_bytes(4, "little"))
'a binary STL announcing 5 triangles needs 334 bytes, the file has 84: truncated or damaged'
"""

from __future__ import annotations

import math
import re

__all__ = ["check_obj", "check_stl", "stl_is_binary"]

_MANTISSA = re.compile(r"^[+-]?(\d*)\.?(\d*)")


def _coordinate(token: str) -> str | None:
    """What is wrong with one OBJ coordinate, if anything (it is read as a float)."""
    try:
        value = float(token)
    except ValueError:
        hint = " (write e.g. 0.333)" if "/" in token else ""
        return f"coordinate {token[:20]!r} is not a decimal number{hint}"
    shown = token if len(token) <= 20 else f"{token[:12]}… ({len(token)} characters)"
    if not math.isfinite(value):
        return f"coordinate {shown!r} is not finite (or beyond the float range, ±1.8e308)"
    digits = _MANTISSA.match(token.strip())
    if value == 0 and digits is not None and re.search("[1-9]", "".join(digits.groups())):
        return f"coordinate {shown!r} is too small for a float (it would read as 0)"
    return None


def _vertex(parts: list[str]) -> str | None:
    if len(parts) < 3:
        return f"{len(parts)} coordinates (a vertex needs x y z)"
    problem = next((p for p in map(_coordinate, parts[:4]) if p is not None), None)
    if problem is None and len(parts) == 4 and float(parts[3]) != 1:
        return f"the weight w = {parts[3][:20]} (only w = 1 is read)"
    return problem


def _face(parts: list[str], count: int) -> str | None:
    if len(parts) < 3:
        return f"has {len(parts)} vertices (a face needs at least 3)"
    for token in parts:
        head = token.split("/")[0]
        try:
            index = int(head)
        except ValueError:
            return f"vertex index {head[:20]!r} is not an integer"
        if index == 0:
            return "has vertex index 0 (OBJ counts vertices from 1; -1 is the last one so far)"
        if index > count:
            return f"refers to vertex {index}, but only {count} vertices come before it"
        if index < -count:
            return f"refers to vertex {index} (counted back), but only {count} come before it"
    return None


def check_obj(data: bytes) -> str | None:
    """What is wrong with the vertex and face lines of a Wavefront OBJ file, if anything.

    Vertices ``v x y z`` (a fourth coordinate must be 1; colours after it are
    ignored) need finite decimal coordinates; faces ``f i j k …`` need at least
    three indices (``i``, ``i/t`` or ``i/t/n``), each naming a vertex defined
    before the face (from 1, or counted back from -1).  Other lines are not read.
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        return f"not a text OBJ file (byte {exc.start} is not UTF-8)"
    vertices = faces = 0
    for number, line in enumerate(text.splitlines(), 1):
        parts = line.split("#", 1)[0].split()
        if not parts or parts[0] not in ("v", "f"):
            continue
        if parts[0] == "v":
            vertices += 1
            problem = _vertex(parts[1:])
            if problem is not None:
                return f"line {number}: vertex {vertices}: {problem}"
        else:
            faces += 1
            problem = _face(parts[1:], vertices)
            if problem is not None:
                return f"line {number}: face {faces} {problem}"
    return None


def stl_is_binary(data: bytes) -> bool:
    """Whether an STL file is binary: it does not start ``solid`` or has a binary's size.

    (Some CAD programs start binary STL headers with ``solid`` too; their size gives
    them away: 84 bytes and 50 per announced triangle.)
    """
    if len(data) >= 84 and len(data) == 84 + 50 * int.from_bytes(data[80:84], "little"):
        return True
    return not data.lstrip()[:5].lower() == b"solid"


def check_stl(data: bytes) -> str | None:
    """What is wrong with the layout of a binary STL file, if anything.

    A binary STL is an 80-byte header, a 4-byte triangle count and 50 bytes per
    triangle; a file of any other size is truncated or damaged.  (ASCII STL files are
    left to trimesh.)  Coordinates that are not finite are found after reading.
    """
    if not stl_is_binary(data):
        return None
    if len(data) < 84:
        return f"a binary STL needs at least 84 bytes, the file has {len(data)}: truncated"
    count = int.from_bytes(data[80:84], "little")
    if count == 0:
        return "the binary STL announces 0 triangles: the file has no triangles"
    if len(data) != 84 + 50 * count:
        return (
            f"a binary STL announcing {count} triangles needs {84 + 50 * count} bytes, "
            f"the file has {len(data)}: truncated or damaged"
        )
    return None
