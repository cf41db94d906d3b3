"""Contact modes: exact enumeration checked against brute force, properties and anchors."""

from __future__ import annotations

import json
from fractions import Fraction
from itertools import product

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import apo_sym
from apo_sym.cli.main import main
from apo_sym.errors import InputFileError, InvalidInputError
from apo_sym.linalg import int_rank, integer_row
from apo_sym.modes import (
    SNAP_TOLERANCE,
    contact_modes,
    enumerate_modes,
    from_contact_modes,
    from_matlab,
    from_modus,
    load_npz,
    mode_signs,
    modes_from_npz,
    simplest_rational,
    spatial_rows,
    to_contact_modes,
    to_matlab,
    to_modus,
)
from apo_sym.modes.reference import brute_force_modes, cell_witness

from .geometry import move_contact, rational_rotation

BOX = [((0, 0), (0, 1)), ((1, 0), (0, 1))]


def keys(ms):
    return {m.key for m in ms}


def ge_rows(ms):
    sign = -1 if ms.feasible == "le" else 1
    return [tuple(sign * v for v in r) for r in ms.rows]


def exact_check(ms):
    """Every witness realises its mode, checked here with Fractions."""
    rows = ge_rows(ms)
    for m in ms:
        x = [Fraction(v) for v in m.witness]
        assert mode_signs(rows, ms.tangent_rows, ms.k, x) == m.key
        zero = [r for r, c in zip(rows, m.contacts, strict=True) if c == "0"]
        for i, t in enumerate(m.tangents):
            zero += [ms.tangent_rows[i * ms.k + j] for j, s in enumerate(t) if s == 0]
        d = len(m.witness)
        assert m.dim == d - int_rank([integer_row(z) for z in zero])


# --- the textbook and the anchors' scenes ---------------------------------------------


def test_box_on_two_vertices_has_the_ten_textbook_modes():
    ms = contact_modes(BOX, friction=True)
    assert sorted(ms.letters()) == "ff fs ll ls rr rs sf sl sr ss".split()
    exact_check(ms)


def test_box_cs_modes_name_the_states_of_their_kept_contacts():
    ms = contact_modes(BOX)
    assert [(m.contacts, m.state, m.dim) for m in ms] == [
        ("00", "A1", 1),
        ("0-", "A", 2),
        ("-0", "A", 2),
        ("--", "S", 3),
    ]
    assert ms.find("00").witness == (1, 0, 0)  # the mode of sliding along the table


def test_top_level_name():
    assert apo_sym.contact_modes is contact_modes


def test_zero_and_separating_options():
    ms = contact_modes(BOX, friction=True, include_zero=False, include_separating=False)
    assert sorted(ms.letters()) == "fs ll ls rr rs sf sl sr".split()
    # a box in a corner can lift off the floor and the wall at once; a box in a slot cannot
    corner = [((0, 0), (0, 1)), ((0, 0), (1, 0)), ((0, 1), (1, 0)), ((1, 0), (0, 1))]
    assert "----" in {m.contacts for m in contact_modes(corner)}
    wedge = [((0, 0), (0, 1)), ((0, 1), (0, -1))]  # a slot: both walls
    assert "--" not in {m.contacts for m in contact_modes(wedge)}


def cube_floor():
    return [((x, y, 0), (0, 0, 1)) for x in (0, 1) for y in (0, 1)]


def cube_wall_x():
    return [((0, y, z), (1, 0, 0)) for y in (0, 1) for z in (0, 1)]


def cube_wall_y():
    return [((x, 0, z), (0, 1, 0)) for x in (0, 1) for z in (0, 1)]


@pytest.mark.parametrize(("planes", "count"), [(None, 10), (1, 46), (2, 196), (4, 708)])
def test_cube_on_a_table(planes, count):
    ms = contact_modes(cube_floor(), planes=planes)
    assert len(ms) == count
    exact_check(ms)


def test_cube_in_a_corner_and_table_with_wall_are_exact():
    for contacts in (cube_floor() + cube_wall_x(), cube_floor() + cube_wall_x() + cube_wall_y()):
        for planes in (None, 2):
            exact_check(contact_modes(contacts, planes=planes))


def stacked_rows(planes):
    rows, tangents = [], []
    for p, n in cube_floor():
        r, ts = spatial_rows(p, n, planes)
        rows.append([*r, *[0] * 6])
        tangents += [[*t, *[0] * 6] for t in ts]
    for (x, y, _), n in cube_floor():
        r, ts = spatial_rows((x, y, 1), n, planes)  # lower cube's top face, normal into upper
        rows.append([*(-v for v in r), *r])
        tangents += [[*(-v for v in t), *t] for t in ts]
    return rows, tangents


def test_two_stacked_cubes_are_the_product_of_one_cube_on_a_table():
    rows, tangents = stacked_rows(1)
    ms = enumerate_modes(rows, tangents, feasible="ge")
    single = contact_modes(cube_floor(), planes=1)
    assert len(ms) == len(single) ** 2 == 46**2
    assert keys(ms) == {
        (a.contacts + b.contacts, a.tangents + b.tangents) for a in single for b in single
    }
    exact_check(ms)


# --- against the brute force ----------------------------------------------------------


small_rows = st.integers(1, 4).flatmap(
    lambda d: st.tuples(
        st.just(d),
        st.lists(st.lists(st.integers(-2, 2), min_size=d, max_size=d), min_size=1, max_size=3),
        st.integers(0, 2),
    )
)


@given(small_rows, st.data())
def test_agrees_with_brute_force_on_small_cases(case, data):
    d, rows, k = case
    tangents = data.draw(
        st.lists(
            st.lists(st.integers(-2, 2), min_size=d, max_size=d),
            min_size=len(rows) * k,
            max_size=len(rows) * k,
        )
    )
    ms = enumerate_modes(rows, tangents if k else None, feasible="ge")
    reference = brute_force_modes(rows, tangents, k)
    assert keys(ms) == set(reference)
    assert len(ms) == len(keys(ms))  # no duplicates
    exact_check(ms)


@pytest.mark.parametrize("seed", range(4))
def test_agrees_with_brute_force_on_planar_friction(seed):
    rng = np.random.default_rng(seed)
    contacts = []
    for _ in range(3):
        p = tuple(Fraction(int(v), 2) for v in rng.integers(-3, 4, size=2))
        n = tuple(int(v) for v in rng.integers(-1, 2, size=2))
        if n == (0, 0):
            n = (0, 1)
        contacts.append((p, n))
    ms = contact_modes(contacts, friction=True)
    assert keys(ms) == set(brute_force_modes(ms.rows, ms.tangent_rows, 1))


def test_le_convention_is_the_negated_ge():
    rows = [[0, 1, 0], [0, 1, 1], [1, 0, 2]]
    tangents = [[1, 0, 0], [1, 0, 0], [0, 1, -1]]
    le = enumerate_modes([[-v for v in r] for r in rows], tangents, feasible="le")
    ge = enumerate_modes(rows, tangents, feasible="ge")
    assert keys(le) == keys(ge)


# --- properties -----------------------------------------------------------------------


def all_separating_feasible(rows):
    return cell_witness([], [tuple(Fraction(v) for v in r) for r in rows], len(rows[0])) is not None


@given(small_rows)
def test_zero_and_all_separating_present_exactly_when_feasible(case):
    _d, rows, _ = case
    ms = enumerate_modes(rows, feasible="ge")
    cs = {m.contacts for m in ms}
    assert "0" * len(rows) in cs
    assert ("-" * len(rows) in cs) == all_separating_feasible(rows)
    without = enumerate_modes(rows, feasible="ge", include_zero=False, include_separating=False)
    assert {m.contacts for m in without} == cs - {"0" * len(rows), "-" * len(rows)}


@given(small_rows, small_rows)
def test_two_decoupled_bodies_give_the_product(a, b):
    (d1, r1, _k1), (d2, r2, _) = a, b
    rows = [[*r, *[0] * d2] for r in r1] + [[*[0] * d1, *r] for r in r2]
    ms = enumerate_modes(rows, feasible="ge")
    m1, m2 = enumerate_modes(r1, feasible="ge"), enumerate_modes(r2, feasible="ge")
    assert keys(ms) == {(x.contacts + y.contacts, x.tangents + y.tangents) for x in m1 for y in m2}
    dims = {m.key: m.dim for m in ms}
    for x in m1:
        for y in m2:
            assert dims[(x.contacts + y.contacts, x.tangents + y.tangents)] == x.dim + y.dim


planar_contacts = st.lists(
    st.tuples(
        st.tuples(st.integers(-3, 3), st.integers(-3, 3)),
        st.sampled_from([(0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -2), (2, 1)]),
    ),
    min_size=1,
    max_size=4,
)


@given(
    planar_contacts,
    st.fractions(-3, 3, max_denominator=4),
    st.tuples(st.integers(-5, 5), st.integers(-5, 5)),
    st.lists(st.integers(1, 4), min_size=4, max_size=4),
)
def test_invariant_under_rigid_motions_and_row_scaling(contacts, t, shift, scales):
    base = contact_modes(contacts, friction=True)
    moved = [move_contact(c, rational_rotation(t), shift) for c in contacts]
    assert keys(contact_modes(moved, friction=True)) == keys(base)
    rows = [[s * v for v in r] for r, s in zip(base.rows, scales, strict=False)]
    tangents = [[s * v for v in r] for r, s in zip(base.tangent_rows, scales[::-1], strict=False)]
    assert keys(enumerate_modes(rows, tangents, feasible="ge")) == keys(base)


@given(planar_contacts, st.booleans())
def test_planar_modes_equal_the_modes_of_the_planar_embedding(contacts, friction):
    planar = contact_modes(contacts, friction=friction)
    spatial = contact_modes(
        [((px, py, 0), (nx, ny, 0)) for (px, py), (nx, ny) in contacts],
        friction=friction,
        planes=1 if friction else None,
    )
    assert keys(planar) == keys(spatial)
    dims = {m.key: m.dim for m in planar}
    assert all(m.dim == dims[m.key] + 3 for m in spatial)  # vz, ωx, ωy are free


# --- floats ---------------------------------------------------------------------------


def test_floats_are_snapped_to_the_geometry_meant():
    N = [[0, -1, 0], [0, -1, -0.9999999999999889], [2.2e-14, -1, -0.5000000000000001]]
    ms = enumerate_modes(N)
    exact = enumerate_modes([[0, -1, 0], [0, -1, -1], [0, -1, Fraction(-1, 2)]])
    assert keys(ms) == keys(exact)
    assert {(e.row, e.col) for e in ms.snapped} == {(1, 2), (2, 0), (2, 2)}
    assert "simplest rational" in ms.rule and exact.rule == "exact input"
    binary = enumerate_modes(N, snap=None)
    assert binary.rule == "exact binary value of each float" and not binary.snapped
    assert keys(binary) != keys(exact)  # the floats' own, non-degenerate geometry


def test_simplest_rational():
    assert simplest_rational(Fraction(1, 3) - Fraction(1, 10**9), Fraction(1, 3)) == Fraction(1, 3)
    assert simplest_rational(Fraction(7, 2), Fraction(7, 2)) == Fraction(7, 2)
    assert SNAP_TOLERANCE == 1e-9


# --- formats and files ----------------------------------------------------------------


def test_formats_round_trip():
    ms = contact_modes(BOX, friction=True)
    assert from_modus(to_modus(ms), 2, 1) == [m.key for m in ms]
    assert from_contact_modes(to_contact_modes(ms), 2, 1) == [m.key for m in ms]
    assert from_matlab(to_matlab(ms)) == [m.key for m in ms]
    cs = contact_modes(BOX)
    assert from_contact_modes(to_contact_modes(cs), 2) == [m.key for m in cs]
    assert from_modus(to_modus(cs), 2) == [m.key for m in cs]
    spatial = contact_modes(cube_floor(), planes=2)
    assert from_contact_modes(to_contact_modes(spatial), 4, 2) == [m.key for m in spatial]
    with pytest.raises(InvalidInputError):
        to_matlab(spatial)
    with pytest.raises(InvalidInputError):
        from_modus(["0+"], 2, 1)


def test_npz_input(tmp_path):
    path = tmp_path / "box.npz"
    np.savez(path, A=np.array([[0, -1.0, 0], [0, -1, -1]]), b=np.zeros((2, 1)), T=np.eye(3)[[0, 0]])
    ms = modes_from_npz(path)
    assert sorted(ms.letters()) == "ff fs ll ls rr rs sf sl sr ss".split()
    A, _b, T = load_npz(path)
    assert A.shape == (2, 3) and T.shape == (2, 3)
    bad = tmp_path / "bad.npz"
    np.savez(bad, A=np.ones((2, 3)), b=np.ones(2))
    with pytest.raises(InputFileError, match="b must be zeros"):
        load_npz(bad)


def test_graph_is_the_face_lattice():
    ms = contact_modes(BOX)
    g = ms.graph
    name = {i: ms[i].contacts for i in g.nodes}
    assert {(name[a], name[b]) for a, b in g.edges} == {
        ("00", "0-"),
        ("00", "-0"),
        ("0-", "--"),
        ("-0", "--"),
    }
    friction = contact_modes(BOX, friction=True)
    letters = friction.letters()
    edges = {(letters[a], letters[b]) for a, b in friction.graph.edges}
    assert ("ff", "rr") in edges and ("fs", "rs") in edges and ("rr", "ss") not in edges
    assert friction.adjacency().number_of_edges() == friction.graph.number_of_edges()


# --- errors ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("N", "T", "match"),
    [
        ([], None, "at least one"),
        ([[1, 0], [1]], None, "one length"),
        ([[1, float("nan")]], None, "finite"),
        ([[1, 0]], [[1, 0, 0]], "2 entries"),
        ([[1, 0], [0, 1]], [[1, 0]], "multiple"),
        ([["a", 0]], None, "number"),
    ],
)
def test_bad_matrices(N, T, match):
    with pytest.raises(InvalidInputError, match=match):
        enumerate_modes(N, T)


def test_bad_contacts():
    with pytest.raises(InvalidInputError, match="planes"):
        contact_modes(cube_floor(), planes=3)
    with pytest.raises(InvalidInputError, match="spatial"):
        contact_modes(BOX, planes=2)
    with pytest.raises(InvalidInputError, match="mix"):
        contact_modes([*BOX, ((0, 0, 0), (0, 0, 1))])
    with pytest.raises(InvalidInputError, match="non-zero"):
        contact_modes([((0, 0, 0), (0, 0, 0))])
    with pytest.raises(InvalidInputError, match="feasible"):
        enumerate_modes([[1, 0]], feasible="lt")


# --- command line ---------------------------------------------------------------------


def test_cli_planar_and_spatial(tmp_path, capsys):
    planar = tmp_path / "box.json"
    planar.write_text(
        json.dumps([{"label": "box", "contacts": [[[0, 0], [0, 1]], [[1, 0], [0, 1]]]}])
    )
    assert main(["modes", str(planar), "--friction", "--format", "matlab"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("# box: 10 modes")
    assert sorted(tuple(map(int, line.split())) for line in out[1:]) == sorted(
        tuple(r) for r in to_matlab(contact_modes(BOX, friction=True))
    )
    spatial = tmp_path / "cube.json"
    spatial.write_text(
        json.dumps(
            {"configurations": [{"contacts": [[list(p), list(n)] for p, n in cube_floor()]}]}
        )
    )
    assert main(["modes", str(spatial), "--planes", "2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["configurations"][0]["modes"]) == 196
    csv = tmp_path / "box.csv"
    csv.write_text("config,px,py,nx,ny\nb,0,0,0,1\nb,1,0,0,1\n")
    assert main(["modes", str(csv), "--format", "modus"]) == 0
    assert capsys.readouterr().out.splitlines()[1:] == ["00", "0-", "-0", "--"]


def test_cli_npz_and_errors(tmp_path, capsys):
    path = tmp_path / "m.npz"
    np.savez(path, A=np.array([[0, -1, 0], [0, -1, -0.9999999999999889]]), b=np.zeros(2))
    assert main(["modes", str(path), "--format", "contact_modes"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1:] == ["c c", "c s", "s c", "s s"]
    assert main(["modes", str(tmp_path / "missing.npz")]) == 2
    assert "error" in capsys.readouterr().err
    bad = tmp_path / "cube.json"
    bad.write_text(json.dumps([[[[0, 0, 0], [0, 0, 1]]]]))
    assert main(["modes", str(bad), "--planes", "3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "planes" in err


def test_brute_force_reference_is_exhaustive_on_a_known_case():
    # independent hand count: box on two vertices, 10 frictional modes
    ref = brute_force_modes([(0, 1, 0), (0, 1, 1)], [(1, 0, 0), (1, 0, 0)], 1)
    assert len(ref) == 10
    assert all(len(w) == 3 for w in ref.values())
    assert sum(1 for _ in product("0-", repeat=2)) == 4


# --- pictures -------------------------------------------------------------------------


def test_mode_figures_are_current(tmp_path):
    """The committed mode pictures are regenerated byte for byte."""
    import matplotlib

    matplotlib.use("Agg")
    from pathlib import Path

    from apo_sym.viz.modes import MODE_SCENES, mode_figure, write_mode_figures

    root = Path(__file__).resolve().parents[1] / "figures"
    written = write_mode_figures(tmp_path)
    assert len(written) == 8
    for path in written:
        assert path.read_bytes() == (root / path.name).read_bytes(), path.name
    fig, ms = mode_figure(MODE_SCENES[0], friction=True)
    assert sorted(ms.letters()) == "ff fs ll ls rr rs sf sl sr ss".split()
    assert len([ax for ax in fig.axes if ax.get_title()]) == 10


def test_graph_of_decoupled_bodies_is_the_product_lattice():
    from apo_sym.modes.enumeration import _hasse_edges

    box = contact_modes(BOX, friction=True)
    rows = [[*r, 0, 0, 0] for r in box.rows] + [[0, 0, 0, *r] for r in box.rows]
    tangents = [[*t, 0, 0, 0] for t in box.tangent_rows] + [[0, 0, 0, *t] for t in box.tangent_rows]
    ms = enumerate_modes(rows, tangents, feasible="ge")
    assert len(ms) == 100 and len(ms._factors.components) == 2
    assert set(ms.graph.edges) == set(_hasse_edges(ms.modes, 1))
    partial = enumerate_modes(rows, tangents, feasible="ge", include_zero=False)
    assert set(partial.graph.edges) == set(_hasse_edges(partial.modes, 1))


@pytest.mark.parametrize(
    ("contacts", "planes"), [("table", 2), ("table+wall", 1), ("corner", None)]
)
def test_cube_scenes_agree_with_the_lp_refinement(contacts, planes):
    """The whole mode set of the standard scenes, against an independent LP method."""
    from apo_sym.modes.reference import lp_refinement_modes

    scene = {
        "table": cube_floor(),
        "table+wall": cube_floor() + cube_wall_x(),
        "corner": cube_floor() + cube_wall_x() + cube_wall_y(),
    }[contacts]
    ms = contact_modes(scene, planes=planes)
    assert keys(ms) == set(lp_refinement_modes(ms.rows, ms.tangent_rows, ms.k))


@pytest.mark.parametrize(("seed", "planes"), [(0, 1), (1, 2), (2, 4), (3, 2)])
def test_random_spatial_contacts_agree_with_the_lp_refinement(seed, planes):
    from apo_sym.modes.reference import lp_refinement_modes

    rng = np.random.default_rng(seed)
    normals = [(0, 0, 1), (1, 0, 0), (0, 1, 0), (0, 0, -1), (3, 0, 4), (0, -4, 3)]
    contacts = [
        (tuple(int(v) for v in rng.integers(-2, 3, size=3)), normals[int(rng.integers(6))])
        for _ in range(3)
    ]
    ms = contact_modes(contacts, planes=planes)
    assert keys(ms) == set(lp_refinement_modes(ms.rows, ms.tangent_rows, ms.k))
    exact_check(ms)


def test_coupled_bodies_agree_with_the_lp_refinement():
    """Two planar boxes side by side on a table, touching each other: coupled, 6-D twists."""
    from apo_sym.modes.reference import lp_refinement_modes

    def planar(p, n):
        return [n[0], n[1], p[0] * n[1] - p[1] * n[0]]

    rows, tangents = [], []
    for p in ((0, 0), (1, 0)):  # box A on the table
        rows.append([*planar(p, (0, 1)), 0, 0, 0])
        tangents.append([*planar(p, (1, 0)), 0, 0, 0])
    rows.append([0, 0, 0, *planar((3, 0), (0, 1))])  # box B on the table
    tangents.append([0, 0, 0, *planar((3, 0), (1, 0))])
    for p in ((1, 0), (1, 1)):  # B's left face against A's right face, normal from A into B
        r, t = planar(p, (1, 0)), planar(p, (0, -1))
        rows.append([*(-v for v in r), *r])
        tangents.append([*(-v for v in t), *t])
    ms = enumerate_modes(rows, tangents, feasible="ge")
    assert keys(ms) == set(lp_refinement_modes(ms.rows, ms.tangent_rows, 1))
    assert len(ms._factors.components) == 1  # genuinely coupled
    exact_check(ms)


def test_a_wrong_witness_is_refused():
    from dataclasses import replace

    from apo_sym.errors import VerificationError
    from apo_sym.modes._witnesses import check_modes as _check

    ms = contact_modes(BOX, friction=True)
    rows = [integer_row(r) for r in ms.rows]
    tangents = [integer_row(t) for t in ms.tangent_rows]
    _check(list(ms.modes), rows, tangents, 1)
    wrong = [replace(ms.modes[1], witness=(0, 1, 0)), *ms.modes[2:]]
    with pytest.raises(VerificationError, match="realises"):
        _check(wrong, rows, tangents, 1)
    with pytest.raises(VerificationError, match="twice"):
        _check([ms.modes[0], ms.modes[0]], rows, tangents, 1)
    with pytest.raises(VerificationError, match="infeasible"):
        _check([replace(ms.modes[0], witness=(0, -1, 0))], rows, tangents, 1)
    with pytest.raises(InvalidInputError, match="include_zero"):
        enumerate_modes([[1, 0]], include_zero=None)


def _rotate3(q, v):
    """The rotation of the unit quaternion direction q = (a, b, c, d) (Cayley, exact)."""
    a, b, c, d = (Fraction(x) for x in q)
    s = a * a + b * b + c * c + d * d
    m = [
        [a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
        [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d],
    ]
    return tuple(sum(m[i][j] * v[j] for j in range(3)) / s for i in range(3))


@given(
    st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3)),
    st.tuples(st.integers(-4, 4), st.integers(-4, 4), st.integers(-4, 4)),
)
def test_spatial_modes_invariant_under_rigid_motions(q, shift):
    scene = cube_floor() + cube_wall_x()
    if not any(q):
        q = (1, 0, 0, 0)
    moved = [
        (tuple(a + b for a, b in zip(_rotate3(q, p), shift, strict=True)), _rotate3(q, n))
        for p, n in scene
    ]
    assert keys(contact_modes(moved)) == keys(contact_modes(scene))
    # tangent directions are fixed to the axes, so with friction: translations only
    shifted = [(tuple(a + b for a, b in zip(p, shift, strict=True)), n) for p, n in scene]
    assert keys(contact_modes(shifted, planes=2)) == keys(contact_modes(scene, planes=2))


def test_cli_figures_modes_regenerates_the_committed_figures(tmp_path):
    """`apo-sym figures --modes` writes the figures committed under figures/."""
    from pathlib import Path

    from apo_sym.cli.main import main

    assert main(["figures", "--modes", "--out", str(tmp_path)]) == 0
    committed = Path(__file__).resolve().parent.parent / "figures"
    written = sorted(tmp_path.iterdir())
    assert written and all(p.read_bytes() == (committed / p.name).read_bytes() for p in written)
    assert main(["figures", "--modes", "--spatial", "--out", str(tmp_path)]) == 2
