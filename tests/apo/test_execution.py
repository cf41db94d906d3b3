"""Execution check: the generated program, run in the simulator, rebuilds the observed scene."""

from __future__ import annotations

import dataclasses
from decimal import Decimal

import pytest

from apo_sym import State, VerificationError
from apo_sym.apo.execution import check_plan, run_program
from apo_sym.apo.plan import plan_scene
from apo_sym.apo.program import build_program
from apo_sym.apo.scenefile import load_scene_file
from apo_sym.robot.program import Program, Section, approachs, close, moves, open_, rotates

from ..support.paths import ROOT

EXAMPLE = ROOT / "examples" / "three_part_assembly.yaml"


@pytest.fixture(scope="module")
def model():
    return plan_scene(load_scene_file(EXAMPLE))


@pytest.fixture(scope="module")
def program(model):
    return build_program(model)


def test_program_has_the_three_groups_per_part(program):
    titles = [(s.title, s.part) for s in program.sections]
    groups = [
        "Disassembly at the parts table",
        "Global motion to the work table",
        "Assembly at the work table",
    ]
    assert titles == [(g, p) for p in ("part1", "part2", "part3") for g in groups]
    first = [c.op for c in program.sections[0].commands]
    assert first[0] == "OPEN" and "CLOSE" in first
    assert program.sections[-1].commands[-2].op == "OPEN"
    assert any(
        c.op == "ROTATES" and c.args[2] == Decimal("1.08") for c in program.sections[-1].commands
    )


def test_the_program_rebuilds_the_observed_scene(model, program):
    report = check_plan(model, program)
    assert report.final_states == {"part1": State.A1, "part2": State.A1, "part3": State.E}
    assert report.motions == 6  # three detaches, two touches, one rotation
    assert report.worst_penetration <= 0.01


def replace_command(program: Program, section: int, index: int, command) -> Program:
    sections = list(program.sections)
    cmds = list(sections[section].commands)
    if command is None:
        del cmds[index]
    else:
        cmds[index] = command
    sections[section] = dataclasses.replace(sections[section], commands=tuple(cmds))
    return Program(program.arm, tuple(sections))


def test_pushing_into_the_base_is_caught(model, program):
    touch = program.sections[2].commands[1]  # APPROACHS to touch the base
    x, y, z, a = (float(v) for v in touch.args)
    bad = replace_command(program, 2, 1, approachs(1, x, y - 0.1, z, a))
    with pytest.raises(VerificationError, match=r"part1 penetrates the work_table scene"):
        run_program(bad, model)


def test_stopping_the_rotation_short_misses_the_final_pose(model, program):
    last = len(program.sections) - 1
    cmds = program.sections[last].commands
    i = next(i for i, c in enumerate(cmds) if c.op == "ROTATES")
    x, y, z, _ = (float(v) for v in cmds[i].args)
    bad = replace_command(program, last, i, rotates(1, x, y, z, -5))
    bad = replace_command(bad, last, len(cmds) - 1, approachs(1, x, y, 4, -5))
    with pytest.raises(VerificationError, match=r"part3 ends .* inch from its observed final"):
        check_plan(model, bad)


def test_hitting_the_column_is_caught(model):
    bad = Program(1, (Section("s", "p", (open_(1), moves(1, 15, 3, 4), moves(1, 25, 3, 4))),))
    with pytest.raises(VerificationError, match=r"command 3: the tool or its load hits"):
        run_program(bad, model)


# Pick part1 up from the parts table and lift it.
PICK = (
    moves(1, 5, 3.375, 4),
    approachs(1, 5, 3.375, 1.08, 0),
    close(1),
    approachs(1, 5, 3.375, 4, 0),
)


@pytest.mark.parametrize(
    ("commands", "match"),
    [
        ((open_(1), close(1)), "command 2: CLOSE above the grasp height"),
        ((approachs(1, 0, 0, 1.08, 0), close(1)), "command 2: CLOSE at .* finds no part"),
        ((moves(1, 0, 0, 2), moves(1, 1, 0, 2)), "command 2: a free move below the safe"),
        ((moves(1, 1, 1, 2),), "command 1: a move changes height and position at once"),
        ((approachs(1, 0, 0, 4, 10),), "command 1: APPROACHS must keep the tool angle"),
        ((moves(1, 5, 3.375, 4), approachs(1, 5, 3.375, 1.08, 0), close(1)), "still holding part1"),
        ((rotates(1, 0, 0, 2, 10),), "command 1: ROTATES must keep the height"),
        ((rotates(1, 1, 0, 4, 0),), "command 1: ROTATES without a change of angle cannot move"),
        (
            (*PICK, moves(1, 9, 5.25, 4), approachs(1, 9, 5.25, 1.08, 0)),
            "command 6: part1 is lowered onto another object at the parts_table",
        ),
        (
            (*PICK, moves(1, 21, 12, 4), approachs(1, 21, 12, 1.08, 0)),
            "command 6: part1 lowered off both tables",
        ),
    ],
)
def test_malformed_programs_are_refused(model, commands, match):
    with pytest.raises(VerificationError, match=match):
        run_program(Program(1, (Section("s", "p", commands),)), model)


# --- constructed collisions: the check measures penetration as a depth --------------------


def insert_commands(program: Program, section: int, index: int, commands) -> Program:
    sections = list(program.sections)
    cmds = list(sections[section].commands)
    cmds[index:index] = commands
    sections[section] = dataclasses.replace(sections[section], commands=tuple(cmds))
    return Program(program.arm, tuple(sections))


def test_a_corner_driven_into_the_base_is_caught_however_small_the_overlap(model, program):
    # part1 rests on the base; turning it 8 degrees CW about the tool drives the far
    # corner of its foot about 0.14 inch into the base -- an overlap area of only
    # about 0.07 inch², which an area-per-perimeter measure would call 0.006 inch deep.
    touch = program.sections[2].commands[1]
    x, y, z, a = (float(v) for v in touch.args)
    bad = insert_commands(program, 2, 2, [rotates(1, x, y, z, a - 8), rotates(1, x, y, z, a)])
    with pytest.raises(
        VerificationError,
        match=r"command \d+: part1 penetrates the work_table scene: it cuts 0\.1\d+ inch into "
        r"base .*\[ROTATES\(1,\[26\.50, 3\.38, 1\.08, -8\.00\]\)\]",
    ):
        run_program(bad, model)


def test_a_slide_that_leaves_its_contact_is_caught(model, program):
    # after touching the base, slide part1 one inch along a direction that lifts it
    # 0.05 inch off the base, and come back: no penetration, the final pose is right,
    # but the part was not in its planned state A1 after the first motion
    touch = program.sections[2].commands[1]
    x, y, z, _ = (float(v) for v in touch.args)
    bad = insert_commands(program, 2, 2, [moves(1, x - 1, y + 0.05, z), moves(1, x, y, z)])
    assert run_program(bad, model).worst_penetration <= 0.01
    with pytest.raises(
        VerificationError,
        match=r"part1 at the work_table passes through S -> A1 -> S -> A1; the plan says S -> A1",
    ):
        check_plan(model, bad)


def test_a_slide_along_the_base_keeps_its_contact(model, program):
    touch = program.sections[2].commands[1]
    x, y, z, _ = (float(v) for v in touch.args)
    ok = insert_commands(program, 2, 2, [moves(1, x - 1, y, z), moves(1, x, y, z)])
    report = check_plan(model, ok)
    assert report.step_states["part1"][-3:] == [State.A1, State.A1, State.A1]


def test_a_motion_that_swaps_contacts_within_a_state_is_caught():
    """A1 on the floor and A1 on a step are the same state but other contacts."""
    from apo_sym.apo.execution import _check_kept_contacts
    from apo_sym.apo.recognition import recognise
    from apo_sym.geometry import Part, Pose

    block = Part("block", [(0, 0), (2, 0), (2, 1), (0, 1)])
    floor = Part("floor", [(-10, -1), (3, -1), (3, 0), (-10, 0)])
    step = Part("step", [(4, -1), (10, -1), (10, 1), (4, 1)])
    env = [floor, step]
    on_floor = recognise(block, Pose(-6, 0, 0), env)
    slid = recognise(block, Pose(-3, 0, 0), env)
    on_step = recognise(block, Pose(6, 1, 0), env)
    assert on_floor.state is slid.state is on_step.state is State.A1
    _check_kept_contacts("block", "table", [(1, on_floor), (2, slid)])  # a slide: same line
    with pytest.raises(VerificationError, match="command 3 keeps the state A1 but not its"):
        _check_kept_contacts("block", "table", [(1, on_floor), (2, slid), (3, on_step)])
