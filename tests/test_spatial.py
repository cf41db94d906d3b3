"""Spatial contact states: rows, classification, naming, lemmas, scenes, certificates."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import State
from apo_sym.errors import InvalidContactError, InvalidInputError, VerificationError
from apo_sym.spatial import (
    SPATIAL_STATES,
    TRANSLATION_LETTERS,
    SpatialContact,
    SpatialSignature,
    candidate_signatures,
    classify,
    classify_by_double_description,
    contact_lemmas_violated,
    general_lemmas_violated,
    planar_to_spatial,
    spatial_state,
    translation_type_to_spatial,
)
from apo_sym.spatial.lemmas import FACTS, check_fact
from apo_sym.spatial.proofs import verify_spatial
from apo_sym.spatial.screw import spatial_row_expr, spatial_row_function
from apo_sym.spatial.witnesses import (
    SpatialScene,
    build_scene,
    min_contacts_lower_bound,
    verify_scene,
)

from .support.spatial_strategies import (
    TYPES,
    concurrent_contacts,
    cross,
    embedded_planar,
    move,
    rigid_motions3,
    table_supports,
    vec3,
)
from .support.strategies import configurations, positive

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "proofs" / "spatial"
STATES_JSON = json.loads((COMMITTED / "spatial_states.json").read_text(encoding="utf-8"))
WITNESSES = {
    e["name"]: [tuple(map(tuple, c)) for c in e["scene"]["contacts"]] for e in STATES_JSON["states"]
}


# ---------------------------------------------------------------- rows


def test_planar_row_is_the_reduction_of_the_spatial_row():
    from apo_sym.core.screw import contact_row_expr
    from apo_sym.spatial.screw import planar_reduction

    assert planar_reduction() == contact_row_expr()


def test_spatial_row_is_direction_and_moment():
    p = sp.Matrix(sp.symbols("p_x p_y p_z", real=True))
    n = sp.Matrix(sp.symbols("n_x n_y n_z", real=True))
    expected = sp.Matrix.vstack(n, p.cross(n))
    assert sp.simplify(spatial_row_expr() - expected) == sp.zeros(6, 1)


@given(vec3, vec3)
def test_compiled_row_is_exact(p, n):
    row = spatial_row_function()(*p, *n)
    assert tuple(row) == (*n, *cross(p, n))


# ---------------------------------------------------------------- states and names


def test_counts_of_the_partition():
    cands = candidate_signatures()
    general = [s for s in cands if not general_lemmas_violated(s)]
    states = [s for s in general if not contact_lemmas_violated(s)]
    assert (len(cands), len(general), len(states)) == (280, 130, 95)
    assert [s.signature for s in SPATIAL_STATES] == sorted(
        states, key=lambda s: (s.rank, -s.lineality, s.normal_rank, -s.normal_lineality)
    )


def test_names_follow_the_rule():
    names = [s.name for s in SPATIAL_STATES]
    assert len(set(names)) == len(names)
    for s in SPATIAL_STATES:
        t = (3 - s.signature.normal_rank, 3 - s.signature.normal_lineality)
        assert s.letter == TRANSLATION_LETTERS[t]
    assert spatial_state("K12").signature == SpatialSignature(6, 6, 3, 3)
    assert spatial_state("K12").description == "no motion at all"
    with pytest.raises(InvalidInputError):
        spatial_state("F")
    # Bare letters are the concurrent-contact states R = P.
    for s in SPATIAL_STATES:
        bare = s.name.isalpha()
        assert bare == (s.signature.rank == s.signature.normal_rank)


def test_subscripts_follow_the_planar_ones_in_table_order():
    planar = {planar_to_spatial(s).signature for s in State if s is not State.F}
    for letter in set(TRANSLATION_LETTERS.values()):
        group = [s for s in SPATIAL_STATES if s.letter == letter]
        kept = [int(s.name[1:] or 0) for s in group if s.signature in planar]
        rest = [int(s.name[1:] or 0) for s in group if s.signature not in planar]
        start = max(kept) + 1 if kept else 0
        assert rest == list(range(start, start + len(rest)))  # SPATIAL_STATES is in table order


def test_translation_types_map_to_the_bare_letters():
    got = {t: translation_type_to_spatial(tuple(range(t[0], t[1] + 1))).name for t in TYPES}
    assert got == {t: TRANSLATION_LETTERS[t] for t in TYPES}


def test_planar_states_map_injectively():
    mapped = {s: planar_to_spatial(s.value).name for s in State}
    assert len(set(mapped.values())) == 18
    # a shared name denotes the same state: every planar name but F is kept
    assert {s: n for s, n in mapped.items() if n != s.value} == {State.F: "E4"}
    assert planar_to_spatial(State.E1) == spatial_state("E1")
    with pytest.raises(InvalidInputError):
        planar_to_spatial("Z9")
    with pytest.raises(InvalidInputError):
        spatial_state("nope")


def _docs_correspondence() -> list[list[str]]:
    text = (ROOT / "docs" / "spatial.rst").read_text(encoding="utf-8")
    # the rows between the header's rule and the closing rule
    rows = text.split("\nplanar  (R, L, P, Λ)")[1].split("\n======")[1].splitlines()[1:]
    return [re.split(r"\s{2,}", line.strip()) for line in rows]


def test_the_docs_table_is_the_planar_embedding():
    def faces(dims):
        return "{" + ", ".join(map(str, dims)) + "}"

    expected = []
    for s in State:
        image = planar_to_spatial(s)
        signature = "(" + ", ".join(map(str, image.signature)) + ")"
        # the words of the description; no contact (S) is described as free motion
        last = "all of R³" if s is State.S else image.description.split("translations: ")[1]
        expected.append(
            [
                s.value,
                signature,
                image.name,
                faces(image.astar_face_dims),
                faces(image.t_face_dims),
                last,
            ]
        )
    assert _docs_correspondence() == expected


# ---------------------------------------------------------------- constructive strategies


@given(st.sampled_from(TYPES).flatmap(lambda t: st.tuples(st.just(t), concurrent_contacts(t))))
def test_concurrent_contacts_have_the_translation_state(case):
    t, contacts = case
    c = classify(contacts)
    assert c.state == translation_type_to_spatial(tuple(range(t[0], t[1] + 1)))
    assert c.t_face_dims == tuple(range(t[0], t[1] + 1))
    assert c.maintained == c.maintained_by_translations  # rows (n, q × n) ≅ normals


@given(
    st.sampled_from(list(State)).flatmap(lambda s: st.tuples(st.just(s), embedded_planar(s))),
    rigid_motions3(),
)
def test_embedded_planar_configurations(case, motion):
    state, contacts = case
    assert classify(move(contacts, motion)).state == planar_to_spatial(state.value)


@given(st.sampled_from(list(State)).flatmap(configurations))
def test_the_spatial_result_speaks_the_planar_vocabulary(planar):
    from apo_sym import classify as classify_planar

    flat = classify_planar(planar)
    space = classify([((p[0], p[1], 0), (n[0], n[1], 0)) for p, n in planar])
    assert space.state == planar_to_spatial(flat.state)
    assert space.name == space.state.name == str(space)
    assert space.name == flat.name or flat.name == "F"
    assert space.rank == flat.rank  # the rows (a, b, 0, 0, 0, c) of the rows (a, b, c)
    assert space.maintained == flat.maintained
    assert space.maintained_by_translations == flat.maintained_by_translations
    assert space.astar_face_dims == space.astar.face_dims == space.state.astar_face_dims
    assert space.t_face_dims == space.translations.face_dims == space.state.t_face_dims
    assert space.lineality == space.signature.lineality and space.exact == flat.exact


@given(st.sampled_from([1, 2, 3]).flatmap(lambda k: st.tuples(st.just(k), table_supports(k))))
def test_resting_on_a_table(case):
    k, contacts = case
    assert classify(contacts).name == {1: "A", 2: "A1", 3: "A2"}[k]


def test_seven_contacts_can_fix_a_cube():
    # The cube [0, 2]³ held by seven contacts: three on the bottom, two on a side,
    # one on the front, and one pushing on the top-opposite corner region.
    contacts = [
        ((0, 0, 0), (0, 0, 1)),
        ((2, 0, 0), (0, 0, 1)),
        ((0, 2, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0)),
        ((0, 2, 1), (1, 0, 0)),
        ((1, 0, 1), (0, 1, 0)),
        ((2, 2, 2), (-1, -1, -1)),
    ]
    c = classify(contacts)
    assert c.name == classify_by_double_description(contacts).name
    assert c.signature.rank == c.rank == 6


# ---------------------------------------------------------------- invariance, agreement


@given(st.sampled_from(sorted(WITNESSES)), rigid_motions3(), st.data())
def test_rigid_motion_scaling_permutation_invariance(name, motion, data):
    contacts = WITNESSES[name]
    scales = [data.draw(positive) for _ in contacts]
    perm = data.draw(st.permutations(range(len(contacts))))
    moved = move(contacts, motion, scales)
    moved = [moved[i] for i in perm]
    base, got = classify(contacts), classify(moved)
    assert got.name == name == base.name
    assert got.maintained == tuple(sorted(perm.index(i) for i in base.maintained))
    assert got.maintained_by_translations == tuple(
        sorted(perm.index(i) for i in base.maintained_by_translations)
    )


@given(st.sampled_from(sorted(WITNESSES)), st.data())
def test_a_repeated_contact_slid_along_its_line_changes_nothing(name, data):
    contacts = list(WITNESSES[name])
    if not contacts:
        return
    i = data.draw(st.integers(0, len(contacts) - 1))
    (p, n), t = contacts[i], data.draw(st.fractions(-3, 3, max_denominator=6))
    contacts.append((tuple(a + t * b for a, b in zip(p, n, strict=True)), n))
    base, got = classify(WITNESSES[name]), classify(contacts)
    assert got.state == base.state
    extra = (len(contacts) - 1,) if i in base.maintained else ()
    assert got.maintained == base.maintained + extra


@pytest.mark.parametrize("name", sorted(WITNESSES))
def test_lp_decision_agrees_with_double_description(name):
    a, b = classify(WITNESSES[name]), classify_by_double_description(WITNESSES[name])
    assert (a.signature, a.maintained, a.maintained_by_translations) == (
        b.signature,
        b.maintained,
        b.maintained_by_translations,
    )


@given(
    st.lists(
        st.tuples(st.tuples(*[st.integers(-2, 2)] * 3), st.tuples(*[st.integers(-1, 1)] * 3)),
        max_size=8,
    )
)
def test_random_integer_configurations_agree(raw):
    contacts = [(p, n) for p, n in raw if any(n)]
    a, b = classify(contacts), classify_by_double_description(contacts)
    assert (a.signature, a.maintained, a.maintained_by_translations) == (
        b.signature,
        b.maintained,
        b.maintained_by_translations,
    )
    assert not contact_lemmas_violated(a.signature) and not general_lemmas_violated(a.signature)


@given(st.sampled_from(sorted(WITNESSES)), st.integers(0, 6))
def test_float_input_agrees_with_exact(name, shift):
    exact = [(tuple(Fraction(x, 2**shift) for x in p), n) for p, n in WITNESSES[name]]
    floats = [(tuple(float(x) for x in p), tuple(float(x) for x in n)) for p, n in exact]
    a, b = classify(exact), classify(floats)
    assert a.state == b.state and a.maintained == b.maintained and a.exact
    assert b.exact is (not floats)  # no contact: nothing inexact to decide


def test_floats_are_decided_on_their_binary_values():
    contacts = [((0.1, 0.2, 0.0), (0.0, 0.0, 1.0)), ((0.3, 0.7, 0.0), (0.0, 0.0, 1.0))]
    exact = [(tuple(Fraction(x) for x in p), tuple(Fraction(x) for x in n)) for p, n in contacts]
    assert classify(contacts).signature == classify(exact).signature


def test_bad_input():
    with pytest.raises(InvalidContactError):
        classify([((0, 0, 0), (0, 0, 0))])
    with pytest.raises(InvalidContactError):
        classify([((0, 0), (0, 1))])
    with pytest.raises(InvalidContactError):
        classify("abc")
    with pytest.raises(InvalidContactError):
        SpatialContact((0, 0, float("nan")), (0, 0, 1))
    assert classify([]).name == "S"


# ---------------------------------------------------------------- lemmas and bounds


@pytest.mark.parametrize("label", sorted(FACTS))
def test_facts_are_unsat(label):
    assert check_fact(FACTS[label][2]) == "unsat"


def test_a_weakened_fact_is_sat():
    script = FACTS["parallel moment"][2].replace("(assert (not (= lam 0.0)))\n", "")
    script = script.replace("(assert (= nx (* lam ux)))\n", "")
    assert check_fact(script) == "sat"


@pytest.mark.parametrize("name", sorted(WITNESSES))
def test_witness_meets_the_lower_bound(name):
    assert len(WITNESSES[name]) == min_contacts_lower_bound(spatial_state(name).signature)


# ---------------------------------------------------------------- scenes and certificates


def test_scene_checks_reject_penetration():
    scene = build_scene([((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (1, 0, 0))])
    verify_scene(scene)
    body = scene.environment[0]
    p = body[0]
    bad_body = (p, *((v[0], v[1], p[2] + 1) for v in body[1:]))
    bad = SpatialScene(scene.object_vertices, scene.contacts, (bad_body, *scene.environment[1:]))
    with pytest.raises(VerificationError):
        verify_scene(bad)


def test_scenes_have_all_three_contact_kinds_and_labels_are_checked():
    lines = [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (1, 0, 0)), ((0, 1, 0), (0, -1, 0))]
    scene = build_scene(lines)
    assert scene.kinds == ("face-vertex", "vertex-face", "edge-edge")
    verify_scene(scene)
    relabelled = SpatialScene(
        scene.object_vertices, scene.contacts, scene.environment, ("face-vertex",) * 3
    )
    with pytest.raises(VerificationError):
        verify_scene(relabelled)
    kinds = {k for e in STATES_JSON["states"] for k in e["scene"]["kinds"]}
    assert kinds == {"face-vertex", "vertex-face", "edge-edge"}


def test_committed_certificates_verify():
    summary = verify_spatial(COMMITTED)
    assert summary[-1] == "280 candidates: 150 impossible, 35 at infinity, 95 states"


def _checker(directory):
    return subprocess.run(
        [sys.executable, str(COMMITTED / "check_spatial.py"), str(directory)],
        capture_output=True,
        text=True,
        check=False,
    )


def test_standalone_checker_passes_and_catches_tampering(tmp_path):
    ok = _checker(COMMITTED)
    assert ok.returncode == 0, ok.stderr
    assert "95 contact states" in ok.stdout
    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        shutil.copy(COMMITTED / f, tmp_path / f)
    data = json.loads((tmp_path / "spatial_states.json").read_text())
    contact = data["states"][5]["scene"]["contacts"][0]
    contact[1] = [-x for x in contact[1]]  # the normal now points out of the object
    (tmp_path / "spatial_states.json").write_text(json.dumps(data))
    bad = _checker(tmp_path)
    assert bad.returncode == 1 and "FAILED" in bad.stderr
    with pytest.raises(VerificationError):
        verify_spatial(tmp_path)


@pytest.mark.parametrize("new_name", ["E1", "F"])  # the name of another state; a wrong letter
def test_standalone_checker_catches_a_name_that_means_two_states(tmp_path, new_name):
    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        shutil.copy(COMMITTED / f, tmp_path / f)
    states = json.loads((tmp_path / "spatial_states.json").read_text())
    partition = json.loads((tmp_path / "spatial_partition.json").read_text())
    entry = next(e for e in states["states"] if e["name"] == "E4")  # renamed consistently
    entry["name"] = new_name
    for e in partition["candidates"]:
        if e.get("state") == "E4":
            e["state"] = new_name
    (tmp_path / "spatial_states.json").write_text(json.dumps(states))
    (tmp_path / "spatial_partition.json").write_text(json.dumps(partition))
    bad = _checker(tmp_path)
    assert bad.returncode == 1 and "FAILED" in bad.stderr
    with pytest.raises(VerificationError):
        verify_spatial(tmp_path)


def test_cli_prove_spatial_quick(tmp_path):
    from apo_sym.cli.main import main

    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        shutil.copy(COMMITTED / f, tmp_path / f)
    assert main(["prove", "--spatial", "--quick", "--out", str(tmp_path)]) == 0
    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        assert (tmp_path / f).read_text() == (COMMITTED / f).read_text()
    assert (tmp_path / "REPORT.md").read_text() == (COMMITTED / "REPORT.md").read_text()


@pytest.mark.slow
def test_cli_figures_spatial_regenerates_the_committed_tables(tmp_path):
    from apo_sym.cli.main import main

    assert main(["figures", "--spatial", "--out", str(tmp_path)]) == 0
    for f in ("table1.md", "table1.csv", "table1.tex"):
        assert (tmp_path / f).read_text() == (ROOT / "figures" / "spatial" / f).read_text()
    assert (tmp_path / "states.png").stat().st_size > 10_000
    rows = (tmp_path / "table1.csv").read_text().splitlines()
    assert len(rows) == 1 + len(SPATIAL_STATES)


def test_spatial_table_from_a_tampered_certificate_is_refused(tmp_path):
    from apo_sym.spatial import load_spatial_states

    data = json.loads((COMMITTED / "spatial_states.json").read_text())
    data["states"][3]["signature"]["L"] = 0
    path = tmp_path / "s.json"
    path.write_text(json.dumps(data))
    with pytest.raises(VerificationError):
        load_spatial_states(path)


@pytest.mark.slow
def test_the_witness_search_reproduces_the_committed_witnesses():
    from apo_sym.spatial.witnesses import search_infinity_witnesses, search_witnesses

    lines = {
        e["name"]: [(tuple(p), tuple(n)) for p, n in e["lines"]] for e in STATES_JSON["states"]
    }
    found = search_witnesses()
    assert {spatial_state(s).name: w for s, w in found.items()} == lines
    partition = json.loads((COMMITTED / "spatial_partition.json").read_text(encoding="utf-8"))
    rows = {
        tuple(c["signature"][k] for k in ("R", "L", "P", "Lambda")): [
            tuple(int(x) for x in r) for r in c["rows"]
        ]
        for c in partition["candidates"]
        if c["status"] == "contact at infinity"
    }
    assert {tuple(s): r for s, r in search_infinity_witnesses().items()} == rows
