"""Task recognition and instantiation on the paper's three-part example and on bad scenes."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from fractions import Fraction

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

from apo_sym import Contact, State, transition_graph
from apo_sym.apo import motions, taskmodel
from apo_sym.apo.motions import DEFAULT_APPROACH_DISTANCE
from apo_sym.apo.plan import plan_scene
from apo_sym.apo.recognition import (
    NOISE_GATE,
    KeyFrame,
    candidate_distance,
    contact_candidates,
    recognise,
)
from apo_sym.apo.report import PLAN_SCHEMA
from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, load_scene_file, scene_from_data
from apo_sym.apo.tables import table_fixtures
from apo_sym.apo.taskmodel import Basis, GlobalMove, Stage, Step
from apo_sym.apo.workspace import global_path
from apo_sym.core.freedom import Sense
from apo_sym.errors import InvalidGeometryError, PlanningError
from apo_sym.geometry.poses import Pose, rotate_about
from apo_sym.geometry.scene import Part

from ..support.paths import ROOT

EXAMPLE = ROOT / "examples" / "three_part_assembly.yaml"
SPEC = load_scene_file(EXAMPLE)
RAW = yaml.safe_load(EXAMPLE.read_text())


def shape(name: str) -> Part:
    return Part(name, SPEC.part(name).polygon)


def work_scene() -> list:
    """Recognised final key frames of the three parts, in order."""
    env = table_fixtures(SPEC.work_table)
    frames = []
    for obs in SPEC.observations:
        frame = recognise(shape(obs.part), obs.final.as_pose(), env)
        frames.append(frame)
        env = [*env, frame.part]
    return frames


def test_storage_states_are_a1():
    env = table_fixtures(SPEC.parts_table)
    states = [recognise(shape(p.name), p.storage.as_pose(), env).state for p in SPEC.parts]
    assert states == [State.A1, State.A1, State.A1]


def test_final_states_are_a1_a1_e():
    frames = work_scene()
    assert [f.state for f in frames] == [State.A1, State.A1, State.E]
    # part2 lies across both posts: four contacts, all with the same normal
    assert len(frames[1].contacts) == 4
    assert {c.normal for c in frames[1].contacts} == {(0, 1)}
    # fine localisation removed the observation error exactly where the contacts fix the pose
    e = frames[2].pose
    assert (e.x, e.y, e.cos, e.sin) == (6, 2, 1, 0)
    assert all(c.exact for f in frames for c in f.contacts)


def test_intermediate_key_frames_are_in_s():
    env = table_fixtures(SPEC.work_table)
    first = SPEC.observations[0].frames[0]
    assert recognise(shape("part1"), first.as_pose(), env).state is State.S


def test_candidates_include_both_vertex_owners():
    # A block corner of the base touching part1's bottom edge shows as an environment vertex.
    env = table_fixtures(SPEC.work_table)
    found = contact_candidates(shape("part1"), Pose(2.0, 1.375 + 0.005, 0.0), env, 0.02)
    assert {c.part_vertex for c in found} == {True}
    post = [Part("pin", [(0, 0), (0.5, 0), (0.25, 1)])]
    found = contact_candidates(shape("part1"), Pose(0.5, 1.375 + 0.004, 0.0), post, 0.02)
    assert [c.part_vertex for c in found] == [False]


def test_overlapping_parts_are_refused():
    env = table_fixtures(SPEC.work_table)
    with pytest.raises(PlanningError, match="part1 overlaps base"):
        recognise(shape("part1"), Pose(2.0, 1.0, 0.0), env, where="frame")


def test_contacts_that_cannot_all_hold_are_refused():
    # part3 slightly too big for a pocket: the four walls cannot all touch it.
    env = table_fixtures(SPEC.work_table)
    lid = [(4, Fraction("2.99")), (8, Fraction("2.99")), (8, Fraction("3.5")), (4, Fraction("3.5"))]
    env = [*env, Part("lid", lid)]
    with pytest.raises(PlanningError, match=r"contradict each other"):
        recognise(shape("part3"), Pose(6.0, 1.995, 0.0), env)


def with_final(index: int, **pose) -> dict:
    data = copy.deepcopy(RAW)
    data["observations"][index]["frames"][-1] = {"x": 0, "y": 0, "theta": 0} | pose
    return data


def test_a_final_pose_touching_nothing_is_refused():
    data = with_final(0, x=2, y=5, theta=0)
    with pytest.raises(
        PlanningError,
        match=r"observations\[0\]: the final pose of part1 "
        r"touches nothing \(no vertex within 0\.0\d+ inch",
    ):
        plan_scene(scene_from_data(data))


def test_a_final_pose_inside_another_part_is_refused():
    data = with_final(1, x=1.5, y=1.6, theta=0)  # part2 through part1
    with pytest.raises(
        PlanningError,
        match=r"observations\[1\]\.frames\[1\]: part2 "
        r"overlaps part1",
    ):
        plan_scene(scene_from_data(data))


def test_overlapping_storage_is_refused():
    data = copy.deepcopy(RAW)
    data["parts"][1]["storage"] = {"x": 3.0, "y": 3.25, "theta": 90}  # through part1
    with pytest.raises(PlanningError, match=r"parts\[\d\]\.storage: part\d overlaps part\d"):
        plan_scene(scene_from_data(data))


def test_global_path_goes_around_obstacles():
    wall = Polygon([(4, -3), (6, -3), (6, 3), (4, 3)])
    path = global_path((0, 0), (10, 0), [wall], 0.5)
    assert path[-1] == (10.0, 0.0)
    line = LineString([(0, 0), *path])
    assert line.distance(wall) >= 0.5 + 0.25 / 2 - 1e-9
    assert global_path((0, 0), (10, 0), [], 0.5) == ((10.0, 0.0),)


def test_global_path_errors():
    wall = Polygon([(4, -3), (6, -3), (6, 3), (4, 3)])
    with pytest.raises(PlanningError, match=r"the start .* is within"):
        global_path((4.5, 0), (10, 0), [wall], 0.5)
    ring = Polygon([(-5, -5), (5, -5), (5, 5), (-5, 5)], [[(-3, -3), (3, -3), (3, 3), (-3, 3)]])
    with pytest.raises(PlanningError, match="no collision-free path"):
        global_path((0, 0), (10, 0), [ring], 0.5)


def test_observation_tolerance_is_a_few_hundredths():
    # the candidate distance follows the noise model and the part's size
    for p in SPEC.parts:
        tolerance = candidate_distance(shape(p.name), SPEC.observation_noise)
        assert 0 < tolerance <= 0.05
        assert math.isfinite(tolerance)
    assert 1 < NOISE_GATE < 3


# --- the whole example ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def model():
    return plan_scene(SPEC)


def summary(m) -> list:
    """The task model's structure: per part its states, and per step stage, states, label."""
    return [
        (
            t.part.name,
            t.storage.state,
            tuple(f.state for f in t.frames),
            tuple((s.stage, s.source, s.target, s.label, type(s.motion).__name__) for s in t.steps),
        )
        for t in m.tasks
    ]


def test_task_model_of_the_example(model):
    translate = [
        ("disassembly", State.A1, State.S, "T4", "Translation"),
        ("global", State.S, State.S, "move", "GlobalMove"),
        ("assembly", State.S, State.A1, "T4", "Translation"),
    ]
    rotate = [*translate[:2], ("assembly", State.S, State.E, "R6", "Rotation")]
    assert summary(model) == [
        ("part1", State.A1, (State.S, State.A1), tuple(translate)),
        ("part2", State.A1, (State.S, State.A1), tuple(translate)),
        ("part3", State.A1, (State.S, State.E), tuple(rotate)),
    ]


def test_translations_follow_the_contact_normal(model):
    detach, _, touch = model.tasks[0].steps
    assert detach.macro == "translate to detach" and touch.macro == "translate to touch"
    assert detach.motion.direction == pytest.approx((0, 1)) and detach.motion.distance == 0.5
    assert touch.motion.direction == pytest.approx((0, -1))
    # the distance comes from the observed S key frame above the base (y 2.40 -> 1.375)
    assert touch.motion.distance == pytest.approx(2.40 - 1.375)
    # localised as the most likely pose under the noise model: the observed 0.1 degree
    # tilt is undone about the part frame's origin, whose x (2.003) is kept
    assert tuple(touch.end) == pytest.approx((24 + 2.003, 2 + 1.375, 0), abs=1e-6)


def test_rotation_angle_from_the_last_two_observations(model):
    step = model.tasks[2].steps[-1]
    rotation = step.motion
    assert rotation.sense is Sense.CCW
    assert math.degrees(rotation.angle) == pytest.approx(20.0, abs=1e-4)
    # state E allows the rotation about one centre only: the observed one (off by the
    # observation error) is replaced by that feasible centre, in the robot frame
    assert step.centre_source == "feasible-area centre"
    assert rotation.centre == pytest.approx((24 + 6, 2 + 2))
    assert tuple(step.end) == pytest.approx((30, 4, 0), abs=1e-7)


def test_grasp_that_would_hit_the_shelf_is_skipped(model):
    assert (model.tasks[0].grasp.x, model.tasks[0].grasp.y) == (0.5, 0)
    assert model.tasks[1].grasp == SPEC.part("part2").grasps[0]


def test_global_move_avoids_the_column(model):
    column = Polygon([(19.5, 0), (22.5, 0), (22.5, 7), (19.5, 7)])
    for task in model.tasks:
        move = task.steps[1]
        assert move.start == task.steps[0].end
        assert move.end == task.steps[2].start
        start = (move.start.x, move.start.y)
        assert LineString([start, *move.motion.waypoints]).distance(column) > 1.0


def block_scene(first_frame: tuple[float, float, float]) -> dict:
    """A square block rotated 20 degrees, resting on one corner on the base (state A)."""
    data = copy.deepcopy(RAW)
    data["parts"] = [
        {
            "name": "block",
            "polygon": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
            "grasps": [{"x": 0, "y": 0}],
            "storage": {"x": 2, "y": 1.5, "theta": 0},
        }
    ]
    final = (10.0, 1.0 + 0.5 * (math.sin(math.radians(20)) + math.cos(math.radians(20))), 20.0)
    frames = [first_frame, final] if first_frame else [final]
    data["observations"] = [
        {"part": "block", "frames": [{"x": x, "y": y, "theta": t} for x, y, t in frames]}
    ]
    return data


def test_rotation_is_chosen_only_when_observed():
    final = block_scene(())["observations"][0]["frames"][-1]
    fx, fy = final["x"], final["y"]
    # observed: a 10 degree CCW turn about a centre above the block
    centre = (10.0, fy + 1.0)
    x, y, t = rotate_about(Pose(fx, fy, math.radians(20)), centre, math.radians(-10))
    rotated = plan_scene(scene_from_data(block_scene((x, y, math.degrees(t)))))
    step = rotated.tasks[0].steps[-1]
    assert (step.source, step.target, step.label, step.macro) == (
        State.S,
        State.A,
        "R1",
        "rotate to touch",
    )
    assert step.centre_source == "observed"
    assert step.motion.centre == pytest.approx((24 + centre[0], 2 + centre[1]), abs=1e-6)
    assert math.degrees(step.motion.angle) == pytest.approx(10, abs=1e-6)
    # observed: a straight approach from above -- the same transition by translation
    lifted = plan_scene(scene_from_data(block_scene((fx, fy + 0.5, 20.0))))
    step = lifted.tasks[0].steps[-1]
    assert (step.label, step.macro) == ("T1", "translate to touch")
    assert step.motion.distance == pytest.approx(0.5)
    # not observed at all: translation, by the default distance
    plain = plan_scene(scene_from_data(block_scene(())))
    assert plain.tasks[0].steps[-1].motion.distance == float(DEFAULT_APPROACH_DISTANCE)


def test_a_rotation_without_an_observation_is_refused():
    data = copy.deepcopy(RAW)
    data["observations"][2]["frames"] = data["observations"][2]["frames"][-1:]
    with pytest.raises(
        PlanningError,
        match=r"observations\[2\]: reaching E needs a "
        r"rotation whose angle only an intermediate observation can give",
    ):
        plan_scene(scene_from_data(data))


noise = st.floats(min_value=-1, max_value=1, allow_nan=False)


@settings(max_examples=12, deadline=None)  # each example plans the whole scene (~0.7 s)
@given(st.lists(st.tuples(noise, noise, noise), min_size=9, max_size=9))
def test_small_observation_noise_gives_the_same_task_model(model, jitter):
    """Up to 0.004 inch and 0.05 degree on every observed and stored pose.

    The jitter comes on top of the example's own observation errors (up to 0.1
    degree), so the scene declares the sum as its noise model: recognition reads a
    pose only within the declared noise (beyond it, a tilted part is one on a corner).
    """
    data = copy.deepcopy(RAW)
    data["observation_noise"] = {"position": 0.01, "angle": 0.2}
    poses = [p["storage"] for p in data["parts"]]
    poses += [f for o in data["observations"] for f in o["frames"]]
    for pose, (dx, dy, dt) in zip(poses, jitter, strict=True):
        pose["x"] += 0.004 * dx
        pose["y"] += 0.004 * dy
        pose["theta"] += 0.05 * dt
    noisy = plan_scene(scene_from_data(data))
    assert summary(noisy) == summary(model)
    rotation = noisy.tasks[2].steps[-1].motion
    assert rotation.centre == pytest.approx((30, 4))
    assert math.degrees(rotation.angle) == pytest.approx(20.0, abs=0.1)


# --- error paths of instantiation ----------------------------------------------------------


def minimal(**storage_fixtures) -> dict:
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["tables"]["parts_table"]["fixtures"] += [
        {"name": k, "polygon": v} for k, v in storage_fixtures.items()
    ]
    return data


def test_storage_that_needs_several_motions_is_refused():
    data = minimal(
        wall_a=[[1, 1.5], [2, 1.5], [2, 3], [1, 3]], wall_b=[[4, 1.5], [5, 1.5], [5, 3], [4, 3]]
    )
    data["parts"][0]["storage"] = {"x": 3, "y": 2.25, "theta": 0}  # in a slot: state C1
    with pytest.raises(
        PlanningError,
        match=r"taking the part out of its storage state "
        r"C1 needs C1->A1 T7, A1->S T4; only a single translation",
    ):
        plan_scene(scene_from_data(data))


def test_missing_edges_name_the_path():
    with pytest.raises(
        PlanningError,
        match=r"no edge S -> B1 \(the path goes through "
        r"S -> A -> B1\)",
    ):
        taskmodel._edge(transition_graph(), State.S, State.B1, False, "here")
    with pytest.raises(PlanningError, match=r"no edge S -> F \(the path does not exist"):
        taskmodel._edge(transition_graph(), State.S, State.F, False, "here")


def pinched() -> KeyFrame:
    """A plate pinched between two pins on one vertical line (state C)."""
    f = Fraction
    pins = [
        Part("pin_a", [(f(5, 2), f(6, 5)), (f(7, 2), f(6, 5)), (3, f(3, 2))]),
        Part("pin_b", [(3, f(5, 2)), (f(7, 2), f(14, 5)), (f(5, 2), f(14, 5))]),
    ]
    plate = Part("plate", [(-1, -0.5), (1, -0.5), (1, 0.5), (-1, 0.5)])
    return recognise(plate, Pose(3.0, 2.0, 0.0), pins)


def test_environment_must_be_exact():
    with pytest.raises(InvalidGeometryError, match=r"environment parts must be exact.*pin are"):
        recognise(shape("part1"), Pose(0.0, 0.0, 0.0), [Part("pin", [(0.5, 0), (1, 0), (1, 1)])])


def test_opposite_normals_give_no_detaching_translation():
    frame = pinched()
    assert frame.state is State.C
    with pytest.raises(
        PlanningError,
        match="no translation along the contact normals detaches the part from state C",
    ):
        motions._detach_or_refuse(frame, "here")


def test_an_infeasible_observed_rotation_is_refused():
    # Contacts on parallel lines with opposite normals allow CW rotations only
    # (freedom's Figure 10 example): a CW turn into them would need a CCW one to undo it.
    frame = dataclasses.replace(
        pinched(),
        contacts=(Contact((0, 0), (0, 1)), Contact((1, 1), (0, -1))),
        localised=Pose(0.0, 0.0, 0.0),
    )
    before = dataclasses.replace(frame, localised=Pose(0.0, 0.0, 0.2))
    with pytest.raises(
        PlanningError,
        match="show a CW rotation into state C, but no such rotation is feasible",
    ):
        motions._rotation(before, frame, "here")


# --- the step's stage and basis ------------------------------------------------------------


def test_stage_and_basis_values_are_the_names_in_the_output():
    assert [s.value for s in Stage] == ["disassembly", "global", "assembly"]
    assert [b.value for b in Basis] == ["graph", "graph (reversed)", "observed"]
    assert Stage.ASSEMBLY == "assembly" and Basis.GRAPH_REVERSED == "graph (reversed)"
    assert f"{Stage.GLOBAL:<8}|" == "global  |" and str(Basis.OBSERVED) == "observed"
    assert json.dumps([Stage.DISASSEMBLY, Basis.GRAPH]) == '["disassembly", "graph"]'
    transition = PLAN_SCHEMA["properties"]["parts"]["items"]["properties"]["transitions"]
    fields = transition["items"]["properties"]
    assert fields["stage"]["enum"] == [s.value for s in Stage]
    assert fields["basis"]["enum"] == [b.value for b in Basis]


def step_fields(**changes):
    fields = {
        "stage": Stage.GLOBAL,
        "source": State.S,
        "target": State.S,
        "label": "move",
        "macro": "global move",
        "motion": GlobalMove(()),
        "start": Pose(),
        "end": Pose(),
    }
    return fields | changes


def test_a_step_is_built_with_keywords():
    step = Step(**step_fields())
    assert (step.stage, step.basis, step.centre_source, step.executed_centre) == (
        Stage.GLOBAL,
        Basis.GRAPH,
        None,
        None,
    )
    with pytest.raises(TypeError):
        Step(*step_fields().values())


def test_a_step_takes_stage_and_basis_by_value_and_refuses_others():
    step = Step(**step_fields(stage="assembly", basis="graph (reversed)"))
    assert step.stage is Stage.ASSEMBLY and step.basis is Basis.GRAPH_REVERSED
    with pytest.raises(ValueError, match="'lifting' is not a valid Stage"):
        Step(**step_fields(stage="lifting"))
    with pytest.raises(ValueError, match="'guessed' is not a valid Basis"):
        Step(**step_fields(basis="guessed"))


def test_planned_steps_carry_the_enums(model):
    steps = [s for t in model.tasks for s in t.steps]
    assert {type(s.stage) for s in steps} == {Stage} and {type(s.basis) for s in steps} == {Basis}
    assert [s.stage for s in model.tasks[0].steps] == [
        Stage.DISASSEMBLY,
        Stage.GLOBAL,
        Stage.ASSEMBLY,
    ]


def fenced(wall_top: float = 4) -> dict:
    """The minimal scene with a wall on the work table between two free key frames."""
    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    wall = [[5, 0.5], [5.5, 0.5], [5.5, wall_top], [5, wall_top]]
    data["tables"]["work_table"]["fixtures"].append({"name": "wall", "polygon": wall})
    data["observations"][0]["frames"] = [
        {"x": 2, "y": 2, "theta": 0},  # free, left of the wall
        {"x": 8, "y": 2, "theta": 0},  # free, right of it
        {"x": 8, "y": 1, "theta": 0},  # on the base
    ]
    return data


def test_a_blocked_path_between_free_frames_is_lifted_over_and_checked():
    from apo_sym.apo.execution import check_plan
    from apo_sym.apo.plan import LIFT_MACRO
    from apo_sym.apo.program import build_program

    model = plan_scene(scene_from_data(fenced()))
    steps = model.tasks[0].steps
    lift = steps[2]
    assert (lift.stage, lift.label, lift.macro, lift.basis) == (
        Stage.ASSEMBLY, "lift", LIFT_MACRO, Basis.OBSERVED
    )  # fmt: skip
    assert isinstance(lift.motion, GlobalMove) and lift.motion.waypoints[-1] == (28.0, 2.0)
    program = build_program(model)
    ops = [(c.op, c.args[2] if len(c.args) > 2 else None) for c in program.sections[2].commands]
    # down to the first frame, up, across at the safe height, turn, down, into contact
    assert ops[:5] == [("APPROACHS", 1), ("APPROACHS", 3), ("MOVES", 3), ("ROTATES", 3),
                       ("APPROACHS", 1)]  # fmt: skip
    report = check_plan(model, program)
    assert report.final_states == {"block": State.A1}


def test_a_clear_path_between_free_frames_stays_a_translation():
    data = fenced(wall_top=1)  # a low wall: the frames at y = 2 pass over it in the plane
    data["tables"]["work_table"]["fixtures"][-1]["polygon"] = [
        [5, 0.5], [5.5, 0.5], [5.5, 1], [5, 1]
    ]  # fmt: skip
    steps = plan_scene(scene_from_data(data)).tasks[0].steps
    assert [s.label for s in steps] == ["T4", "move", "obs", "T4"]
