"""Programs run in MuJoCo: every example succeeds, a refused program fails where the
kinematic check says, the snug insertion needs its feedback, and runs repeat exactly."""

from __future__ import annotations

import dataclasses

import jsonschema
import pytest

from apo_sym import VerificationError
from apo_sym.apo.execution import check_plan
from apo_sym.apo.program import build_program
from apo_sym.physics import PHYSICS_SCHEMA, POSE_TOLERANCE, World, run_physics, success_rate
from apo_sym.robot.program import Program

from .scenes import EXAMPLES, POST_SCENE, SLIDE_SCENE, corner_cut, example, scene_plan

VALIDATOR = jsonschema.Draft202012Validator(PHYSICS_SCHEMA)


@pytest.mark.parametrize("name", EXAMPLES)
def test_every_example_succeeds_closed_loop(name):
    plan = example(name)
    report = run_physics(plan)
    assert report.ok, report.failure
    assert [p.part for p in report.parts] == [t.part.name for t in plan.tasks]
    for part in report.parts:
        assert part.pose_error <= POSE_TOLERANCE and part.resting
        assert set(part.expected) <= set(part.present)
    low, high = report.parameters["force_band"]
    for step in report.steps:
        assert step.force <= report.parameters["force_limit"] and step.penetration <= 0.01
        if step.band is not None:
            assert low <= step.band[0] <= step.band[1] <= high
    VALIDATOR.validate(report.as_dict())


def test_a_program_the_kinematic_check_refuses_fails_in_physics_at_the_same_command():
    plan = scene_plan(POST_SCENE)
    assert run_physics(plan).ok  # the plan itself is sound
    bad, touch = corner_cut(build_program(plan))
    with pytest.raises(VerificationError, match=rf"program command {touch}: .* into post"):
        check_plan(plan, bad)
    report = run_physics(plan, bad)
    assert not report.ok and report.where == touch
    assert report.failure.startswith(f"program command {touch} [APPROACHS(1,[26.50, 1.25,")
    assert "against post" in report.failure or "post and block" in report.failure
    assert report.parts == () and report.steps[-1].step == "S -> A1 T4 translate to touch"
    data = report.as_dict()
    VALIDATOR.validate(data)
    assert data["verdict"] == "failed" and data["failed_command"] == touch


SNUG_SEEDS = (1, 2)


def test_the_snug_insertion_jams_open_loop_under_the_noise_and_succeeds_with_feedback():
    plan = example("snug_peg_in_slot.yaml")
    assert run_physics(plan, feedback=False).ok  # from the observed start it goes in
    closed = success_rate(plan, SNUG_SEEDS)
    opened = success_rate(plan, SNUG_SEEDS, feedback=False)
    assert closed.rate == 1.0 and opened.rate == 0.0
    assert all("jammed against" in f for f in opened.failures)


def test_a_perturbed_start_is_off_the_observed_one_by_at_most_the_noise():
    plan = example("snug_peg_in_slot.yaml")
    report = run_physics(plan, seed=2, perturb=True)
    ((dx, dy, dtheta),) = report.perturbation.values()
    assert abs(dx) <= 0.005 and -0.005 <= dy <= 0.006 and abs(dtheta) <= 0.1
    assert report.seed == 2 and report.parts[0].tolerance > POSE_TOLERANCE


def test_the_same_inputs_give_the_same_report():
    plan = scene_plan(POST_SCENE)
    runs = [run_physics(plan, seed=4, perturb=True) for _ in range(2)]
    assert runs[0].as_dict(trajectory=True) == runs[1].as_dict(trajectory=True)
    other = run_physics(plan, seed=5, perturb=True)
    assert other.perturbation != runs[0].perturbation


def test_a_program_ending_with_the_part_held_or_grasping_nothing_fails():
    plan = scene_plan(POST_SCENE)
    program = build_program(plan)
    *_, last = program.sections
    held = Program(
        1, (*program.sections[:-1], dataclasses.replace(last, commands=last.commands[:2]))
    )
    report = run_physics(plan, held)
    assert report.failure == "the program ends still holding block"
    first = program.sections[0]
    empty = dataclasses.replace(first, commands=(first.commands[0], first.commands[4]))
    report = run_physics(plan, Program(1, (empty,)))
    assert report.where == 2 and "CLOSE finds no part" in report.failure


def test_a_slide_under_a_high_scene_friction_discounts_it_and_succeeds(monkeypatch):
    plan = scene_plan(SLIDE_SCENE, "1.0")
    report = run_physics(plan)
    assert report.ok, report.failure
    (slide,) = (s for s in report.steps if s.controller == "compliant slide")
    assert report.parameters["friction"] == {"block": 1.0, "shelf": 1.0, "base": 1.0, "post": 1.0}
    # the friction of the contact kept with the base (1 N times 1.0) is no resisting
    # contact; taken at the default coefficient 0.3, the slide stops short of the post
    monkeypatch.setattr(World, "contact_friction", lambda self: 0.3)
    report = run_physics(plan)
    assert not report.ok and report.where == slide.number
    assert "the plan's contact with post is missing" in report.failure


def test_a_slide_without_friction_keeps_its_contact_force_at_the_target():
    report = run_physics(scene_plan(SLIDE_SCENE, "0"))
    assert report.ok, report.failure
    assert report.parameters["table_friction"] == {"block": 0.0}
    (slide,) = (s for s in report.steps if s.controller == "compliant slide")
    target = report.parameters["contact_force"]
    assert target - 0.25 < slide.band[0] <= slide.band[1] < target + 0.25


def test_arguments_of_the_wrong_type_are_one_error():
    from apo_sym.errors import InvalidInputError

    plan = example("two_parts.yaml")
    for kwargs, message in [
        ({"plan": None}, "plan must be a TaskModel .*, got NoneType"),
        ({"plan": "examples/two_parts.yaml"}, "plan must be a TaskModel .*, got str"),
        ({"params": {"density": 1}}, "params must be a PhysicsParameters or None, got dict"),
        ({"program": "MOVE"}, "program must be a robot Program or None, got str"),
        ({"seed": "x"}, "seed must be a non-negative int, got 'x'"),
        ({"seed": -1}, "seed must be a non-negative int"),
        ({"perturb": "yes"}, "perturb must be True or False"),
    ]:
        with pytest.raises(InvalidInputError, match=message):
            run_physics(**{"plan": plan, **kwargs})


def test_failures_speak_the_scene_unit():
    """A run that stops short reports its distances in the scene's length unit, named."""
    plan = scene_plan(POST_SCENE)
    program = build_program(plan)
    sections = list(program.sections)
    last = sections[-1]
    commands = list(last.commands)
    release = max(k for k, c in enumerate(commands) if c.op == "OPEN")
    sections[-1] = dataclasses.replace(
        last, commands=(*commands[: release - 1], *commands[release:])
    )
    short = dataclasses.replace(program, sections=tuple(sections))
    inch = run_physics(plan, short).failure
    assert "1.25 inch from its observed final pose (tolerance 0.02 inch)" in inch
    mm_scene = dataclasses.replace(plan.scene, units=("mm", *plan.scene.units[1:]))
    mm = run_physics(dataclasses.replace(plan, scene=mm_scene), short).failure
    assert "31.75 mm from its observed final pose (tolerance 0.508 mm)" in mm
    assert "inch" not in mm
