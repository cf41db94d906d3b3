"""Damaged mesh files: each refused with one line naming what is wrong (issue 23)."""

from __future__ import annotations

import itertools
import math
import random
import struct
from fractions import Fraction
from pathlib import Path

import pytest

from apo_sym.apo3d import CUBE_OBJ, check_obj, check_stl, mesh_pieces, stl_is_binary
from apo_sym.apo3d.meshes import _improper, _self_intersection, _sub
from apo_sym.errors import SceneFileError
from apo_sym.linalg import cross3
from apo_sym.solids import ConvexPolyhedron

trimesh = pytest.importorskip("trimesh")


def _load(tmp_path, data, name="m.obj"):
    path = tmp_path / name
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return mesh_pieces(path, Fraction(1), "mesh")


def _refused(tmp_path, data, name="m.obj"):
    with pytest.raises(SceneFileError) as info:
        _load(tmp_path, data, name)
    return str(info.value)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("v 0 0 0", "v nan 0 0", "line 1: vertex 1: coordinate 'nan' is not finite"),
        ("v 0 0 0", "v -inf 0 0", "vertex 1: coordinate '-inf' is not finite"),
        ("v 0 0 0", "v 1" + "0" * 5000 + " 0 0", "(5001 characters)' is not finite"),
        ("v 0 0 0", "v 1e-400 0 0", "too small for a float"),
        ("v 0 0 0", "v 0 0", "vertex 1: 2 coordinates (a vertex needs x y z)"),
        ("v 0 0 0", "v 1/3 0 0", "'1/3' is not a decimal number (write e.g. 0.333)"),
        ("v 0 0 0", "v 0 0 0 2", "the weight w = 2"),
        ("f 1 2 4", "f 0 2 4", "line 9: face 1 has vertex index 0"),
        ("f 1 2 4", "f 1 2 99", "face 1 refers to vertex 99, but only 8 vertices come before it"),
        ("f 1 2 4", "f -9 2 4", "refers to vertex -9 (counted back), but only 8 come before it"),
        ("f 1 2 4", "f 1 2", "face 1 has 2 vertices"),
        ("f 1 2 4", "f 1 2 x", "vertex index 'x' is not an integer"),
    ],
)
def test_damaged_obj_names_the_line_at_fault(tmp_path, old, new, message):
    text = CUBE_OBJ.replace(old, new, 1)
    assert message in _refused(tmp_path, text)
    assert check_obj(text.encode()) is not None


def test_obj_relative_indices_are_read():
    # -8 counted back from the eighth vertex is the first: the same cube
    assert check_obj(CUBE_OBJ.replace("f 1 2 4", "f -8 2 4", 1).encode()) is None


def test_non_utf8_obj(tmp_path):
    assert "not a text OBJ file" in _refused(tmp_path, b"v 0 0 0\n\xff\xfe")


def _stl(mesh):
    return mesh.export(file_type="stl")


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda d: d[:80] + struct.pack("<I", 99) + d[84:], "announcing 99 triangles needs 5034"),
        (lambda d: d[:300], "the file has 300: truncated or damaged"),
        (lambda d: d[:50], "needs at least 84 bytes, the file has 50"),
        (lambda d: d[:80] + struct.pack("<I", 0), "announces 0 triangles"),
        (
            lambda d: d[:96] + struct.pack("<f", float("nan")) + d[100:],
            "triangle 0 has a coordinate",
        ),
    ],
)
def test_damaged_binary_stl_says_so(tmp_path, damage, message):
    data = damage(_stl(trimesh.creation.box()))
    assert message in _refused(tmp_path, data, "m.stl")


def test_binary_stl_whose_header_says_solid_is_read_as_binary(tmp_path):
    data = b"solid by some CAD" + _stl(trimesh.creation.box())[17:]
    assert stl_is_binary(data) and check_stl(data) is None
    assert len(_load(tmp_path, data, "m.stl")) == 1


def test_ascii_stl_is_left_to_trimesh():
    assert not stl_is_binary(trimesh.creation.box().export(file_type="stl_ascii").encode())


@pytest.mark.parametrize("scale", ["1e-300", "1e-30", "1e300"])
def test_tiny_and_huge_cubes_load_exactly(tmp_path, scale):
    # vertices are merged exactly, not within trimesh's absolute tolerance
    lines = [
        " ".join([w[0], *(f"{w_}e{scale[2:]}" if w_ == "1" else w_ for w_ in w[1:])])
        if w[0] == "v"
        else " ".join(w)
        for w in (line.split() for line in CUBE_OBJ.splitlines())
    ]
    (piece,) = _load(tmp_path, "\n".join(lines) + "\n")
    s = Fraction(scale)
    assert piece == ConvexPolyhedron([(x, y, z) for x in (0, s) for y in (0, s) for z in (0, s)])


def test_signed_zero_vertices_are_one_vertex(tmp_path):
    text = CUBE_OBJ.replace("v 0 0 0", "v -0.0 0 -0.0", 1)
    assert len(_load(tmp_path, text)[0].vertices) == 8


@pytest.mark.parametrize("where", ["dir", "/dev/zero"])
def test_not_a_regular_file(tmp_path, where):
    path = tmp_path / "d.obj" if where == "dir" else Path(where)
    if where == "dir":
        path.mkdir()
    with pytest.raises(SceneFileError, match="is not a regular file"):
        mesh_pieces(path, Fraction(1), "mesh")


def _soup(rng, n_vertices, n_triangles):
    verts = [tuple(rng.randint(-3, 3) for _ in range(3)) for _ in range(n_vertices)]
    tris = []
    while len(tris) < n_triangles:
        t = tuple(rng.sample(range(n_vertices), 3))
        a, b, c = (verts[i] for i in t)
        if cross3(_sub(b, a), _sub(c, a)) != (0, 0, 0):
            tris.append(t)
    return verts, tris


def test_self_intersection_sweeps_miss_no_pair_of_the_all_pairs_check():
    # random triangle soups on few small-integer vertices: many shared vertices and
    # edges, coplanar and touching pairs; the sweeps must agree with every pair tried
    rng = random.Random(23)
    found = 0
    for _ in range(400):
        verts, tris = _soup(rng, rng.randint(4, 8), rng.randint(2, 6))
        brute = any(_improper(verts, t, u) for t, u in itertools.combinations(tris, 2))
        fast = _self_intersection(verts, tris)
        assert (fast is not None) == brute, (verts, tris)
        found += brute
        if fast is not None:
            assert _improper(verts, tris[fast[0]], tris[fast[1]])
    assert 50 < found < 390  # both answers were exercised


def test_a_fan_with_a_triangle_over_it_is_found():
    # a fan of 40 triangles about the origin in z = 0, then a small triangle inside one
    # of them that shares only the centre with all of them (the corner sweep's case)
    def at(radius, k):
        a = k * math.tau / 40
        return (round(radius * math.cos(a)), round(radius * math.sin(a)), 0)

    verts = [(0, 0, 0), *(at(1000, k) for k in range(40))]
    tris = [(0, 1 + k, 1 + (k + 1) % 40) for k in range(40)]
    assert _self_intersection(verts, tris) is None
    verts += [at(500, 5.3), at(500, 5.7)]
    tris.append((0, 41, 42))
    assert _self_intersection(verts, tris) == (5, 40)


@pytest.mark.parametrize("fixed", ["dir", "/dev/zero"])
def test_modes_on_a_fixed_mesh_that_is_no_regular_file(tmp_path, capsys, fixed):
    from apo_sym.cli import main

    (tmp_path / "cube.obj").write_text(CUBE_OBJ)
    on = tmp_path / "d.obj" if fixed == "dir" else Path(fixed)
    if fixed == "dir":
        on.mkdir()
    assert main(["modes", str(tmp_path / "cube.obj"), "--on", str(on)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [f"apo-sym modes: error: fixed: {str(on)!r} is not a regular file"]
