"""The extra scenes of the spatial derivation: physical, of their states, in the certificate."""

from __future__ import annotations

import copy
import importlib.util
import itertools
import json
import sys

import pytest

from apo_sym.errors import VerificationError
from apo_sym.solids import box
from apo_sym.spatial import classify, classify_by_double_description, planar_to_spatial
from apo_sym.spatial.proofs import _scene_from_json
from apo_sym.transitions.spatial_certificate import verify_spatial_transitions
from apo_sym.transitions.spatial_derivation import spatial_outcomes
from apo_sym.transitions.spatial_scenes import (
    EXTRA_SCENES_PER_STATE,
    NATURAL_BOX,
    _blocks,
    embedded_planar_scenes,
    extra_scenes,
    natural_scenes,
    scene_from_bodies,
)

from ..support.spatial_cases import COMMITTED, STATES_JSON

_spec = importlib.util.spec_from_file_location("check_spatial", COMMITTED / "check_spatial.py")
checker = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("check_spatial", checker)
_spec.loader.exec_module(checker)

CERT = json.loads((COMMITTED / "spatial_transitions.json").read_text(encoding="utf-8"))
NAME_OF = {checker.sig_of(e): e["name"] for e in STATES_JSON["states"]}
CUBE = box((0, 0, 0), (NATURAL_BOX,) * 3).vertices


def _json(name, state, scene):
    return {
        "name": name,
        "state": state,
        "object_vertices": [list(v) for v in scene.object_vertices],
        "contacts": [[list(p), list(n)] for p, n in scene.contacts],
        "environment": [[list(v) for v in b] for b in scene.environment],
        "kinds": list(scene.kinds),
    }


def _independent_state(scene):
    """The state by cddlib's double description of the cones (not the library's kernel)."""
    return classify_by_double_description(
        [(tuple(map(int, p)), tuple(map(int, n))) for p, n in scene.contacts]
    ).name


def test_natural_scenes_are_physical_and_of_their_state_by_the_standalone_checker():
    """The first natural scenes (faces, edges, corners alone and in pairs), re-checked
    by the checker's own intersection test and classified independently."""
    for desc, scene in itertools.islice(natural_scenes(), 40):
        state = classify(scene.contacts).name
        assert _independent_state(scene) == state, desc
        checker.check_extra_scene(_json(desc, state, scene), NAME_OF)


def test_embedded_planar_scenes_are_the_planar_states_embedded():
    """Every contact in z = 0 with n_z = 0, the state planar_to_spatial's, and physical."""
    found = list(embedded_planar_scenes())
    assert len(found) >= 12
    for desc, scene in found:
        planar = desc.split(":")[0].removeprefix("planar ")
        assert all(p[2] == 0 and n[2] == 0 for p, n in scene.contacts), desc
        assert _independent_state(scene) == planar_to_spatial(planar).name, desc
        checker.check_extra_scene(_json(desc, planar_to_spatial(planar).name, scene), NAME_OF)


def test_a_face_contact_gives_its_corners_and_a_corner_block_one_contact():
    table = _blocks([(0, 0, -1)])
    s = scene_from_bodies(CUBE, table)
    assert sorted(p for p, _ in s.contacts) == [(x, y, 0) for x in (0, 4) for y in (0, 4)]
    assert {n for _, n in s.contacts} == {(0, 0, 1)} and classify(s.contacts).name == "A2"
    corner = scene_from_bodies(CUBE, _blocks([(-1, -1, -1)]))
    assert corner.contacts == (((0, 0, 0), (1, 1, 1)),) and corner.kinds == ("vertex-face",)


def test_overlapping_or_idle_bodies_are_refused():
    with pytest.raises(VerificationError, match="overlap"):
        scene_from_bodies(CUBE, [box((-1, -1, -1), (5, 5, 1))])
    far = box((10, 10, 10), (11, 11, 11))
    with pytest.raises(VerificationError, match="no contact"):
        scene_from_bodies(CUBE, [*_blocks([(0, 0, -1)]), far])


def test_the_certificate_carries_the_generated_family_bounded_per_state():
    extra = extra_scenes()
    names = [e.name for e in extra]
    assert len(set(names)) == len(names)
    per = {}
    for e in extra:
        per[e.state.name] = per.get(e.state.name, 0) + 1
        assert e.scene.kinds and e.state.signature.lineality < 6
    assert max(per.values()) <= EXTRA_SCENES_PER_STATE
    carried = {e["name"]: e for e in CERT["extra scenes"]}
    assert list(carried) == names
    for e in extra:
        assert _scene_from_json(carried[e.name]) == e.scene
        assert carried[e.name]["state"] == e.state.name == _independent_state(e.scene)


def test_every_carried_scene_passes_the_standalone_checker():
    for e in CERT["extra scenes"]:
        checker.check_extra_scene(e, NAME_OF)


def test_box_on_a_table_pushed_against_a_wall_is_an_edge():
    """A2 → B3 by translation: on a natural scene of B3 (table and wall), the face of
    the translation cone that keeps the table's four coplanar contacts detaches the
    wall and leaves A2; the certified witness of B3 has no such face."""
    scene = scene_from_bodies(CUBE, _blocks([(0, 0, -1), (-1, 0, 0)]))
    assert classify(scene.contacts).name == "B3"
    slides = [o for o in spatial_outcomes("B3", scene) if o.motion.motion == "T"]
    to_a2 = [o for o in slides if o.target.name == "A2"]
    assert to_a2 and all(len(o.kept) == 4 for o in to_a2)
    assert any(all(scene.contacts[i][1] == (0, 0, 1) for i in o.kept) for o in to_a2)
    witness = _scene_from_json(next(e for e in STATES_JSON["states"] if e["name"] == "B3")["scene"])
    assert not any(
        o.target.name == "A2" and o.motion.motion == "T" for o in spatial_outcomes("B3", witness)
    )
    edge = next(t for t in CERT["transitions"] if (t["source"], t["target"]) == ("A2", "B3"))
    assert edge["motion"] == "T" and edge["witness_scene"].startswith("B3/")


def _extra_transition():
    t = next(t for t in CERT["transitions"] if "/" in t["witness_scene"])
    scene = next(e for e in CERT["extra scenes"] if e["name"] == t["witness_scene"])
    return copy.deepcopy({"transitions": [t], "extra scenes": [scene]})


def _moved_contact(d):
    c = d["extra scenes"][0]["contacts"][0][0]
    c[0] += 1
    d["transitions"][0]["witness"][0][0] = str(c[0])


def _removed_contact(d):
    for k in ("contacts", "environment", "kinds"):
        d["extra scenes"][0][k].pop()


def _changed_state(d):
    d["extra scenes"][0]["state"] = "S"


EXTRA_TAMPERINGS = {
    "a moved contact": _moved_contact,
    "a changed state": _changed_state,
    "a removed contact": _removed_contact,
}


@pytest.mark.parametrize("name", EXTRA_TAMPERINGS)
def test_a_tampered_extra_scene_fails_both_checkers(name):
    data = _extra_transition()
    assert checker.check_transitions(copy.deepcopy(data), STATES_JSON, complete=False)[0] == 1
    verify_spatial_transitions(copy.deepcopy(data), {}, complete=False)
    EXTRA_TAMPERINGS[name](data)
    with pytest.raises(checker.CheckError):
        checker.check_transitions(copy.deepcopy(data), STATES_JSON, complete=False)
    with pytest.raises(VerificationError):
        verify_spatial_transitions(data, {}, complete=False)
