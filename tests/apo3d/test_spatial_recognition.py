"""Spatial recognition: exact contacts and states of key frames, noise, refusals, ties."""

from __future__ import annotations

import copy
import math
from fractions import Fraction

import pytest
import yaml

from apo_sym.apo3d import spatial_scene_from_data
from apo_sym.apo3d.spatial_recognition import recognise_spatial, recognise_spatial_frame
from apo_sym.errors import PlanningError
from apo_sym.solids import SpatialPose, detect_contacts
from apo_sym.spatial import classify_by_double_description
from tests.support.paths import ROOT

EXAMPLE = ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml"
BASE = EXAMPLE.parent


def _data():
    return yaml.safe_load(EXAMPLE.read_text())


def _spec(data):
    return spatial_scene_from_data(data, "peg_in_hole_3d.yaml", BASE)


@pytest.fixture(scope="module")
def example_frames():
    return recognise_spatial(_spec(_data()))


def test_example_states(example_frames):
    got = [(f.part, f.label, f.state_name, len(f.contacts)) for f in example_frames]
    assert got == [
        ("peg", "storage", "A2", 4),
        ("lid", "storage", "A2", 4),
        ("peg", "frames[0]", "S", 0),
        ("peg", "frames[1]", "S", 0),
        ("peg", "frames[2]", "B3", 8),
        ("lid", "frames[0]", "S", 0),
        ("lid", "frames[1]", "B3", 10),  # no contacts on the block's inner (glued) faces
    ]
    assert not any(f.snapped for f in example_frames)


def test_each_state_matches_an_independent_exact_classification(example_frames):
    for f in example_frames:
        contacts = [d.contact for _, d in f.contacts]
        assert all(c.exact for c in contacts)
        assert classify_by_double_description(contacts).name == f.state_name


def test_contacts_are_exact_at_the_recognised_pose(example_frames):
    spec = _spec(_data())
    peg = spec.part("peg")
    final = example_frames[4]
    bodies = spec.work_table.bodies()
    again = [
        d for b in bodies.values() for d in detect_contacts(peg.solid.transformed(final.pose), b)
    ]
    assert {d.contact for d in again} == {d.contact for _, d in final.contacts}


def test_lid_seen_high_is_put_down_exactly(example_frames):
    lid = example_frames[-1]
    assert lid.pose.translation[2] == Fraction(30) / Fraction(254, 10)  # the block's top
    assert lid.correction == pytest.approx(0.02 / 25.4, rel=1e-6)


@pytest.mark.parametrize(
    ("offset_mm", "axis", "degrees"),
    [((0.02, -0.03, 0.01), (1, 2, 3), 0.07), ((-0.01, 0.04, -0.02), (-3, 1, 1), 0.09)],
)
def test_perturbed_within_the_noise_gives_the_exact_pose_and_state(
    example_frames, offset_mm, axis, degrees
):
    spec = _spec(_data())
    ideal = example_frames[4].pose
    noise = SpatialPose.from_axis_angle_float(
        axis, math.radians(degrees), [v / 25.4 for v in offset_mm], centre=ideal.translation
    )
    frame = recognise_spatial_frame(
        spec.part("peg").solid, noise.compose(ideal), _assembled(spec, 0), spec.observation_noise
    )
    got = frame.pose
    assert got.rotation == ideal.rotation  # flat on the floor, flush with the wall
    assert got.translation[0] == ideal.translation[0] and got.translation[2] == ideal.translation[2]
    assert frame.state_name == "B3" and len(frame.contacts) == 8
    assert 0 < frame.correction < 0.2 / 25.4


def _assembled(spec, count):
    bodies = dict(spec.work_table.bodies())
    for obs in spec.observations[:count]:
        bodies[obs.part] = spec.part(obs.part).placed(obs.final)
    return bodies


def test_lowered_into_the_table_beyond_the_noise_is_refused():
    data = _data()
    data["observations"][0]["frames"][2]["offset"] = [0, 0, -1]  # 1 mm into the table
    with pytest.raises(PlanningError, match=r"peg frames\[2\]: overlaps table by 1 mm"):
        recognise_spatial(_spec(data))


def test_raised_beyond_the_noise_loses_the_table_contact():
    data = _data()
    data["observations"][0]["frames"][2]["offset"] = [0, 0, 1]  # 1 mm up, against the wall
    frame = recognise_spatial(_spec(data))[4]
    assert {n for n, _ in frame.contacts} == {"block"} and frame.state_name != "B3"


def _slot(gap):
    """A unit cube on a plate between two walls ``1 + gap`` apart, seen centred."""
    walls = [
        {"name": "left", "box": {"size": [1, 4, 2], "corner": [0, 0, 0]}},
        {"name": "right", "box": {"size": [1, 4, 2], "corner": [2 + gap, 0, 0]}},
    ]
    data = {
        "format": "apo-sym-scene",
        "version": 1,
        "space": "3d",
        "observation_noise": {"position": 0.01, "angle": 0.01},
        "tables": {
            "parts_table": {
                "origin": [0, 0, 0],
                "solid": {"box": {"size": [9, 9, 1], "corner": [0, 0, -1]}},
            },
            "work_table": {
                "origin": [20, 0, 0],
                "fixtures": walls,
                "solid": {"box": {"size": [9, 9, 1], "corner": [0, 0, -1]}},
            },
        },
        "parts": [
            {
                "name": "cube",
                "box": {"size": [1, 1, 1], "corner": [-0.5, -0.5, 0]},
                "storage": {"x": 5, "y": 5, "rest_on": "table"},
            }
        ],
        "observations": [
            {"part": "cube", "frames": [{"x": 1.5 + gap / 2, "y": 2, "rest_on": "table"}]}
        ],
    }
    return spatial_scene_from_data(data)


def test_a_gap_the_noise_cannot_tell_is_refused_as_ambiguous():
    with pytest.raises(PlanningError, match=r"cube frames\[0\]: ambiguous: 2 contact hypotheses"):
        recognise_spatial(_slot(0.01))


def test_a_gap_the_noise_resolves_is_no_contact():
    frames = recognise_spatial(_slot(0.2))
    assert frames[-1].state_name == "A2" and {n for n, _ in frames[-1].contacts} == {"table"}


def test_a_snug_fit_prefers_both_walls():
    frames = recognise_spatial(_slot(0))
    assert {n for n, _ in frames[-1].contacts} == {"table", "left", "right"}


def test_one_frame_directly():
    spec = _spec(_data())
    peg = spec.part("peg")
    seen = SpatialPose(translation=(1, 1, 5))  # in the air above the table
    frame = recognise_spatial_frame(
        peg.solid, seen, spec.work_table.bodies(), spec.observation_noise, "frames[9]"
    )
    assert frame.label == "frames[9]" and frame.state_name == "S"


def test_free_frames_are_not_moved(example_frames):
    free = [f for f in example_frames if f.state_name == "S"]
    assert free and all(f.pose == f.observed and f.correction == 0 for f in free)


def test_input_is_not_changed():
    data = _data()
    before = copy.deepcopy(data)
    recognise_spatial(_spec(data))
    assert data == before


def test_tilted_poses_are_recognised_within_the_confirm_tolerance():
    from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE

    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["observations"][0]["frames"] = [
        {"x": 2, "y": 2, "rest_on": "plate", "rpy": [0, 30, 0]},  # on an edge
        {"x": 2, "y": 2, "rest_on": "plate", "rpy": [10, 25, 40], "offset": [0, 0, 0.003]},
    ]
    edge, corner = recognise_spatial(spatial_scene_from_data(data))[1:]
    assert (edge.state_name, [d.kind for _, d in edge.contacts]) == ("A1", ["edge-face"] * 2)
    assert (corner.state_name, [d.kind for _, d in corner.contacts]) == ("A", ["vertex-face"])
    assert edge.snapped and corner.snapped  # irrational rotations: rounded, then projected
    assert 0.003 <= corner.correction < 0.01  # the lowest corner put down, the rest turned a little
    for frame in (edge, corner):
        contacts = [d.contact for _, d in frame.contacts]
        assert classify_by_double_description(contacts).name == frame.state_name


def test_noise_reaching_beyond_the_part_itself_is_refused_with_its_cause():
    data = _data()
    data["observation_noise"] = {"position": 1000, "angle": 0.1}  # mm: a unit slip
    with pytest.raises(PlanningError, match="more than the part's own size"):
        recognise_spatial(_spec(data))
