"""Exact convex decomposition of mesh parts (apo3d.mesh_decomposition), checked independently.

Each decomposition is checked against what the code under test does not compute: the
mesh's exact volume by the divergence theorem over its own triangles, pairwise
interiors by the exact penetration test of :mod:`apo_sym.solids`, and membership of
random points by trimesh's ray-based ``contains`` (away from the surface).
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest

from apo_sym.apo3d import (
    CUBE_OBJ,
    MESH_PIECE_LIMIT,
    mesh_decomposition,
    mesh_pieces,
    mesh_text_obj,
    volume6,
)
from apo_sym.errors import ApoSymError, SceneFileError
from apo_sym.solids import Solid, penetrates

trimesh = pytest.importorskip("trimesh")

_SIDES = {  # outward normal axis and sign -> the face's corners, counter-clockwise outside
    (0, -1): [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)],
    (0, 1): [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)],
    (1, -1): [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)],
    (1, 1): [(0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)],
    (2, -1): [(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)],
    (2, 1): [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
}


def voxel_obj(cells: set[tuple[int, int, int]]) -> str:
    """The outward triangulated surface of a union of unit cubes (no diagonal contacts)."""
    verts: dict[tuple[int, int, int], int] = {}
    faces = []
    for cell in sorted(cells):
        for (axis, sign), quad in _SIDES.items():
            nb = list(cell)
            nb[axis] += sign
            if tuple(nb) in cells:
                continue
            ids = [
                verts.setdefault(tuple(c + d for c, d in zip(cell, q, strict=True)), len(verts))
                for q in quad
            ]
            faces += [(ids[0], ids[1], ids[2]), (ids[0], ids[2], ids[3])]
    return mesh_text_obj(list(verts), faces)


def _box(nx, ny, nz):
    return set(itertools.product(range(nx), range(ny), range(nz)))


L_BRACKET = _box(3, 2, 1) | _box(1, 2, 3)  # a foot 3 long, an upright 3 high
U_CHANNEL = _box(3, 1, 1) | _box(1, 1, 3) | {(2, 0, 1), (2, 0, 2)}
RING = _box(3, 3, 1) - {(1, 1, 0)}  # a 3 x 3 plate with a square through-hole: genus 1
# the unit cube with its top pushed down to a point at its centre: oblique reflex edges
DENTED = CUBE_OBJ.rsplit("f 2 6 8", 1)[0] + "v 0.5 0.5 0.5\nf 2 6 9\nf 6 8 9\nf 8 4 9\nf 4 2 9\n"


def _rotated(text: str) -> str:
    """The mesh turned by an exact rotation (3-4-5 about z, then about x): oblique planes."""
    out = []
    for line in text.splitlines():
        if line.startswith("v "):
            x, y, z = (Fraction(t) for t in line.split()[1:])
            x, y = (3 * x - 4 * y) / 5, (4 * x + 3 * y) / 5
            y, z = (3 * y - 4 * z) / 5, (4 * y + 3 * z) / 5
            line = f"v {float(x)!r} {float(y)!r} {float(z)!r}"
        out.append(line)
    return "\n".join(out) + "\n"


def _scaled(text: str, k: int) -> str:
    return "".join(
        f"v {' '.join(str(k * int(t)) for t in line.split()[1:])}\n"
        if line.startswith("v ")
        else line + "\n"
        for line in text.splitlines()
    )


def _exact_volume6(path):
    """Six times the mesh's volume: divergence theorem over its triangles, as the file says."""
    mesh = trimesh.load(str(path), force="mesh")
    v = [tuple(Fraction(repr(c)) for c in row) for row in mesh.vertices.tolist()]
    total = Fraction(0)
    for a, b, c in mesh.faces.tolist():
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = v[a], v[b], v[c]
        total += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
    return total


def _plane_distance(mesh, points):
    """Each point's distance to the nearest face plane (a lower bound on the surface's)."""
    normals = mesh.face_normals
    offsets = np.einsum("ij,ij->i", normals, mesh.triangles[:, 0])
    return np.abs(points @ normals.T - offsets).min(axis=1)


def _write(tmp_path, text, name="m.obj"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("text", "count"),
    [
        (voxel_obj(L_BRACKET), 2),
        (voxel_obj(U_CHANNEL), 3),
        (voxel_obj(RING), 4),
        (DENTED, None),
        (_rotated(voxel_obj(L_BRACKET)), 2),
    ],
    ids=["L-bracket", "U-channel", "ring-genus-1", "dented-cube", "L-bracket-rotated"],
)
def test_non_convex_meshes_split_exactly(tmp_path, text, count):
    path = _write(tmp_path, text)
    pieces = mesh_pieces(path, Fraction(1), "m")
    assert count is None or len(pieces) == count
    assert len(pieces) > 1
    assert sum(volume6(p) for p in pieces) == _exact_volume6(path)
    for p, q in itertools.combinations(pieces, 2):
        assert not penetrates(Solid("p", p), Solid("q", q))
    mesh = trimesh.load(str(path), force="mesh")
    rng = np.random.default_rng(7)
    lo, hi = mesh.bounds
    points = rng.uniform(lo - 0.2, hi + 0.2, size=(400, 3))
    far = _plane_distance(mesh, points) > 1e-3
    expected = mesh.contains(points[far])
    got = [any(p.contains([Fraction(c) for c in pt]) for p in pieces) for pt in points[far]]
    assert far.sum() > 300 and got == expected.tolist()
    assert 0 < sum(got) < len(got)


def test_convex_meshes_stay_one_piece(tmp_path):
    assert len(mesh_pieces(_write(tmp_path, CUBE_OBJ), Fraction(1), "m")) == 1
    box = _write(tmp_path, voxel_obj(_box(2, 3, 1)), "box.obj")  # coplanar triangles
    (piece,) = mesh_pieces(box, Fraction(1), "m")
    assert volume6(piece) == 36 and len(piece.faces) == 6


def test_a_void_is_left_out_and_nested_outward_shells_refused(tmp_path):
    outer, inner = _scaled(CUBE_OBJ, 3), CUBE_OBJ
    iv = [line for line in inner.splitlines() if line.startswith("v ")]
    ov = [line for line in outer.splitlines() if line.startswith("v ")]
    shift = [f"v {float(x) + 1} {float(y) + 1} {float(z) + 1}" for x, y, z in
             (line.split()[1:] for line in iv)]  # fmt: skip

    def faces(text, offset, flip):
        out = []
        for line in text.splitlines():
            if line.startswith("f "):
                ids = [int(i) + offset for i in line.split()[1:]]
                out.append("f " + " ".join(map(str, ids[::-1] if flip else ids)))
        return out

    base = ov + shift + faces(outer, 0, False)
    hollow = _write(tmp_path, "\n".join(base + faces(inner, len(ov), True)) + "\n")
    pieces = mesh_pieces(hollow, Fraction(1), "m")
    assert sum(volume6(p) for p in pieces) == 6 * 26
    assert not any(p.contains((Fraction(3, 2),) * 3) for p in pieces)
    doubled = _write(tmp_path, "\n".join(base + faces(inner, len(ov), False)) + "\n", "d.obj")
    with pytest.raises(SceneFileError, match="winds 2 times"):
        mesh_pieces(doubled, Fraction(1), "m")


_CUBE_V = [line for line in CUBE_OBJ.splitlines() if line.startswith("v ")]
_CUBE_F = [line for line in CUBE_OBJ.splitlines() if line.startswith("f ")]


def _degenerate():
    # the edge 1-5 ((0,0,0)-(1,0,0)) split at its midpoint 9 by a zero-area triangle
    faces = [f for f in _CUBE_F if f not in ("f 1 5 6",)] + ["f 1 9 6", "f 9 5 6", "f 5 9 1"]
    return "\n".join([*_CUBE_V, "v 0.5 0 0", *faces]) + "\n"


def _two_cubes():
    moved = [f"v {float(x) + 0.5} {float(y) + 0.5} {z}" for x, y, z in
             (line.split()[1:] for line in _CUBE_V)]  # fmt: skip
    faces = [" ".join(["f", *(str(int(i) + 8) for i in f.split()[1:])]) for f in _CUBE_F]
    return "\n".join(_CUBE_V + moved + _CUBE_F + faces) + "\n"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("\n".join(_CUBE_V + _CUBE_F[:-1]) + "\n", "the mesh is not closed"),
        ("\n".join(_CUBE_V + _CUBE_F[:-1] + ["f 4 8 2"]) + "\n", "not consistently oriented"),
        (_two_cubes(), "the mesh intersects itself"),
        (_degenerate(), "is degenerate"),
    ],
    ids=["open", "misoriented", "self-intersecting", "degenerate"],
)
def test_bad_surfaces_refused_with_one_error(tmp_path, text, message):
    with pytest.raises(ApoSymError, match=message) as info:
        mesh_pieces(_write(tmp_path, text), Fraction(1), "parts[0].mesh")
    assert isinstance(info.value, SceneFileError)
    assert str(info.value).startswith("parts[0].mesh: m.obj: ")


def test_the_cell_limit_is_enforced(tmp_path, monkeypatch):
    assert MESH_PIECE_LIMIT >= 64
    monkeypatch.setattr(mesh_decomposition, "MESH_PIECE_LIMIT", 3)
    with pytest.raises(SceneFileError, match="more than MESH_PIECE_LIMIT = 3 convex cells"):
        mesh_pieces(_write(tmp_path, voxel_obj(RING)), Fraction(1), "m")


_O, _X, _Y, _Z = (0, 0, 0), (2, 0, 0), (0, 2, 0), (0, 0, 2)


@pytest.mark.parametrize(
    ("t", "u", "improper"),
    [
        ([_O, _X, _Y], [_O, (1, 1, 0), (-1, 2, 0)], True),  # one plane, corners at O overlap
        ([_O, _X, (1, 1, 0)], [_O, (1, 1, 0), _Y], False),  # a flat fan (their edge shared)
        ([_O, _X, (1, 1, 0)], [_O, (0, 1, 0), (-1, 1, 0)], False),  # a fan, only O shared
        ([_O, _X, _Y], [_O, (1, 1, -1), (1, 1, 1)], True),  # through the other, from O
        ([_O, _X, _Y], [_O, (1, 1, 1), _Z], False),  # only O in common
        ([_O, _X, _Y], [_O, _X, (1, 1, 0)], True),  # an edge shared, folded onto each other
        ([_O, _X, _Y], [_O, _X, (1, -1, 1)], False),  # an edge shared, a dihedral angle
        ([_O, _X, _Y], [(1, 0, -1), (1, 0, 1), (1, 2, 0)], True),  # crossing, nothing shared
        ([_O, _X, _Y], [(1, 1, 0), (3, 3, 0), (1, 3, 1)], True),  # touching at a point
        ([_O, _X, _Y], [(2, 2, -1), (2, 2, 1), (3, 3, 0)], False),  # apart
    ],
)
def test_triangle_pairs_meet_exactly_where_they_should(t, u, improper):
    from apo_sym.apo3d.meshes import _improper

    verts, index = [], {}
    for p in t + u:
        index.setdefault(p, len(verts))
        if len(verts) < len(index):
            verts.append(p)
    assert _improper(verts, tuple(index[p] for p in t), tuple(index[p] for p in u)) is improper
    assert _improper(verts, tuple(index[p] for p in u), tuple(index[p] for p in t)) is improper


def _staircase(rng) -> set[tuple[int, int, int]]:
    """A random 4 x 4 staircase of unit cubes, heights falling along x and y (a plane
    partition: its surface is always a closed 2-manifold, unlike random cubes)."""
    h = [[0] * 4 for _ in range(4)]
    for i, j in itertools.product(range(4), range(4)):
        up = min([3] + [h[i - 1][j]] * (i > 0) + [h[i][j - 1]] * (j > 0))
        h[i][j] = int(rng.integers(max(up - 1, 1 if i == j == 0 else 0), up + 1))
    return {(i, j, k) for i in range(4) for j in range(4) for k in range(h[i][j])}


@pytest.mark.parametrize("seed", range(4))
def test_random_staircases_against_their_cubes(tmp_path, seed):
    """A rational point off the grid planes is inside exactly when its cube is one of
    the staircase's (an exact oracle, independent of the code under test)."""
    rng = np.random.default_rng(seed)
    cells = _staircase(rng)
    pieces = mesh_pieces(_write(tmp_path, voxel_obj(cells)), Fraction(1), "m")
    assert sum(volume6(p) for p in pieces) == 6 * len(cells)
    for p, q in itertools.combinations(pieces, 2):
        assert not penetrates(Solid("p", p), Solid("q", q))
    for _ in range(150):
        pt = [Fraction(7 * int(rng.integers(-1, 5)) + int(rng.integers(1, 7)), 7) for _ in range(3)]
        cube = tuple(int(c // 1) for c in pt)
        assert any(p.contains(pt) for p in pieces) == (cube in cells)
