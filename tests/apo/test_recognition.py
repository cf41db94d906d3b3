"""Recognition under real conditions: the tie principle, near readings, coincident contacts."""

from __future__ import annotations

import copy
import math
from fractions import Fraction

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from apo_sym import State
from apo_sym.apo.plan import plan_scene
from apo_sym.apo.recognition import (
    NEAR_STATE_FACTOR,
    NOISE_GATE,
    merge_coincident,
    recognise,
)
from apo_sym.apo.scenefile import scene_from_data
from apo_sym.errors import PlanningError
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import Part, detect_contacts

from ..support.paths import ROOT

RAW = yaml.safe_load((ROOT / "examples" / "three_part_assembly.yaml").read_text())
TABLE = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
BAR = Part("bar", [(-1.5, 0), (1.5, 0), (1.5, 0.5), (-1.5, 0.5)])
BASE = Part("base", [(0, 0), (12, 0), (12, 1), (0, 1)])
POST = Part("post", [(4, 1), (Fraction(9, 2), 1), (Fraction(9, 2), 3), (4, 3)])
RHOMBUS = Part("rhombus", [(0, -1), (1.5, 0), (0, 1), (-1.5, 0)])


def tilted_bar(degrees: float, lift: float) -> Pose:
    """The bar turned CCW about its lower-left corner on the table, raised by ``lift``."""
    t = math.radians(degrees)
    return Pose(-1.5 + 1.5 * math.cos(t), lift + 1.5 * math.sin(t), t)


# --- the tie principle -------------------------------------------------------------------


def test_more_contacts_win_when_both_fit_the_declared_noise():
    # tilted 0.08 degree on its left corner: balanced on the corner (A, no correction) and
    # resting flat (A1, a correction of under one noise bound) both fit; A1 wins
    frame = recognise(BAR, tilted_bar(0.08, 0.0), [TABLE])
    assert frame.state is State.A1 and len(frame.contacts) == 2
    assert frame.near == ()  # and nothing else is near


def test_equally_many_contacts_with_different_readings_are_refused():
    # a square 0.002 inch from two walls, one each side: resting on either fits, both
    # together cannot hold
    square = Part("square", [(0, 0), (1, 0), (1, 1), (0, 1)])
    gap = Fraction(1, 500)
    left = Part("left", [(-3, -1), (-gap, -1), (-gap, 3), (-3, 3)])
    right = Part("right", [(1 + gap, -1), (4, -1), (4, 3), (1 + gap, 3)])
    with pytest.raises(PlanningError, match="ambiguous"):
        recognise(square, Pose(0, 1.5, 0), [left, right])


# --- near readings: the reading real error beyond the declared noise could change ----------


def test_a_tilt_beyond_the_declared_noise_is_read_as_a_corner_and_flagged():
    # 0.3 degree with the default 0.1 degree declared: flat (A1) needs a correction
    # beyond the gate, so the bar reads as balanced on its corner -- never silently
    frame = recognise(BAR, tilted_bar(0.3, 0.0), [TABLE])
    assert frame.state is State.A
    assert [(r.state, r.contacts) for r in frame.near] == [(State.A1, 2)]
    assert NOISE_GATE < frame.near[0].cost <= NEAR_STATE_FACTOR * NOISE_GATE
    assert frame.near[0].describe().startswith("A1 with 2 contacts (touching table) fits with a")


def test_a_tilt_far_beyond_the_declared_noise_is_not_near():
    frame = recognise(BAR, tilted_bar(1.5, 0.0), [TABLE])
    assert frame.state is State.A and frame.near == ()


def test_fewer_contacts_are_never_a_near_reading():
    # resting flat: every A1 is near an A (a hair of tilt); only readings with at least
    # as many contacts count
    frame = recognise(BAR, Pose(0, 0.001, 0), [TABLE])
    assert frame.state is State.A1 and frame.near == ()


def test_a_free_frame_near_a_contact_is_flagged():
    # 0.03 inch above the table with 0.005 declared: free, but a resting reading is near
    frame = recognise(BAR, Pose(0, 0.03, 0), [TABLE])
    assert frame.state is State.S
    assert State.A1 in {r.state for r in frame.near}
    costs = [r.cost for r in frame.near]
    assert costs == sorted(costs) and NOISE_GATE < costs[0]


def test_too_many_nearby_contacts_are_flagged_as_unchecked(monkeypatch):
    from apo_sym.apo import recognition

    monkeypatch.setattr(recognition, "MAX_CONTACT_HYPOTHESES", 1)
    frame = recognise(BAR, tilted_bar(0.3, 0.0), [TABLE])
    assert frame.near[-1].state is None
    assert frame.near[-1].describe() == "too many nearby contacts to try every reading"


def three_part_copy(noise=None) -> dict:
    """The shipped example with part1's resting frame 0.009 inch and 0.244 degree off
    (a perturbed copy that real error beyond the declared noise gives)."""
    data = copy.deepcopy(RAW)
    if noise is not None:
        data["observation_noise"] = noise
    data["observations"][0]["frames"][1] = {"x": 2.0, "y": 1.384, "theta": 0.244}
    return data


def test_the_three_part_copy_reading_a_corner_is_flagged_and_strict_refuses_it():
    data = three_part_copy({"position": 0.005, "angle": 0.2})
    model = plan_scene(scene_from_data(data))
    frame = model.tasks[0].frames[1]
    assert frame.state is State.A  # the L-part tilted on one corner ...
    assert State.A1 in {r.state for r in frame.near}  # ... but never silently
    assert all(f.near == () for t in model.tasks[1:] for f in t.frames)
    with pytest.raises(PlanningError, match=r"^observations\[0\]\.frames\[1\]: read as A "):
        plan_scene(scene_from_data(data), strict=True)


def readings(model) -> list:
    """Per part the recognised states and the kind of every planned motion."""
    return [
        (
            t.storage.state,
            tuple(f.state for f in t.frames),
            tuple((s.source, s.target, type(s.motion).__name__) for s in t.steps),
        )
        for t in model.tasks
    ]


REFERENCE = readings(plan_scene(scene_from_data(RAW)))
unit = st.floats(min_value=-1, max_value=1, allow_nan=False)


@pytest.mark.slow
@settings(max_examples=6, deadline=None)  # each example plans the whole scene (~1 s)
@given(st.booleans(), st.lists(st.tuples(unit, unit, unit), min_size=9, max_size=9))
def test_real_error_up_to_three_times_the_noise_is_right_refused_or_flagged(declared, jitter):
    """Declared (0.005 inch, 0.2 degree) or the default (0.005 inch, 0.1 degree) kept:
    the files' own errors (up to 0.004 inch and 0.1 degree) plus the jitter stay within
    three times the noise, and every copy reads and moves as the original, is refused,
    or flags the key frame whose reading, or the motion decision, real error could have
    changed."""
    data = copy.deepcopy(RAW)
    angle = 0.2 if declared else 0.1
    if declared:
        data["observation_noise"] = {"position": 0.005, "angle": angle}
    poses = [p["storage"] for p in data["parts"]]
    poses += [f for o in data["observations"] for f in o["frames"]]
    for pose, (dx, dy, dt) in zip(poses, jitter, strict=True):
        pose["x"] += 0.011 * dx
        pose["y"] += 0.011 * dy
        pose["theta"] += (3 * angle - 0.1) * dt
    try:
        model = plan_scene(scene_from_data(data))
    except PlanningError:
        return
    flagged = any(f.near for t in model.tasks for f in (t.storage, *t.frames))
    flagged = flagged or any(t.near_motions for t in model.tasks)
    assert flagged or readings(model) == REFERENCE


# --- coincident contacts -----------------------------------------------------------------


def in_corner(degrees: float) -> Pose:
    """The rhombus turned by ``degrees`` with its vertex (1.5, 0) at the corner (4, 1)."""
    t = math.radians(degrees)
    return Pose(4 - 1.5 * math.cos(t), 1 - 1.5 * math.sin(t), t)


def test_a_vertex_in_a_concave_corner_is_state_b():
    frame = recognise(RHOMBUS, in_corner(-40), [BASE, POST])
    assert frame.state is State.B
    assert len(frame.contacts) == 2 and frame.contacts[0].point == frame.contacts[1].point
    assert {d.vertex_owner for d in frame.features} == {"object"}


def test_merge_coincident_keeps_the_corner_vertex_contacts():
    placed = RHOMBUS.placed(in_corner(-40))
    found = detect_contacts(placed, [BASE, POST], tolerance=1e-5)
    kept = merge_coincident(found, placed, [BASE, POST])
    assert len(found) > len(kept) == 2
    assert {d.edge_part for d in kept} == {"base", "post"}


def test_merge_coincident_keeps_an_environment_vertex_in_a_notch():
    # an acute fixture corner in the part's concave notch at (1, 1): the notch walls
    # (the part's edges) are the contacts, not the fixture's edges through its vertex
    notched = Part("notched", [(0, 0), (3, 0), (3, 1), (1, 1), (1, 2), (0, 2)])
    spike = Part("spike", [(1, 1), (2, 1.2), (1.2, 1.8)])
    placed = notched.placed(Pose(0, 0, 0))
    found = detect_contacts(placed, [spike], tolerance=1e-5)
    kept = merge_coincident(found, placed, [spike])
    assert {(d.vertex_owner, d.vertex_index) for d in kept} == {("environment", 0)}
    assert sorted(d.edge_index for d in kept) == [2, 3] and kept == found


def test_no_coincidence_keeps_every_contact():
    placed = BAR.placed(Pose(0, 0, 0))
    found = detect_contacts(placed, [TABLE], tolerance=1e-5)
    assert merge_coincident(found, placed, [TABLE]) == found
