"""Independent cross-check: face structure by the Parma Polyhedra Library (pplpy).

Nothing here uses apo_sym's cone code to get the answer: contact rows are formed
from the coordinates directly, the cones are built in PPL, and every face is
enumerated by setting subsets of PPL's minimised facet inequalities to equality.
The face dimensions found that way are compared with apo_sym's, for every
certificate witness and for thousands of random contact configurations.
"""

from __future__ import annotations

import itertools
import json
from fractions import Fraction
from math import lcm

import numpy as np

# pplpy is a test dependency: without it this module fails to import, never skips.
import ppl
import pytest

from apo_sym import STATE_TABLE, State, classify

from ..support.paths import ROOT

PROOFS = ROOT / "proofs"
#: Random configurations checked against PPL (kept to a few seconds of run time).
RANDOM_CONFIGURATIONS = 3000


def _integer_row(row) -> list[int]:
    den = lcm(*(Fraction(x).denominator for x in row))
    return [int(Fraction(x) * den) for x in row]


def _expr(coeffs):
    return ppl.Linear_Expression(list(coeffs), 0)


def ppl_face_dims(rows, n: int, equalities=()) -> tuple[int, ...]:
    """Dimensions of all faces of ``{x : r·x ≥ 0, e·x = 0}``, enumerated in PPL."""
    poly = ppl.C_Polyhedron(n, "universe")
    for r in rows:
        poly.add_constraint(_expr(_integer_row(r)) >= 0)
    for e in equalities:
        poly.add_constraint(_expr(_integer_row(e)) == 0)
    facets = [c for c in poly.minimized_constraints() if not c.is_equality()]
    dims = set()
    for k in range(len(facets) + 1):
        for subset in itertools.combinations(facets, k):
            face = ppl.C_Polyhedron(poly)
            for c in subset:
                face.add_constraint(_expr(c.coefficients()) == 0)
            dims.add(face.affine_dimension())
    return tuple(sorted(dims))


def ppl_lineality(rows, n: int, equalities=()) -> int:
    poly = ppl.C_Polyhedron(n, "universe")
    for r in rows:
        poly.add_constraint(_expr(_integer_row(r)) >= 0)
    for e in equalities:
        poly.add_constraint(_expr(_integer_row(e)) == 0)
    return sum(1 for g in poly.minimized_generators() if g.is_line())


def contact_rows(contacts) -> list[tuple[Fraction, ...]]:
    """``(nx, ny, px·ny − py·nx)`` from the coordinates, not from apo_sym."""
    return [(nx, ny, px * ny - py * nx) for (px, py), (nx, ny) in contacts]


def ppl_pair(contacts) -> tuple[tuple[int, ...], tuple[int, ...]]:
    rows = contact_rows(contacts)
    return ppl_face_dims(rows, 3), ppl_face_dims(rows, 3, [(0, 0, 1)])


def _load(name: str):
    return json.loads((PROOFS / name).read_text(encoding="utf-8"))


def _contacts(witness):
    return [
        ((Fraction(px), Fraction(py)), (Fraction(nx), Fraction(ny))) for px, py, nx, ny in witness
    ]


def test_ppl_face_enumeration_on_known_cones():
    assert ppl_face_dims([], 3) == (3,)
    assert ppl_face_dims([(0, 1, 0)], 3) == (2, 3)
    assert ppl_face_dims([(1, 0, 0), (0, 1, 0), (0, 0, 1)], 3) == (0, 1, 2, 3)
    assert ppl_face_dims([(1, 0, 0), (-1, 0, 0)], 3, [(0, 0, 1)]) == (1,)


@pytest.mark.parametrize("entry", _load("states.json"), ids=lambda e: e["name"])
def test_state_witnesses_have_their_faces_in_ppl(entry):
    astar, t = ppl_pair(_contacts(entry["witness"]))
    assert list(astar) == entry["astar_face_dims"]
    assert list(t) == entry["t_face_dims"]
    assert 3 - ppl_lineality(contact_rows(_contacts(entry["witness"])), 3) == entry["rank"]


def test_theorem_a_witnesses_have_their_type_in_ppl():
    cert = _load("theorem_a.json")
    for n in ("2", "3"):
        for t in cert["types"][n]:
            rows = [tuple(Fraction(x) for x in r) for r in t["witness_rows"]]
            assert list(ppl_face_dims(rows, int(n))) == t["face_dims"], t["name"]


def test_theorem_b_row_witnesses_in_ppl():
    """Every realisable pair's row witness, including the four at infinity."""
    for e in _load("theorem_b.json")["candidates"]:
        if e["row_witness"] is None:
            continue
        rows = [tuple(Fraction(x) for x in r) for r in e["row_witness"]]
        assert list(ppl_face_dims(rows, 3)) == e["astar_face_dims"]
        assert list(ppl_face_dims(rows, 3, [(0, 0, 1)])) == e["t_face_dims"]


def test_theorem_b_contact_witnesses_in_ppl():
    """The contact witness of each of the 18 contact-state candidates."""
    seen = 0
    for e in _load("theorem_b.json")["candidates"]:
        if e["contact_witness"] is None:
            continue
        astar, t = ppl_pair(_contacts(e["contact_witness"]))
        assert (list(astar), list(t)) == (e["astar_face_dims"], e["t_face_dims"]), e["state"]
        info = STATE_TABLE[State(e["state"])]
        assert (info.astar_face_dims, info.t_face_dims) == (astar, t)
        seen += 1
    assert seen == 18


@pytest.mark.parametrize("entry", _load("theorem_c.json")["states"], ids=lambda e: e["name"])
def test_theorem_c_witnesses_in_ppl(entry):
    info = STATE_TABLE[State(entry["name"])]
    astar, t = ppl_pair(_contacts(entry["witness"]))
    assert (astar, t) == (info.astar_face_dims, info.t_face_dims)
    assert len(entry["witness"]) == entry["lower_bound"]
    rows = contact_rows(_contacts(entry["witness"]))
    assert 3 - ppl_lineality(rows, 3) == entry["rank"]


def _random_configuration(rng: np.random.Generator):
    """A few contacts from a small pool, so that parallel and coincident cases are common."""
    coords = [Fraction(k, 2) for k in range(-2, 3)]
    normals = [(a, b) for a in (-1, 0, 1) for b in (-1, 0, 1) if a or b] + [(2, 1), (-1, 2)]
    m = int(rng.integers(0, 7))
    pool = [normals[i] for i in rng.choice(len(normals), size=3, replace=False)]
    out = []
    for _ in range(m):
        n = (
            pool[int(rng.integers(len(pool)))]
            if rng.random() < 0.7
            else normals[int(rng.integers(len(normals)))]
        )
        p = (coords[int(rng.integers(len(coords)))], coords[int(rng.integers(len(coords)))])
        out.append((p, (Fraction(n[0]), Fraction(n[1]))))
    return out


def test_random_configurations_agree_with_ppl():
    rng = np.random.default_rng(19940801)
    seen: dict[State, int] = {}
    for _ in range(RANDOM_CONFIGURATIONS):
        contacts = _random_configuration(rng)
        result = classify(contacts)
        astar, t = ppl_pair(contacts)
        # Tucker–Goldman, checked in PPL: the face dimensions are a contiguous range.
        assert astar == tuple(range(astar[0], astar[-1] + 1))
        assert (result.astar_face_dims, result.t_face_dims) == (astar, t), contacts
        info = STATE_TABLE[result.state]
        assert (info.astar_face_dims, info.t_face_dims) == (astar, t)
        seen[result.state] = seen.get(result.state, 0) + 1
    # The random sample reaches every state, so the agreement covers all 18.
    assert set(seen) == set(State), sorted(s.value for s in set(State) - set(seen))
