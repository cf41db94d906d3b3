"""The two tables: their frames in the robot frame, and their fixtures as exact parts.

Recognition and planning happen in each table's own frame; the task model, the
program and the plan's report are in the robot frame.  Tables are not turned:
robot-frame coordinates are the table origin plus table coordinates.

Examples
--------
>>> table = TableSpec("work_table", (20, 0), ((0, 0), (10, 0), (10, 10), (0, 10)), ())
>>> table_to_robot(Pose(1.0, 2.0, 0.5), table)
Pose(x=21.0, y=2.0, theta=0.5)
>>> robot_to_table(Pose(21.0, 2.0, 0.5), table) == Pose(1.0, 2.0, 0.5)
True
"""

from __future__ import annotations

from apo_sym.apo.scenefile import TableSpec
from apo_sym.geometry.poses import Pose
from apo_sym.geometry.scene import Part

__all__ = [
    "robot_to_table",
    "table_fixtures",
    "table_origin",
    "table_to_robot",
]


def table_origin(table: TableSpec) -> tuple[float, float]:
    """The origin of ``table``'s frame in the robot frame (floats, inch)."""
    return float(table.origin[0]), float(table.origin[1])


def table_to_robot(pose: Pose, table: TableSpec) -> Pose:
    """A pose in ``table``'s frame as a (float) pose in the robot frame."""
    return pose.shifted(*table_origin(table))


def robot_to_table(pose: Pose, table: TableSpec) -> Pose:
    """A pose in the robot frame as a (float) pose in ``table``'s frame."""
    ox, oy = table_origin(table)
    return pose.shifted(-ox, -oy)


def table_fixtures(table: TableSpec) -> list[Part]:
    """The fixtures of a table as exact parts in the table's frame."""
    return [Part(f.name, f.polygon) for f in table.fixtures]
