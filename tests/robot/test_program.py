"""Robot programs: rounding to the steppers, the RobotWorld and JSON emitters, read-back."""

from __future__ import annotations

import json
from decimal import Decimal
from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym import InvalidInputError
from apo_sym.robot.program import (
    EMITTERS,
    Command,
    Program,
    Section,
    approachs,
    close,
    emit,
    moves,
    open_,
    parse_robotworld,
    program_from_json,
    program_step,
    program_to_json,
    rotates,
)

coords = st.floats(min_value=-100, max_value=100, allow_nan=False)


def sample() -> Program:
    return Program(
        1,
        (
            Section(
                "Disassembly at the parts table",
                "part1",
                (open_(1), moves(1, 2.854, 3.1, 4), approachs(1, 2.85, 3.1, 1.08, 90), close(1)),
            ),
            Section(
                "Assembly at the work table",
                "part1",
                (rotates(1, 24.307, 7.579, 1.08, -20.004), open_(1)),
            ),
        ),
    )


def test_numbers_are_rounded_to_the_stepper_resolution():
    assert moves(1, 2.854, -0.004, 3).args == (Decimal("2.85"), Decimal("0.00"), Decimal("3.00"))
    assert moves(1, 2.855, 2.845, 0).args[:2] == (Decimal("2.86"), Decimal("2.84"))  # half even
    assert rotates(1, 0, 0, 1, -20.004).args[3] == Decimal("-20.00")


@given(coords, coords, coords)
def test_rounding_error_is_at_most_half_a_step(x, y, z):
    c = moves(1, x, y, z)
    assert all(abs(float(a) - v) <= 0.005 + 1e-12 for a, v in zip(c.args, (x, y, z), strict=True))


def test_a_finer_robot_rounds_to_its_own_step_to_the_micro_inch():
    fine = program_step(Fraction(1, 2540))  # 0.01 mm
    assert fine == Decimal("0.000394") and program_step(Fraction(1, 100)) == Decimal("0.01")
    c = approachs(1, 4.33, -0.0002, 1.5, 12.345, step=fine)
    assert c.args == (
        Decimal("4.330060"),  # 10990 steps
        Decimal("-0.000394"),
        Decimal("1.499958"),
        Decimal("12.34"),  # angles keep their own resolution (half even)
    )
    assert all(x % fine == 0 for x in c.args[:3])
    wanted = (4.33, -0.0002, 1.5)
    errors = [abs(float(a) - v) for a, v in zip(c.args[:3], wanted, strict=True)]
    assert max(errors) <= float(fine) / 2
    p = Program(1, (Section("Assembly at the work table", "peg", (c, open_(1))),))
    assert parse_robotworld(emit(p)) == p
    assert program_from_json(json.loads(emit(p, "json")), fine) == p
    assert program_from_json(json.loads(emit(p, "json"))) != p  # re-rounded to 0.01 inch


@pytest.mark.parametrize("resolution", [Fraction(1, 10**7), 0.0, float("nan")])
def test_a_step_below_a_micro_inch_is_refused(resolution):
    with pytest.raises(InvalidInputError, match="resolution"):
        program_step(resolution)


def test_robotworld_text_follows_figure_26():
    text = emit(sample(), "robotworld")
    assert text.splitlines() == [
        "-- Disassembly at the parts table: part1",
        "OPEN(1)",
        "MOVES(1,[2.85, 3.10, 4.00])",
        "APPROACHS(1,[2.85, 3.10, 1.08, 90.00])",
        "CLOSE(1)",
        "-- Assembly at the work table: part1",
        "ROTATES(1,[24.31, 7.58, 1.08, -20.00])",
        "OPEN(1)",
    ]


def test_robotworld_and_json_read_back_to_the_same_program():
    p = sample()
    assert parse_robotworld(emit(p, "robotworld")) == p
    assert program_from_json(json.loads(emit(p, "json"))) == p
    assert program_to_json(p)["sections"][0]["commands"][1] == {
        "op": "MOVES",
        "args": [2.85, 3.1, 4.0],
    }


def test_another_dialect_is_one_more_emitter(monkeypatch):
    monkeypatch.setitem(EMITTERS, "count", lambda program: str(len(program.commands)))
    assert emit(sample(), "count") == "6"


def _one_section(commands: list) -> dict:
    return {"arm": 1, "sections": [{"title": "t", "part": "p", "commands": commands}]}


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: Command("JUMP", 1), "unknown robot command 'JUMP'"),
        (lambda: Command("MOVES", 1, (Decimal(1),)), "MOVES takes 3 numbers, got 1"),
        (lambda: emit(sample(), "val"), "unknown robot dialect 'val'"),
        (lambda: parse_robotworld("OPEN(1)"), "line 1 before any section comment"),
        (lambda: parse_robotworld("-- s: p\nMOVE 1"), "line 2 is not a RobotWorld command"),
        (lambda: parse_robotworld("-- s: p\nMOVES(1,[1, x, 2])"), "line 2 has a bad number"),
        (lambda: parse_robotworld("-- s: p\nOPEN(1)\nOPEN(2)"), r"several arms \[1, 2\]"),
        (lambda: program_from_json({"arm": 1}), "^not a JSON robot program: no 'sections' entry$"),
        (lambda: program_from_json(_one_section([3])), "not a JSON robot program"),
        (
            lambda: program_from_json(_one_section([{"op": "OPEN"}])),
            "^not a JSON robot program: no 'args' entry$",
        ),
        (
            lambda: program_from_json(_one_section([{"op": "ZAP", "args": [1]}])),
            r"^not a JSON robot program: unknown robot command 'ZAP' \(known",
        ),
    ],
)
def test_bad_programs_raise(make, match):
    with pytest.raises(InvalidInputError, match=match):
        make()


def test_command_accessors():
    c = approachs(2, 1, 2, 3, 45)
    assert (c.position, c.angle) == ((1.0, 2.0, 3.0), 45.0)
    assert (open_(1).position, moves(1, 0, 0, 0).angle) == (None, None)
