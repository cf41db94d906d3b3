"""The 3-D planner: every spatial example plans and passes the exact check; attack
variants of peg_in_hole_3d (built here from its YAML) are refused or flagged."""

from __future__ import annotations

import copy
import functools
import json
from decimal import Decimal
from fractions import Fraction

import jsonschema
import pytest
import yaml

from apo_sym.apo3d import (
    SPATIAL_GRAPH_FILE,
    SpatialBasis,
    check_spatial_plan,
    motion_between,
    plan_spatial_scene,
    plan_spatial_task_model,
    spatial_scene_from_data,
    spatial_skipped,
    spatial_skipped_outcome,
)
from apo_sym.apo3d.spatial_report import (
    SPATIAL_PLAN_SCHEMA,
    spatial_plan_lines,
    spatial_plan_report,
)
from apo_sym.errors import ApoSymError, PlanningError, VerificationError
from apo_sym.robot.program import Program, Section
from apo_sym.solids import SpatialPose, translation_is_free
from apo_sym.spatial import classify_by_double_description
from tests.support.paths import ROOT

EXAMPLES = sorted((ROOT / "examples" / "spatial").glob("*.yaml"))
EXAMPLE = ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml"


def _data():
    return yaml.safe_load(EXAMPLE.read_text())


def _peg_only():
    """The example with the peg alone (the attacks are on it: faster, same geometry)."""
    data = _data()
    data["parts"] = [p for p in data["parts"] if p["name"] == "peg"]
    data["observations"] = [o for o in data["observations"] if o["part"] == "peg"]
    return data


def _spec(data):
    return spatial_scene_from_data(data, "peg_in_hole_3d.yaml", EXAMPLE.parent)


@functools.cache
def _planned(path):
    from apo_sym.apo3d import load_spatial_scene_file

    return plan_spatial_scene(load_spatial_scene_file(path))


# --- the examples ------------------------------------------------------------------------


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_every_spatial_example_plans_and_passes_the_check(path):
    plan = _planned(path)
    assert plan.execution is not None
    assert plan.execution.final_states == {
        t.part.name: t.final.state_name for t in plan.model.tasks
    }
    assert plan.execution.worst_penetration <= plan.execution.allowed_penetration
    data = spatial_plan_report(plan.model.scene, plan=plan, file=path.name)
    jsonschema.validate(data, SPATIAL_PLAN_SCHEMA)
    assert data["space"] == "3d" and data["check"]["verdict"] == "passed"


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_every_spatial_example_moves_along_derived_transitions_only(path):
    """What ``--strict`` asks of a plan: every state change is an edge of the spatial
    graph (either way) or an outcome the derivation executed and M4 skipped."""
    from apo_sym.apo3d import SpatialBasis

    flagged = [
        (t.part.name, s.source, s.target)
        for t in _planned(path).model.tasks
        for s in t.steps
        if not s.in_graph and s.basis is not SpatialBasis.DERIVED_NOT_GRADUAL
    ]
    assert flagged == []


def test_peg_in_hole_plan_is_the_observed_one():
    plan = _planned(EXAMPLE)
    peg, lid = plan.model.tasks
    assert [f.state_name for f in peg.frames] == ["S", "S", "B3"]
    assert [(s.stage.value, s.source, s.target) for s in peg.steps] == [
        ("disassembly", "A2", "S"), ("global", "S", "S"),
        ("assembly", "S", "S"), ("assembly", "S", "B3"),
    ]  # fmt: skip
    # each assembly motion maps one localised key frame onto the next, exactly
    table = plan.model.scene.work_table
    shift = SpatialPose(translation=table.origin)
    for step, a, b in zip(peg.steps[2:], peg.frames, peg.frames[1:], strict=False):
        assert step.start == shift.compose(a.pose) and step.end == shift.compose(b.pose)
        assert step.motion.end == step.end
    # S -> B3 in one observed move is not an edge of the derived graph, but the
    # committed certificate derived and executed it (skipped by M4): shown so, guarded
    last = peg.steps[-1]
    derived = spatial_skipped_outcome(spatial_skipped(), "S", "B3", "T") is not None
    basis = "derived, not gradual" if derived else "observed"
    assert not last.in_graph and last.basis.value == basis and last.mode == "guarded"
    assert lid.steps[-1].target == "B3"


def test_recognised_states_match_an_independent_classification():
    plan = _planned(EXAMPLE)
    for task in plan.model.tasks:
        for frame in (task.storage, *task.frames):
            contacts = [d.contact for _, d in frame.contacts]
            assert classify_by_double_description(contacts).name == frame.state_name


def _certificate(tmp_path, skipped, name="graph.json"):
    """The committed certificate without S -> B3 translations, *skipped* its M4 list
    (a new *name* per content: the planner reads each file once)."""
    data = json.loads(SPATIAL_GRAPH_FILE.read_text())
    data["transitions"] = [
        t
        for t in data["transitions"]
        if (t["source"], t["target"], t["motion"]) != ("S", "B3", "T")
    ]
    data["skipped"] = skipped
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


def test_strict_refuses_a_transition_outside_the_graph(tmp_path):
    graph = _certificate(tmp_path, [])
    with pytest.raises(PlanningError, match=r"frames\[2\].*not an edge.*strict"):
        plan_spatial_task_model(_spec(_peg_only()), strict=True, graph=graph)
    last = plan_spatial_task_model(_spec(_peg_only()), graph=graph).tasks[0].steps[-1]
    assert (last.basis.value, last.label, last.in_graph) == ("observed", "obs", False)


def test_a_derived_outcome_skipped_by_m4_is_its_own_basis_and_strict_accepts_it(tmp_path):
    # the certificate's skipped list runs in the disassembly direction: B3 -> S
    skipped = [{"from": "B3", "to": "S", "motion": "T", "kind": "detach", "witness_scene": "B3"}]
    graph = _certificate(tmp_path, skipped)
    model = plan_spatial_task_model(_spec(_peg_only()), strict=True, graph=graph)
    last = model.tasks[0].steps[-1]
    assert (last.source, last.target, last.label) == ("S", "B3", "drv")
    assert last.basis is SpatialBasis.DERIVED_NOT_GRADUAL and not last.in_graph
    plan = plan_spatial_scene(_spec(_peg_only()), strict=True, graph=graph, check=False)
    text = "\n".join(spatial_plan_lines(plan, "peg.yaml"))
    assert "derived, not gradual" in text and "not an edge" not in text
    data = spatial_plan_report(plan.model.scene, plan=plan, checked=False)
    jsonschema.validate(data, SPATIAL_PLAN_SCHEMA)
    assert data["parts"][0]["transitions"][-1]["basis"] == "derived, not gradual"
    # a skipped outcome of the other kind, or between other states, is not it
    for k, other in enumerate(
        (
            {"from": "B3", "to": "S", "motion": "R", "kind": "screw"},
            {"from": "B2", "to": "S", "motion": "T", "kind": "detach"},
        )
    ):
        graph = _certificate(tmp_path, [other], f"other-{k}.json")
        with pytest.raises(PlanningError, match="not an edge"):
            plan_spatial_task_model(_spec(_peg_only()), strict=True, graph=graph)


# --- motions -------------------------------------------------------------------------------


def test_a_screw_is_recovered_exactly_and_swept():
    a = SpatialPose(translation=(2, 0, 0))
    b = SpatialPose.from_quaternion(2, 0, 1, 0, translation=(3, 1, 2))
    m = motion_between(a, b)
    assert m.kind == "screw" and m.screw.pose().compose(a) == b


def test_half_turn_needs_an_intermediate_frame():
    with pytest.raises(PlanningError, match="180 degrees"):
        motion_between(SpatialPose(), SpatialPose.from_quaternion(0, 0, 0, 1))


# --- attacks ------------------------------------------------------------------------------


def _final(data):
    return data["observations"][0]["frames"][-1]


def test_final_pose_lowered_into_its_support_is_refused():
    data = _peg_only()
    _final(data)["offset"] = [0, 0, -1]
    with pytest.raises(
        PlanningError,
        match=r"^peg_in_hole_3d.yaml: observations\[0\].frames\[2\]: peg: overlaps table",
    ):
        plan_spatial_task_model(_spec(data))


def test_final_pose_raised_into_the_air_is_refused():
    data = _peg_only()
    _final(data)["offset"] = [0, 0, 1]  # still against the wall, 1 mm above the table
    with pytest.raises(PlanningError, match=r"frames\[2\].*not supported"):
        plan_spatial_task_model(_spec(data))


def test_a_motion_through_a_fixture_is_refused():
    data = _peg_only()
    frames = data["observations"][0]["frames"]
    frames.insert(1, {"x": 60, "y": 140, "z": 26})  # beside the block: the next move cuts it
    spec = _spec(data)
    with pytest.raises(PlanningError, match=r"frames\[1\]: peg: .* runs into work_table.block"):
        plan_spatial_task_model(spec)
    # independently: that straight translation does penetrate the block
    frame = spec.observations[0].frames
    peg = spec.part("peg").solid.transformed(frame[0].pose)
    delta = [
        b - a for a, b in zip(frame[0].pose.translation, frame[1].pose.translation, strict=True)
    ]
    block = spec.work_table.bodies()["block"]
    length = sum(x * x for x in delta) ** 0.5
    assert not translation_is_free(peg, block, delta, length)


def test_noise_above_the_declared_bound_is_refused_or_flagged():
    data = _peg_only()
    _final(data)["rpy"] = [1, 0, 0]  # a 1 degree error against the declared 0.1 degree
    try:
        model = plan_spatial_task_model(_spec(data))
    except PlanningError:
        return  # refused
    near = model.tasks[0].near
    assert near, "a reading 1 degree off must be flagged"
    assert any("frames[2]" in k for k in near)
    with pytest.raises(PlanningError, match="strict"):
        plan_spatial_task_model(_spec(data), strict=True)


@pytest.mark.parametrize(("lift", "flagged"), [(0.2, True), (0.04, False)])
def test_a_correction_beyond_the_declared_noise_is_flagged_and_strict_refuses_it(lift, flagged):
    data = _peg_only()
    _final(data)["offset"] = [0, 0, lift]  # above the table, against the declared 0.05 mm
    model = plan_spatial_task_model(_spec(data))
    near = model.tasks[0].near.get("observations[0].frames[2]", ())
    beyond = [t for t in near if "more than the declared observation_noise" in t]
    assert bool(beyond) is flagged
    assert model.tasks[0].frames[-1].state_name == "B3"
    if flagged:
        assert beyond[0].startswith("localisation moved it by 0.2 mm")
        with pytest.raises(PlanningError, match=r"frames\[2\]: peg read as B3, but .*\(strict\)"):
            plan_spatial_task_model(_spec(data), strict=True)
    else:
        plan_spatial_task_model(_spec(data), strict=True)


def test_a_tilt_above_the_noise_is_flagged_for_its_cause_not_refused_for_rounding():
    data = _peg_only()
    _final(data)["rpy"] = [1, 0, 0]  # 1 degree against 0.1: an irrational rotation, rounded
    plan = plan_spatial_scene(_spec(data))  # the rounding's overlap is proved within allowance
    near = plan.model.tasks[0].near["observations[0].frames[2]"]
    assert any("face-face contact with table" in t for t in near)
    assert plan.execution.final_states == {"peg": plan.model.tasks[0].frames[-1].state_name}
    with pytest.raises(PlanningError, match=r"face-face contact with table .*\(strict\)"):
        plan_spatial_task_model(_spec(data), strict=True)
    # an allowance below the rounding cannot be proved: refused, saying so
    data["robot"] = {"max_penetration": 1e-12}
    with pytest.raises(PlanningError, match=r"at a localised key frame .* not proved within "
                       r"robot.max_penetration \(1e-12 mm\)"):  # fmt: skip
        plan_spatial_task_model(_spec(data))


def test_the_detach_distance_is_the_scenes_or_half_an_inch():
    data = _peg_only()
    detach = plan_spatial_task_model(_spec(data)).tasks[0].steps[0]
    assert detach.motion.vector == (0, 0, Fraction(1, 2))  # DETACH_DISTANCE, 12.70 mm
    data["robot"] = {"detach_distance": 25}  # mm
    detach = plan_spatial_task_model(_spec(data)).tasks[0].steps[0]
    assert detach.stage.name == "DISASSEMBLY"
    assert detach.motion.vector == (0, 0, Fraction(25) / Fraction("25.4"))


def test_position_noise_above_the_bound_into_the_wall_is_refused():
    data = _peg_only()
    _final(data)["offset"] = [-0.5, 0, 0]  # 0.5 mm into the wall, the noise is 0.05 mm
    with pytest.raises(PlanningError, match="overlaps block"):
        plan_spatial_task_model(_spec(data))


# --- the check -------------------------------------------------------------------------------


def test_the_check_refuses_a_program_that_stops_short():
    plan = _planned(EXAMPLE)
    sections = list(plan.program.sections)
    last = sections[-1]
    sections[-1] = Section(last.title, last.part, last.commands[-2:])  # no final motion
    with pytest.raises(VerificationError, match="does not assemble lid"):
        check_spatial_plan(plan.model, Program(plan.program.arm, tuple(sections)))


def test_the_check_refuses_a_descent_into_the_table():
    plan = _planned(EXAMPLE)
    sections = list(plan.program.sections)
    cmds = list(sections[2].commands)  # the peg's assembly
    c = cmds[1]  # its guarded move onto the table, against the wall
    args = list(c.args)
    args[2] -= Decimal("0.1")  # a tenth of an inch lower
    cmds[1] = type(c)(c.op, c.arm, tuple(args), c.mode)
    sections[2] = Section(sections[2].title, sections[2].part, tuple(cmds))
    refusal = r"program command \d+: peg penetrates work_table.table by [0-9.]+ mm"
    with pytest.raises(VerificationError, match=refusal):
        check_spatial_plan(plan.model, Program(plan.program.arm, tuple(sections)))


def test_a_copy_of_the_scene_plans_alike():
    a = _spec(_data())
    b = _spec(copy.deepcopy(_data()))
    assert a == b


def test_a_block_tipped_over_its_edge_is_one_exact_screw_and_passes_the_check():
    from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE

    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["tables"]["work_table"]["fixtures"] = []
    data["parts"][0]["box"] = {"size": [1, 1, 2]}
    data["observations"][0]["frames"] = [
        {"x": 2, "y": 2, "z": 3},
        {"x": 2, "y": 2, "rest_on": "table"},
        {"x": 3.5, "y": 2, "rpy": [0, 90, 0], "rest_on": "table"},  # tipped over x = 2.5
    ]
    plan = plan_spatial_scene(spatial_scene_from_data(data))
    tip = plan.model.tasks[0].steps[-1]
    screw = tip.motion.screw
    assert tip.motion.kind == "screw" and round(abs(tip.motion.angle_degrees), 9) == 90
    # the axis is the bottom edge x = 2.5 (robot frame: + the work table's x = 20), z = 0
    assert screw.axis_point[0] == Fraction(45, 2) and screw.axis_point[2] == 0
    assert screw.axis_direction[0] == screw.axis_direction[2] == 0 and screw.advance == 0
    assert screw.pose().compose(tip.start) == tip.end
    # A2 -> A2 with other contacts: through states no key frame shows, flagged
    assert not tip.in_graph and tip.mode == "guarded"
    assert plan.execution.final_states == {"block": "A2"}


def test_a_turn_in_place_that_cuts_the_table_is_refused_with_where():
    from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE

    data = copy.deepcopy(EXAMPLE_SPATIAL_SCENE)
    data["tables"]["work_table"]["fixtures"] = []
    data["parts"][0]["box"] = {"size": [1, 1, 2]}
    data["observations"][0]["frames"] = [
        {"x": 2, "y": 2, "z": 3},
        {"x": 2, "y": 2, "rest_on": "table"},
        {"x": 2, "y": 2, "rpy": [0, 90, 0], "rest_on": "table"},  # laid down where it stood
    ]
    spec = spatial_scene_from_data(data)
    with pytest.raises(PlanningError, match=r"frames\[2\]: block: .*screw.* runs into "
                       r"work_table.table \d+% of the way"):  # fmt: skip
        plan_spatial_task_model(spec)


@pytest.mark.parametrize(
    "change",
    [
        {"offset": [0.12, 0, 0]},  # away from the wall, 2.4 times the 0.05 mm noise
        {"offset": [0, 0.15, 0.1]},
        {"rpy": [0.3, 0, 0]},  # three times the 0.1 degree noise
        {"rpy": [0, 0, 0.3]},
        {"rpy": [0, -0.25, 0.2]},  # (refused: the snapped pose no longer touches the wall)
    ],
    ids=["x", "yz", "roll", "yaw", "pitch-yaw"],
)
def test_errors_up_to_three_times_the_noise_never_change_the_reading_silently(change):
    data = _peg_only()
    _final(data).update(change)
    try:
        model = plan_spatial_task_model(_spec(data))
    except ApoSymError:
        return  # refused (the scene's placement rule, or the planner)
    task = model.tasks[0]
    assert task.final.state_name == "B3" or any("frames[2]" in k for k in task.near)


def _slide_and_back():
    """box_into_corner_3d's box alone: down, slid back to the wall, and slid away again."""
    data = yaml.safe_load((ROOT / "examples" / "spatial" / "box_into_corner_3d.yaml").read_text())
    data["parts"], data["observations"] = data["parts"][:1], data["observations"][:1]
    frames = data["observations"][0]["frames"]
    frames[3] = {"x": 7, "y": 5, "rest_on": "table"}  # away from the wall again
    return spatial_scene_from_data(data, "slide.yaml")


def test_a_slide_and_the_slide_back_are_flagged_once_each(tmp_path):
    data = json.loads(SPATIAL_GRAPH_FILE.read_text())
    pairs = {("A2", "B3"), ("B3", "A2")}
    data["transitions"] = [t for t in data["transitions"]
                           if (t["source"], t["target"]) not in pairs]  # fmt: skip
    data["skipped"] = [s for s in data["skipped"] if (s["from"], s["to"]) not in pairs]
    for name, skipped in (("none", []), ("one", [{"from": "B3", "to": "A2", "motion": "T",
                                                  "kind": "detach"}])):  # fmt: skip
        graph = tmp_path / f"{name}.json"
        graph.write_text(json.dumps({**data, "skipped": data["skipped"] + skipped}))
        plan = plan_spatial_scene(_slide_and_back(), graph=graph, check=False)
        steps = plan.model.tasks[0].steps[-2:]
        assert [(s.source, s.target) for s in steps] == [("A2", "B3"), ("B3", "A2")]
        lines = spatial_plan_lines(plan, "slide.yaml")
        flag = "not an edge" if name == "none" else "derived, not gradual"
        flagged = [line for line in lines if flag in line]
        # one line, one flag per observed motion: the slide and the slide back
        assert len(flagged) == 2 and all(line.count(flag) == 1 for line in flagged)
        assert not any("warning" in line for line in lines)
