"""Fuzzing the 3-D surfaces: solids, mesh files and spatial scene data (issue 23).

The targets here join :data:`tests.support.fuzz_surfaces.ALL_TARGETS`:

- ``solids boxes``: two boxes, one possibly turned and moved, through
  :func:`~apo_sym.solids.detect_contacts`, :func:`~apo_sym.solids.penetration` and
  :func:`~apo_sym.solids.translation_is_free`, against an independent exact oracle
  for axis-aligned boxes (interval overlaps, the swept interval of a translation,
  the smallest axis overlap as the depth), then the same question turned by an
  exact rotation (the answers may not change);
- ``solids junk``: hostile points, poses and arguments to the solids entry points
  (:class:`~apo_sym.solids.SpatialPose` and its constructors,
  :class:`~apo_sym.solids.ConvexPolyhedron`, the three functions above);
- ``mesh files``: valid OBJ and binary STL files, truncated, with bytes replaced or
  lines rewritten, through :func:`~apo_sym.apo3d.mesh_pieces` (a valid cube must
  give its exact hull) and ``apo-sym modes MESH --on FIXED``;
- ``spatial scene data``: the example spatial scene with one value replaced by
  junk, through :func:`~apo_sym.apo3d.check_spatial_scene_data` and, written as
  YAML, ``apo-sym validate``.

Each keeps the common property (an answer or one ApoSymError within seconds;
on the command line one error line), and checks that its inputs are unchanged.
"""

from __future__ import annotations

import copy
import shutil
import struct
from collections.abc import Callable
from fractions import Fraction
from typing import Any

from hypothesis import strategies as st

from . import fuzzing
from .fuzz_surfaces import _workdir, quaternions, rotation3, small, snapshot, unchanged
from .fuzzing import TALLY, check_cli, guarded

# --- boxes against an exact interval oracle ------------------------------------------


def _overlap(lo_a, hi_a, lo_b, hi_b, closed: bool) -> bool:
    if closed:
        return all(lo_a[k] <= hi_b[k] and lo_b[k] <= hi_a[k] for k in range(3))
    return all(lo_a[k] < hi_b[k] and lo_b[k] < hi_a[k] for k in range(3))


def _sweep_free(lo_a, hi_a, lo_b, hi_b, d, dist) -> bool:
    """Whether box a translated by ``t d``, ``0 ≤ t ≤ dist``, never meets b's interior:
    each axis allows an open interval of t, their intersection must miss [0, dist]."""
    low, high = Fraction(-(10**9)), Fraction(10**9)
    for k in range(3):
        if d[k] == 0:
            if not (lo_a[k] < hi_b[k] and lo_b[k] < hi_a[k]):
                return True
            continue
        t1, t2 = Fraction(lo_b[k] - hi_a[k], d[k]), Fraction(hi_b[k] - lo_a[k], d[k])
        low, high = max(low, min(t1, t2)), min(high, max(t1, t2))
    return not (low < high and low < dist and high > 0)


def _depth2(lo_a, hi_a, lo_b, hi_b) -> Fraction:
    return min(min(hi_b[k] - lo_a[k], hi_a[k] - lo_b[k]) for k in range(3)) ** 2


#: Directions with rational lengths (so the executed translation is exact), by length.
_LENGTHS = {(1, 0, 0): 1, (0, 2, 0): 2, (0, 0, 1): 1, (3, 4, 0): 5, (1, 2, 2): 3, (2, 3, 6): 7,
            (0, 3, 4): 5, (2, 1, 2): 3}  # fmt: skip
_DIRECTIONS = [(1, 0, 0), (0, -2, 0), (0, 0, -1), (3, 4, 0), (1, -2, 2), (-2, 3, -6),
               (0, -3, -4), (2, -1, -2), (0, 0, 1), (-1, 0, 0)]  # fmt: skip


def check_solid_boxes(case: tuple) -> None:
    """Box pairs: contacts, penetration and free translation against the oracle, turned."""
    from apo_sym.solids import SpatialPose, box, detect_contacts, penetration, translation_is_free

    target = "solids boxes"
    lo_a, size_a, lo_b, size_b, q, d, dist = case
    hi_a = [x + s for x, s in zip(lo_a, size_a, strict=True)]
    hi_b = [x + s for x, s in zip(lo_b, size_b, strict=True)]
    a, b = box(lo_a, hi_a), box(lo_b, hi_b)
    inside = _overlap(lo_a, hi_a, lo_b, hi_b, closed=False)
    touching = _overlap(lo_a, hi_a, lo_b, hi_b, closed=True) and not inside
    found = unchanged(target, case, detect_contacts, a, b)
    if found is not None and bool(found) != touching:
        TALLY.fail(target, case, f"{len(found)} contacts; touching is {touching}")
    pen = unchanged(target, case, penetration, a, b)
    if pen is not None or inside:
        if pen is None or pen.depth_squared != _depth2(lo_a, hi_a, lo_b, hi_b):
            TALLY.fail(target, case, f"penetration {pen}; the boxes overlap by the oracle")
    free = unchanged(target, case, translation_is_free, a, b, d, dist)
    length = _LENGTHS[tuple(abs(x) for x in d)]  # the directions have rational lengths
    v = [x * Fraction(dist) / length for x in d]
    expected = None if inside else _sweep_free(lo_a, hi_a, lo_b, hi_b, v, 1)
    if free is not None and expected is not None and free != expected:
        TALLY.fail(target, case, f"translation_is_free {free}, the swept intervals say {expected}")
    pose = guarded(target, case, lambda: SpatialPose.from_quaternion(*q, translation=(1, -2, 3)))
    if pose is None:
        return
    ta, tb = a.transformed(pose), b.transformed(pose)
    turned = rotation3(*q)
    td = tuple(sum((r * x for r, x in zip(row, d, strict=True)), Fraction(0)) for row in turned)
    checks: dict[str, tuple[Callable[[], Any], Any]] = {
        "contacts turned": (
            lambda: len(detect_contacts(ta, tb)),
            None if found is None else len(found),
        ),
        "penetration turned": (
            lambda: (p := penetration(ta, tb)) and p.depth_squared,
            pen and pen.depth_squared,
        ),
        "translation turned": (lambda: translation_is_free(ta, tb, td, dist), free),
    }
    for name, (call, want) in checks.items():
        got = guarded(target, case, call)
        if want is not None and got is not None and got != want:
            TALLY.fail(target, case, f"{name}: {got}, unturned {want}")


box_cases = st.tuples(
    st.tuples(small, small, small),
    st.tuples(*[st.integers(1, 3)] * 3),
    st.tuples(small, small, small),
    st.tuples(*[st.integers(1, 3)] * 3),
    quaternions,
    st.sampled_from(_DIRECTIONS),
    st.sampled_from([0, 1, 2, Fraction(1, 2), 5]),
)


# --- junk to the solids entry points -------------------------------------------------

_points = st.one_of(
    st.lists(st.tuples(small, small, small), max_size=9),
    st.lists(st.tuples(fuzzing.coordinate, fuzzing.coordinate, fuzzing.coordinate), max_size=6),
    st.lists(st.lists(fuzzing.coordinate, max_size=4), max_size=5),
    fuzzing.junk,
)


def check_solid_junk(case: tuple[str, Any]) -> None:
    """Hostile arguments: an answer or one ApoSymError, every argument unchanged."""
    from apo_sym import solids

    target = "solids junk"
    name, args = case
    cube = solids.box((0, 0, 0), (1, 1, 1))
    calls: dict[str, Callable[..., Any]] = {
        "SpatialPose": lambda r, t: solids.SpatialPose(r, t),
        "from_quaternion": lambda q, t: solids.SpatialPose.from_quaternion(*q, translation=t),
        "from_axis_angle_float": lambda ax, an: solids.SpatialPose.from_axis_angle_float(ax, an),
        "from_float": lambda r, t: solids.SpatialPose.from_float(r, t),
        "ConvexPolyhedron": lambda p, _: solids.ConvexPolyhedron(p),
        "detect_contacts": lambda p, tol: solids.detect_contacts(
            cube, solids.ConvexPolyhedron(p), tol
        ),
        "penetration": lambda p, _: solids.penetration(solids.ConvexPolyhedron(p), cube),
        "translation_is_free": lambda d, s: solids.translation_is_free(cube, cube, d, s),
    }
    unchanged(target, case, calls[name], *args)


_triple = st.one_of(
    st.tuples(fuzzing.coordinate, fuzzing.coordinate, fuzzing.coordinate),
    st.lists(fuzzing.coordinate, max_size=5),
    fuzzing.junk,
)
_matrix = st.one_of(st.lists(_triple, max_size=4), fuzzing.junk)
_row = st.one_of(
    st.tuples(fuzzing.coordinate, fuzzing.coordinate, fuzzing.coordinate),
    st.lists(fuzzing.coordinate, max_size=5),
)
solid_junk_cases = st.one_of(
    st.tuples(st.just("SpatialPose"), st.tuples(_matrix, _triple)),
    st.tuples(st.just("from_quaternion"), st.tuples(st.tuples(*[fuzzing.coordinate] * 4), _triple)),
    st.tuples(st.just("from_axis_angle_float"), st.tuples(_triple, fuzzing.coordinate)),
    st.tuples(
        st.just("from_float"),
        st.tuples(
            st.one_of(
                st.lists(st.one_of(_row, st.none(), st.integers()), max_size=4),
                st.none(),
                st.integers(),
            ),
            _triple,
        ),
    ),
    st.tuples(st.sampled_from(["ConvexPolyhedron", "penetration"]), st.tuples(_points, st.none())),
    st.tuples(st.just("detect_contacts"), st.tuples(_points, fuzzing.coordinate)),
    st.tuples(st.just("translation_is_free"), st.tuples(_triple, fuzzing.coordinate)),
)


# --- mesh files ------------------------------------------------------------------------


def _stl(vertices: list[tuple[int, int, int]], faces: list[tuple[int, ...]]) -> bytes:
    out = [b"\0" * 80, struct.pack("<I", len(faces))]
    for f in faces:
        out.append(struct.pack("<3f", 0, 0, 0))
        out += [struct.pack("<3f", *vertices[i]) for i in f]
        out.append(b"\0\0")
    return b"".join(out)


def _valid_meshes() -> dict[str, bytes]:
    from apo_sym.apo3d import CUBE_OBJ

    verts = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    faces = [
        tuple(int(i) - 1 for i in line.split()[1:])
        for line in CUBE_OBJ.splitlines()
        if line[0] == "f"
    ]
    return {"obj": CUBE_OBJ.encode(), "stl": _stl(verts, faces)}


_VALID = _valid_meshes()
#: Replacements for one OBJ token: what a damaged or odd file may hold.
_TOKENS = ["nan", "inf", "-0", "0", "-1", "-9", "99", "1/3", "1e-400", "1e400", "1" + "0" * 400,
           "", "x", "1e-300", "0.5", "2", "\xff", "v", "f"]  # fmt: skip


@st.composite
def mesh_cases(draw: Callable) -> tuple[str, bytes, bool]:
    """``(kind, bytes, through_cli)``: a valid cube, or one damaged by a few edits."""
    kind = draw(st.sampled_from(["obj", "stl"]))
    data = bytearray(_VALID[kind])
    for _ in range(draw(st.integers(0, 3))):
        how = draw(
            st.sampled_from(
                ["truncate", "byte", "token"] if kind == "obj" else ["truncate", "byte"]
            )
        )
        if how == "truncate" and data:
            del data[draw(st.integers(0, len(data) - 1)) :]
        elif how == "byte" and data:
            data[draw(st.integers(0, len(data) - 1))] = draw(st.integers(0, 255))
        elif how == "token":
            words = bytes(data).decode("utf-8", "replace").split(" ")
            words[draw(st.integers(0, len(words) - 1))] = draw(st.sampled_from(_TOKENS))
            data = bytearray(" ".join(words).encode("utf-8", "replace"))
    return kind, bytes(data), draw(st.booleans())


def check_mesh_file(case: tuple[str, bytes, bool]) -> None:
    """A mesh file through the loader, or ``apo-sym modes`` resting it on a table mesh."""
    from apo_sym.apo3d import mesh_pieces
    from apo_sym.solids import box

    kind, data, through_cli = case
    target = "mesh files"
    work = _workdir()
    try:
        path = work / f"m.{kind}"
        path.write_bytes(data)
        if through_cli:
            table = work / "table.obj"
            table.write_text(_table_obj())
            check_cli(target, ["modes", str(path), "--on", str(table)], case)
        else:
            pieces = guarded(target, case, lambda: mesh_pieces(path, Fraction(1), "mesh"))
            if data == _VALID[kind] and pieces != (box((0, 0, 0), (1, 1, 1)),):
                TALLY.fail(target, case, f"the unit cube read as {pieces}")
        if path.read_bytes() != data:
            TALLY.fail(target, case, "the mesh file changed")
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _table_obj() -> str:
    """A 4 × 4 × 1 slab whose top is z = 0, under the unit cube."""
    from apo_sym.apo3d import CUBE_OBJ

    lines = []
    for line in CUBE_OBJ.splitlines():
        if line.startswith("v "):
            x, y, z = (int(c) for c in line.split()[1:])
            line = f"v {4 * x - 2} {4 * y - 2} {z - 1}"
        lines.append(line)
    return "\n".join(lines) + "\n"


# --- spatial scene data ------------------------------------------------------------------


#: Replacement values drawn as they are (the lists and mappings among them are copied
#: before they go into a scene, which a later replacement may change).
SCENE_CONSTANTS = ("1e300", "4d", "3d", "", "table", "box", [], {}, [1, 2], [1e300, 19, 50])
_scene_values = st.one_of(
    fuzzing.numbers,
    fuzzing.junk,
    st.sampled_from(SCENE_CONSTANTS),
    st.lists(fuzzing.mostly_small, max_size=5),
)


@st.composite
def scene_cases(draw: Callable) -> tuple[dict, bool]:
    """``(data, through_cli)``: the example spatial scene with 1-2 values replaced."""
    from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE

    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    for _ in range(draw(st.integers(1, 2))):
        path = draw(st.sampled_from(fuzzing._paths(data)[1:]))
        holder = data
        for key in path[:-1]:
            holder = holder[key]
        # a copy: a second replacement inside a drawn [1, 2] would change the constant
        # itself, and hypothesis then finds the strategy inconsistent (the run stops)
        holder[path[-1]] = copy.deepcopy(draw(_scene_values))
    return data, draw(st.booleans())


def check_scene_data(case: tuple[dict, bool]) -> None:
    """Spatial scene data through the builder (data unchanged) or ``apo-sym validate``."""
    import yaml

    from apo_sym.apo3d import check_spatial_scene_data

    data, through_cli = case
    target = "spatial scene data"
    if not through_cli:
        before = snapshot(data)
        result = guarded(target, case, lambda: check_spatial_scene_data(data, "s"))
        if snapshot(data) != before:
            TALLY.fail(target, case, "the scene data changed")
        if result is not None and (result[0] is None) == (not result[1]):
            TALLY.fail(target, case, "a scene with no problems, or problems and a scene")
        return
    try:
        text = yaml.safe_dump(data)
    except Exception:  # junk that YAML cannot write (an object): nothing to validate
        return
    work = _workdir()
    try:
        (work / "s.yaml").write_text(text, encoding="utf-8")
        check_cli(target, ["validate", str(work / "s.yaml")], case)
    finally:
        shutil.rmtree(work, ignore_errors=True)


TARGETS: dict[str, tuple[st.SearchStrategy, Callable[[Any], None]]] = {
    "solids boxes": (box_cases, check_solid_boxes),
    "solids junk": (solid_junk_cases, check_solid_junk),
    "mesh files": (mesh_cases(), check_mesh_file),
    "spatial scene data": (scene_cases(), check_scene_data),
}
