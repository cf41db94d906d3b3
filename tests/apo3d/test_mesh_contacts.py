"""Contacts from mesh files (apo3d.mesh_contacts), and the two exact detectors agreeing."""

from __future__ import annotations

import operator
import random
from fractions import Fraction

import pytest
import trimesh

from apo_sym.apo3d import CUBE_OBJ, mesh_contacts, mesh_text_obj
from apo_sym.errors import InputFileError, SceneFileError
from apo_sym.linalg import cross3
from apo_sym.modes import contact_modes, polyhedron_contacts
from apo_sym.solids import ConvexPolyhedron, detect_contacts, penetrates

from ..support.modes import box_obj, cube_floor


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def pairs(detected):
    return sorted((tuple(map(Fraction, d.contact.point)), d.contact.normal) for d in detected)


def test_cube_on_slab_matches_the_hand_built_contacts(tmp_path):
    cube = write(tmp_path, "cube.obj", CUBE_OBJ)
    slab = write(tmp_path, "slab.obj", box_obj((-2, -2, -1), (3, 3, 0)))
    found = mesh_contacts(cube, slab)
    assert pairs(found) == sorted((tuple(map(Fraction, p)), n) for p, n in cube_floor())
    assert {d.kind for d in found} == {"face-face"}
    assert {d.fixed_touching.solid for d in found} == {"slab.obj"}
    got = sorted((d.contact.point, d.contact.normal) for d in found)
    for kw in ({}, {"friction": True}, {"planes": 4}):
        ours, hand = contact_modes(got, **kw), contact_modes(sorted(cube_floor()), **kw)
        assert len(ours) == len(hand) and ours.strings() == hand.strings()


def test_binary_stl_written_by_trimesh(tmp_path):
    # a cube of side 1/2 in a corner of a slab and a wall: binary STL keeps float32 halves
    cube = trimesh.creation.box(extents=(0.5, 0.5, 0.5))
    cube.apply_translation((0.25, 0.25, 0.25))
    slab = trimesh.creation.box(extents=(4, 4, 1))
    slab.apply_translation((0, 0, -0.5))
    wall = trimesh.creation.box(extents=(1, 4, 2))
    wall.apply_translation((-0.5, 0, 1))
    paths = []
    for name, mesh in (("cube.stl", cube), ("slab.stl", slab), ("wall.stl", wall)):
        paths.append(tmp_path / name)
        mesh.export(str(paths[-1]))
    found = mesh_contacts(paths[0], paths[1:])
    half = Fraction(1, 2)
    floor = [((x, y, 0), (0, 0, 1)) for x in (0, half) for y in (0, half)]
    wall_x = [((0, y, z), (1, 0, 0)) for y in (0, half) for z in (0, half)]
    assert pairs(found) == sorted((tuple(map(Fraction, p)), n) for p, n in floor + wall_x)
    got = [(d.contact.point, d.contact.normal) for d in found]
    assert len(contact_modes(got)) == len(contact_modes(floor + wall_x)) == 46


@pytest.mark.parametrize(
    ("fixed", "message"),
    [
        (box_obj((5, 5, 5), (6, 6, 6)), "does not touch"),
        (box_obj((-2, -2, -1), (3, 3, 0.5)), "overlap"),
    ],
)
def test_apart_or_overlapping_is_one_error(tmp_path, fixed, message):
    cube = write(tmp_path, "cube.obj", CUBE_OBJ)
    with pytest.raises(InputFileError, match=message):
        mesh_contacts(cube, write(tmp_path, "fixed.obj", fixed))


def test_open_meshes_are_refused_and_non_convex_ones_taken(tmp_path):
    slab = write(tmp_path, "slab.obj", box_obj((-2, -2, -1), (3, 3, 0)))
    open_cube = write(tmp_path, "open.obj", CUBE_OBJ.rsplit("f", 1)[0])
    with pytest.raises(SceneFileError, match="not closed"):
        mesh_contacts(open_cube, slab)
    # the cube with its top pushed in to a point below: closed, outward, not convex
    top = "f 2 6 9\nf 6 8 9\nf 8 4 9\nf 4 2 9\n"
    dented = CUBE_OBJ.rsplit("f 2 6 8", 1)[0] + "v 0.5 0.5 0.5\n" + top
    found = mesh_contacts(write(tmp_path, "dented.obj", dented), slab)
    assert pairs(found) == [((x, y, 0), (0, 0, 1)) for x in (0, 1) for y in (0, 1)]


def _l_bracket_obj() -> str:
    """An L-bracket: its profile in the xz-plane (foot 3 x 1/4, upright 1/4 x 2), 1 deep."""
    q = 0.25  # written as a decimal
    profile = [(0, 0), (3, 0), (3, q), (q, q), (q, 2), (0, 2)]
    verts = [(x, y, z) for x, z in profile for y in (0, 1)]  # vertex 2 i at y = 0
    faces = [(6, 8, 10), (6, 10, 0), (6, 0, 2), (6, 2, 4)]  # a fan from the inner corner
    faces += [(b + 1, a + 1, c + 1) for a, b, c in faces]
    for i in range(6):
        j = (i + 1) % 6
        faces += [(2 * i, 2 * i + 1, 2 * j + 1), (2 * i, 2 * j + 1, 2 * j)]
    exact = [tuple(map(Fraction, v)) for v in verts]
    six_v = sum(sum(map(operator.mul, exact[a], cross3(exact[b], exact[c]))) for a, b, c in faces)
    if six_v < 0:
        faces = [f[::-1] for f in faces]
    return mesh_text_obj(verts, faces)


def test_a_non_convex_l_bracket_on_a_slab_against_a_wall(tmp_path):
    slab = write(tmp_path, "slab.obj", box_obj((-2, -2, -1), (5, 5, 0)))
    wall = write(tmp_path, "wall.obj", box_obj((-1, -2, 0), (0, 5, 3)))
    found = mesh_contacts(write(tmp_path, "bracket.obj", _l_bracket_obj()), [slab, wall])
    # split at the inner corner's plane z = 1/4: a foot and an upright, each on the wall
    floor = [((x, y, 0), (0, 0, 1)) for x in (0, 3) for y in (0, 1)]
    side = [((0, y, z), (1, 0, 0)) for y in (0, 1) for z in (0, Fraction(1, 4), 2)]
    assert pairs(found) == sorted(floor + side)


# --- the two exact detectors, independent implementations, agree ------------------------


def _random_polyhedron(rng: random.Random) -> ConvexPolyhedron:
    while True:
        pts = [tuple(rng.randint(-4, 4) for _ in range(3)) for _ in range(9)]
        try:
            return ConvexPolyhedron(pts)
        except Exception:  # points on a plane: draw again
            continue


def _touching_bodies(rng: random.Random, env: ConvexPolyhedron):
    """Bodies touching *env* on each face: a vertex at the face's centroid, and prisms
    standing on a shrunken, an enlarged or a shifted copy of the face (face–face, edge
    crossings)."""
    for face in env.faces:
        m = face.normal
        ring = [env.vertices[i] for i in face.vertices]
        c = tuple(sum(v[a] for v in ring) / len(ring) for a in range(3))
        body = _random_polyhedron(rng)
        low = min(sum(mi * qi for mi, qi in zip(m, q, strict=True)) for q in body.vertices)
        lowest = [q for q in body.vertices if sum(map(lambda a, b: a * b, m, q)) == low]
        if len(lowest) == 1:  # a vertex of the body on the face's centroid
            shift = tuple(c[a] - lowest[0][a] for a in range(3))
            yield [tuple(q[a] + shift[a] for a in range(3)) for q in body.vertices]
        for base in (
            [tuple(c[a] + (v[a] - c[a]) / 2 for a in range(3)) for v in ring],
            [tuple(c[a] + (v[a] - c[a]) * 2 for a in range(3)) for v in ring],
            [tuple(v[a] + (c[a] - ring[0][a]) / 2 for a in range(3)) for v in ring],
        ):
            yield base + [tuple(b[a] + m[a] for a in range(3)) for b in base]


def _crossing_bodies(env: ConvexPolyhedron):
    """Tetrahedra whose lowest edge crosses an edge of *env* at its midpoint, in the
    plane through that edge midway between its two faces' planes (edge–edge contacts)."""
    for i, j in env.edges:
        a, b = env.vertices[i], env.vertices[j]
        m1, m2 = (f.normal for f in env.faces if {i, j} <= set(f.vertices))
        n = tuple(x + y for x, y in zip(m1, m2, strict=True))
        e = tuple(y - x for x, y in zip(a, b, strict=True))
        d = cross3(n, e)
        mid = tuple((x + y) / 2 for x, y in zip(a, b, strict=True))
        yield [tuple(mid[k] + s * d[k] for k in range(3)) for s in (1, -1)] + [
            tuple(mid[k] + s * e[k] + n[k] for k in range(3)) for s in (1, -1)
        ]


def test_detect_contacts_agrees_with_polyhedron_contacts():
    rng = random.Random(26)
    checked = 0
    seen = set()
    for _ in range(2):
        env = _random_polyhedron(rng)
        for points in [*_touching_bodies(rng, env), *_crossing_bodies(env)]:
            body = ConvexPolyhedron(points)
            assert not penetrates(body, env)
            found = detect_contacts(body, env)
            expected = sorted(
                (p, tuple(map(Fraction, n))) for p, n in polyhedron_contacts(env.vertices, points)
            )
            assert pairs(found) == expected
            seen |= {(d.kind, d.moving.kind, d.fixed.kind) for d in found}
            checked += 1
    # vertex on face, edge across edge, polygon corners at either body's vertices and at
    # edge crossings
    assert checked >= 30 and len(seen) >= 5, (checked, seen)
