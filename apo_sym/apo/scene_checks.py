"""Geometric checks of a built scene (:func:`scene_problems`): what neither the schema
nor the builder can see, such as parts off their tables or overlapping at storage."""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import shapely

from apo_sym.apo.scene_spec import Point, SceneSpec, TableSpec, _placed
from apo_sym.apo.units import area_text, point_text, scene_units

__all__ = ["STORAGE_OVERLAP_TOLERANCE", "scene_problems"]

#: Two bodies at storage (or a part and its table's outside) may share more area
#: than nothing only up to this depth (inch) times the part's perimeter: a band of
#: rounding, as the planner allows for a localised pose.
STORAGE_OVERLAP_TOLERANCE = 0.01

_Bodies = list[tuple[str, tuple[Point, ...]]]


def _shape(points: Sequence[Point]) -> shapely.Polygon:
    return shapely.Polygon([(float(x), float(y)) for x, y in points])


def _band(points: Sequence[Point]) -> float:
    """The area two bodies may share, or a body and the outside of its table."""
    return STORAGE_OVERLAP_TOLERANCE * _shape(points).length


def _off_table(points: Sequence[Point], table: TableSpec) -> bool:
    return _shape(points).difference(_shape(table.outline)).area > _band(points)


def _overlaps(world: Sequence[Point], others: _Bodies) -> Iterator[tuple[str, str]]:
    """The bodies of ``others`` that ``world`` overlaps, with the shared area as shown (in
    the scene's unit squared)."""
    for name, other in others:
        area = _shape(world).intersection(_shape(other)).area
        if area > _band(world):
            yield name, area_text(area)


def scene_problems(spec: SceneSpec) -> list[str]:
    """Geometric problems of a built scene, one line each (empty when there are none).

    Checked: fixtures lie on their tables; each part lies on the parts table at
    storage and on the work table in every key frame; each grasp point is on its
    part; nothing overlaps at storage (parts, fixtures) and no final pose overlaps
    the fixtures or the parts assembled before it.  Touching is not overlapping:
    a shared area up to :data:`STORAGE_OVERLAP_TOLERANCE` deep is allowed.

    Examples
    --------
    >>> from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, scene_from_data
    >>> scene_problems(scene_from_data(EXAMPLE_MINIMAL_SCENE))
    []
    """
    with scene_units(spec.units[0]):  # lengths and areas in the scene's unit
        return _fixture_problems(spec) + _storage_problems(spec) + _observation_problems(spec)


def _fixture_problems(spec: SceneSpec) -> list[str]:
    return [
        f"{spec.source}: tables.{table.name}.fixtures[{i}]: {f.name} is not on the table"
        for table in (spec.parts_table, spec.work_table)
        for i, f in enumerate(table.fixtures)
        if _off_table(f.polygon, table)
    ]


def _storage_problems(spec: SceneSpec) -> list[str]:
    src, out = spec.source, []
    stored: _Bodies = []
    for i, p in enumerate(spec.parts):
        shape = _shape(p.polygon)
        for j, g in enumerate(p.grasps):
            if not shape.covers(shapely.Point(float(g.x), float(g.y))):
                out.append(
                    f"{src}: parts[{i}].grasps[{j}]: grasp point {point_text((g.x, g.y))} "
                    "is not on the part"
                )
        world = _placed(p, p.storage)
        if _off_table(world, spec.parts_table):
            out.append(f"{src}: parts[{i}].storage: {p.name} is not on the parts table")
        fixtures = [(f.name, f.polygon) for f in spec.parts_table.fixtures]
        for name, area in _overlaps(world, fixtures + stored):
            out.append(
                f"{src}: parts[{i}].storage: {p.name} overlaps {name} at the parts table "
                f"(area {area})"
            )
        stored.append((p.name, world))
    return out


def _observation_problems(spec: SceneSpec) -> list[str]:
    src, out = spec.source, []
    assembled: _Bodies = [(f.name, f.polygon) for f in spec.work_table.fixtures]
    for i, obs in enumerate(spec.observations):
        part = spec.part(obs.part)
        for j, pose in enumerate(obs.frames):
            if _off_table(_placed(part, pose), spec.work_table):
                out.append(
                    f"{src}: observations[{i}].frames[{j}]: {part.name} is not on the work table"
                )
        world = _placed(part, obs.final)
        last = f"observations[{i}].frames[{len(obs.frames) - 1}]"
        for name, area in _overlaps(world, assembled):
            out.append(
                f"{src}: {last}: {part.name} overlaps {name} in its final pose (area {area})"
            )
        assembled.append((part.name, world))
    return out
