"""Six-axis programs: rounding to the robot's resolution, the apo6 dialect (its units
header) and JSON round trips, refusals."""

from __future__ import annotations

from decimal import Decimal

import pytest
from hypothesis import given
from hypothesis import strategies as st

from apo_sym.errors import InvalidInputError
from apo_sym.robot.program import Program, Section, program_step
from apo_sym.robot.sixaxis import (
    APO6_HEADER,
    SixAxisCommand,
    close6,
    emit6,
    movel,
    open6,
    parse_apo6,
    program6_from_json,
    program6_to_json,
    screw,
)

coord = st.floats(-100, 100, allow_nan=False)
quat = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 4).filter(
    lambda q: sum(c * c for c in q) > 1e-3
)


@given(st.tuples(coord, coord, coord), quat, st.sampled_from(["free", "guarded", "compliant"]))
def test_round_trips(position, q, mode):
    step = program_step(Decimal("0.001"))
    cmds = (open6(1), movel(1, position, q, mode, step=step), screw(1, position, q, step=step),
            close6(1))  # fmt: skip
    p = Program(1, (Section("Assembly at the work table", "part", cmds),))
    assert parse_apo6(emit6(p, "apo6")) == p
    assert program6_from_json(program6_to_json(p)) == p
    c = cmds[1]
    assert all(abs(float(a) - b) <= 0.0005 + 1e-12 for a, b in zip(c.args, position, strict=False))
    assert c.args[3] >= 0  # one sign of the quaternion
    norm = sum(float(v) ** 2 for v in c.args[3:]) ** 0.5
    assert abs(norm - 1) < 1e-5


def test_positions_are_multiples_of_the_step():
    c = movel(1, (1.234567, -2.5, 0.004999), (1, 0, 0, 0))
    assert [str(a) for a in c.args[:3]] == ["1.23", "-2.50", "0.00"]


@pytest.mark.parametrize(
    "text",
    [
        "MOVEL(1,[1, 2, 3],[1, 0, 0, 0],free)",  # before any section
        "-- s: p\nMOVEL(1,[1, 2],[1, 0, 0, 0],free)",  # two coordinates
        "-- s: p\nMOVEL(1,[1, 2, 3],[0, 0, 0, 0],free)",  # no orientation
        "-- s: p\nMOVEL(1,[1, 2, 3],[1, 0, 0, 0],fast)",  # unknown mode
        "-- s: p\nJUMP(1)",  # unknown op
        "-- s: p\nOPEN(1)\nOPEN(2)",  # two arms
        "-- s: p\nMOVEL(1,[1, x, 3],[1, 0, 0, 0],free)",  # a bad number
    ],
)
def test_bad_programs_get_one_clear_error(text):
    with pytest.raises(InvalidInputError):
        parse_apo6(text)


@pytest.mark.parametrize(
    "commands",
    [
        [3],  # an entry that is no mapping
        [{"op": "MOVEL", "position": 5, "quaternion": [1, 0, 0, 0]}],  # no list of numbers
        [{"op": "MOVEL", "position": ["1", "x", "3"], "quaternion": [1, 0, 0, 0]}],
        [{"position": ["1", "2", "3"], "quaternion": [1, 0, 0, 0]}],  # no op
    ],
)
def test_bad_json_commands_get_one_clear_error(commands):
    data = {"arm": 1, "sections": [{"title": "t", "part": "p", "commands": commands}]}
    with pytest.raises(InvalidInputError, match="not a JSON six-axis program"):
        program6_from_json(data)


def test_bad_json_and_dialect():
    with pytest.raises(InvalidInputError, match="not a JSON six-axis program"):
        program6_from_json({"arm": 1, "sections": [{"title": "t"}]})
    with pytest.raises(InvalidInputError, match="known: apo6, json"):
        emit6(Program(1, ()), "robotworld")
    with pytest.raises(InvalidInputError):
        SixAxisCommand("MOVEL", 1, (Decimal(1),) * 3)


def test_the_apo6_text_says_its_units_and_reads_back_with_or_without_the_header():
    p = Program(1, (Section("Assembly at the work table", "peg", (open6(1),)),))
    text = emit6(p, "apo6")
    assert text.splitlines()[0] == APO6_HEADER and "positions in inch" in APO6_HEADER
    assert parse_apo6(text) == p
    assert parse_apo6(text.split("\n", 1)[1]) == p  # a text written before the header
    other = text.replace("in inch", "in mm")
    with pytest.raises(InvalidInputError, match="line 1: not the apo6 header"):
        parse_apo6(other)
