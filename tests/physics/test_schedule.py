"""Which controller runs which command: the plan's steps, their contacts, and the macros."""

from __future__ import annotations

import pytest

from apo_sym.apo.program import build_program
from apo_sym.physics import controller_for, macro_controllers, plan_schedule
from apo_sym.transitions.graph import transition_graph
from apo_sym.transitions.macros import macro_table

from .scenes import example


def schedule(name):
    plan = example(name)
    return plan_schedule(plan, build_program(plan))


def summary(name):
    return [(p.step.label, p.controller, bool(p.resisting)) for p in schedule(name).values()]


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("peg_in_slot.yaml", [("T4", "position move", False), ("T4", "guarded move", True)]),
        (  # the snug insertion meets no contact against it; the slide ends on the floor
            "snug_peg_in_slot.yaml",
            [("T4", "position move", False), ("obs", "guarded move", False),
             ("T14", "compliant slide", True)],
        ),
        (  # touch the floor, then turn about the touching corner until the far one lands
            "tile_into_pocket.yaml",
            [("T4", "position move", False), ("T1", "guarded move", True),
             ("R4", "compliant rotation", True)],
        ),
        (  # the turn into the pocket ends where all four corners touch at once, sideways
            "rhombus_rotation_about_centre.yaml",
            [("T4", "position move", False), ("R6", "guarded move", False)],
        ),
    ],
)  # fmt: skip
def test_steps_get_the_controller_their_contacts_ask_for(name, expected):
    assert summary(name) == expected


def test_a_turn_about_a_corner_keeps_it_and_establishes_the_far_corner():
    (_, _, turn) = schedule("latch_rotation_about_contact.yaml").values()
    assert [c.other for c in turn.maintained] == ["seat"]
    assert [c.other for c in turn.established] == [c.other for c in turn.resisting] == ["seat"]
    (kept,), (landed,) = turn.maintained, turn.established
    assert kept.point == pytest.approx((16.0, 1.0)) and landed.point == pytest.approx((20.0, 1.0))
    assert turn.lever == pytest.approx(4.0)  # the latch is 4 inch long


def test_a_push_along_the_floor_into_a_post_slides_and_slows_where_it_meets_it():
    steps = schedule("two_parts.yaml")
    push = next(p for p in steps.values() if p.name.startswith("A1 -> B1"))
    assert push.controller == "compliant slide"
    assert {c.other for c in push.maintained} == {"base"}
    assert {c.other for c in push.resisting} == {"post"}
    assert push.contact_at == pytest.approx(1.0, abs=0.01)
    insertion = next(p for p in schedule("snug_peg_in_slot.yaml").values()
                     if p.step.label == "obs")  # fmt: skip
    assert 0.45 < insertion.contact_at < 0.55  # the peg meets the jaws half way down


def test_every_macro_of_the_graph_has_its_controller():
    graph = transition_graph()
    rows = macro_controllers(graph)
    assert len(rows) == len(macro_table(graph))
    for label, description, controller, ends in rows:
        rotation = label.startswith("R")
        if "kept contacts" in description or "about the contact" in description:
            assert controller == ("compliant rotation" if rotation else "compliant slide")
        else:
            assert controller == "guarded move"
        assert ends in ("a contact force", "a torque about its centre", "its planned end")


def test_the_rule():
    assert controller_for(False, False, False) == "position move"
    assert controller_for(True, True, False) == "guarded move"
    assert controller_for(False, True, True) == "compliant slide"
    assert controller_for(True, False, True) == "compliant rotation"
