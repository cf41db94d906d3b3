"""The spatial examples: each scene recognises to the states a person reads in it, and
every recognised state agrees with two independent exact classifications of its contacts.

The first route re-detects the contacts at the recognised exact pose and classifies them
with :func:`apo_sym.spatial.classify`.  The second shares no code with apo_sym: the
standalone certificate checker ``proofs/spatial/check_spatial.py`` computes the
signature of the rows ``(n, p × n)`` by cddlib's double description, and the committed
``spatial_states.json`` names the state of that signature.
"""

from __future__ import annotations

import importlib.util
import sys
from fractions import Fraction

import pytest

from apo_sym.apo3d import load_spatial_scene_file, recognise_spatial
from apo_sym.solids import detect_contacts
from apo_sym.spatial import classify

from ..support.paths import ROOT
from ..support.spatial_cases import COMMITTED, STATES_JSON

EXAMPLES = ROOT / "examples" / "spatial"

_spec = importlib.util.spec_from_file_location("check_spatial", COMMITTED / "check_spatial.py")
checker = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("check_spatial", checker)
_spec.loader.exec_module(checker)

#: The state named by each signature (R, L, P, Λ) in the committed certificates.
NAME_OF_SIGNATURE = {
    tuple(e["signature"][k] for k in ("R", "L", "P", "Lambda")): e["name"]
    for e in STATES_JSON["states"]
}

# What a person reads in each scene: per key frame, the state and the bodies touched
# (and the number of contacts where the contact regions' corners can be counted).
# A face on a face is A2 (4 corners for boxes); a face on the table and a face against
# one wall B3, against two walls G3 (the translations a half-space, a wedge, a pointed
# cone); an edge alone on the table A1 (its two ends).
EXPECTED = {
    "box_into_corner_3d.yaml": [
        ("box", "storage", "A2", {"table"}, 4),
        ("second_box", "storage", "A2", {"table"}, 4),
        ("box", "frames[0]", "S", set(), 0),
        ("box", "frames[1]", "A2", {"table"}, 4),
        ("box", "frames[2]", "B3", {"table", "back_wall"}, 8),
        ("box", "frames[3]", "G3", {"table", "back_wall", "side_wall"}, 12),
        ("second_box", "frames[0]", "S", set(), 0),
        ("second_box", "frames[1]", "A2", {"table"}, 4),
        ("second_box", "frames[2]", "B3", {"table", "back_wall"}, 8),
        ("second_box", "frames[3]", "G3", {"table", "back_wall", "box"}, 12),
    ],
    "bridge_3d.yaml": [
        ("left_pillar", "storage", "A2", {"table"}, 4),
        ("right_pillar", "storage", "A2", {"table"}, 4),
        ("beam", "storage", "A2", {"table"}, 4),
        ("left_pillar", "frames[0]", "S", set(), 0),
        ("left_pillar", "frames[1]", "A2", {"table"}, 4),
        ("left_pillar", "frames[2]", "B3", {"table", "fence"}, 8),
        ("right_pillar", "frames[0]", "S", set(), 0),
        ("right_pillar", "frames[1]", "A2", {"table"}, 4),
        ("right_pillar", "frames[2]", "B3", {"table", "fence"}, 8),
        ("beam", "frames[0]", "S", set(), 0),
        ("beam", "frames[1]", "A2", {"left_pillar", "right_pillar"}, 8),
        ("beam", "frames[2]", "B3", {"left_pillar", "right_pillar", "fence"}, 12),
    ],
    "tip_over_edge_3d.yaml": [
        ("block", "storage", "A2", {"table"}, 4),
        ("block", "frames[0]", "S", set(), 0),
        ("block", "frames[1]", "A2", {"table"}, 4),
        ("block", "frames[2]", "A1", {"table"}, 2),
        ("block", "frames[3]", "A2", {"table"}, 4),
    ],
    # the shaft stands on its octagonal end (8 corners); on the hub's top face the key's
    # end is a face contact, lifted to turn it is free, against the keyway's wall the
    # key's side is a face contact, and at the end the collar on the hub and the key
    # against the wall make B3
    "keyed_shaft_3d.yaml": [
        ("shaft", "storage", "A2", {"table"}, 8),
        ("shaft", "frames[0]", "S", set(), 0),
        ("shaft", "frames[1]", "A2", {"hub"}, 4),
        ("shaft", "frames[2]", "S", set(), 0),
        ("shaft", "frames[3]", "A2", {"hub"}, 4),
        ("shaft", "frames[4]", "B3", {"hub"}, None),
    ],
}

SCENES = sorted(p.name for p in EXAMPLES.glob("*.yaml"))


@pytest.fixture(scope="module")
def recognised():
    cache: dict[str, tuple] = {}

    def get(name: str):
        if name not in cache:
            spec = load_spatial_scene_file(EXAMPLES / name)
            cache[name] = (spec, recognise_spatial(spec))
        return cache[name]

    return get


def _bodies_at_each_frame(spec, frames):
    """The fixed bodies each key frame was recognised among, rebuilt from the results."""
    out = []
    bodies = dict(spec.parts_table.bodies())
    storage = [f for f in frames if f.label == "storage"]
    for f in storage:
        out.append(dict(bodies))
        bodies[f.part] = spec.part(f.part).solid.transformed(f.pose)
    bodies = dict(spec.work_table.bodies())
    rest = iter(frames[len(storage) :])
    for obs in spec.observations:
        last = None
        for _ in obs.frames:
            last = next(rest)
            out.append(dict(bodies))
        bodies[obs.part] = spec.part(obs.part).solid.transformed(last.pose)
    return out


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _standalone_state(contacts) -> str:
    """The state of the contacts by the standalone checker's double description."""
    rows = [(*c.normal, *_cross(c.point, c.normal)) for c in contacts]
    signature, _, _ = checker.signature([[Fraction(v) for v in r] for r in rows])
    return NAME_OF_SIGNATURE[signature]


def test_every_example_has_its_expected_states_written_down():
    # the peg and the bracket have their own tests (test_spatial_plan, test_bracket_example)
    assert set(SCENES) - {"peg_in_hole_3d.yaml", "bracket_on_block.yaml"} == set(EXPECTED)


@pytest.mark.parametrize("name", SCENES)
def test_each_state_agrees_with_two_independent_exact_classifications(recognised, name):
    spec, frames = recognised(name)
    for frame, bodies in zip(frames, _bodies_at_each_frame(spec, frames), strict=True):
        placed = spec.part(frame.part).solid.transformed(frame.pose)
        again = [d.contact for b in bodies.values() for d in detect_contacts(placed, b)]
        assert not frame.snapped and all(c.exact for c in again)
        assert set(again) == {d.contact for _, d in frame.contacts}, frame.label
        assert classify(again).name == frame.state_name, (frame.part, frame.label)
        assert _standalone_state(again) == frame.state_name, (frame.part, frame.label)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_example_recognises_to_the_states_a_person_expects(recognised, name):
    _, frames = recognised(name)
    assert len(frames) == len(EXPECTED[name])
    for f, (part, label, state, touched, count) in zip(frames, EXPECTED[name], strict=True):
        assert (f.part, f.label, f.state_name) == (part, label, state)
        assert {n for n, _ in f.contacts} == touched, (part, label)
        if count is not None:
            assert len(f.contacts) == count, (part, label)


def test_tipped_block_touches_along_its_edge_only(recognised):
    _, frames = recognised("tip_over_edge_3d.yaml")
    tipped = [d.contact for _, d in frames[3].contacts]
    xs = {c.point[0] for c in tipped}
    assert len(xs) == 1 and {c.point[2] for c in tipped} == {0}  # one line on the table
    assert all(c.normal == (0, 0, 1) for c in tipped)


def test_keyed_shaft_presses_its_key_against_the_keyway_wall(recognised):
    _, frames = recognised("keyed_shaft_3d.yaml")
    normals = {d.contact.normal for _, d in frames[-1].contacts}
    assert normals == {(0, 0, 1), (0, 1, 0)}  # the hub's top, the keyway's -y wall
    assert {d.contact.normal for _, d in frames[-2].contacts} == {(0, 1, 0)}
    assert {d.contact.normal for _, d in frames[-4].contacts} == {(0, 0, 1)}  # key on top


def test_observations_seen_off_are_put_back_exactly(recognised):
    _, frames = recognised("bridge_3d.yaml")
    beam = frames[-1]
    assert beam.pose.translation[2] == Fraction(80, 254) * 10  # on the pillars' tops (80 mm)
    assert 0 < beam.correction < 0.05 / 25.4
    _, frames = recognised("box_into_corner_3d.yaml")
    assert frames[5].pose.translation == (4, Fraction(17, 2), 1)
