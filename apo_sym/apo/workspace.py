"""The workspace: grasps the fingers can take, and the collision-free global path.

A part is held at the first of its grasp points whose finger footprint keeps off
everything else at both tables; between the tables the tool carries it at the
safe height along :func:`global_path`, the shortest path around the workspace
obstacles (robot frame) that keeps the part's reach clear of them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import networkx as nx
from shapely.geometry import LineString, Point, Polygon

from apo_sym.apo.motions import PENETRATION_DEPTH_TOLERANCE
from apo_sym.apo.scenefile import Grasp, PartSpec, SceneSpec
from apo_sym.apo.units import length_text, point_text
from apo_sym.errors import PlanningError
from apo_sym.geometry.scene import Part

__all__ = [
    "GLOBAL_CLEARANCE",
    "global_path",
    "grasp_reach",
    "workspace_obstacles",
]

#: Clearance (inch) kept between a carried part and a workspace obstacle.
GLOBAL_CLEARANCE = 0.25


def _grasp_clear(grasp: Grasp, part: Part, environment: Sequence[Part], radius: float) -> bool:
    """Does the fingers' footprint around ``grasp`` (part placed) stay off the environment?"""
    x, y = (float(v) for v in part.pose.apply((grasp.x, grasp.y)))
    footprint = Point(x, y).buffer(radius).difference(part.shape)
    allowed = PENETRATION_DEPTH_TOLERANCE * 2 * math.pi * radius
    return all(footprint.intersection(e.shape).area <= allowed for e in environment)


def _choose_grasp(
    spec: PartSpec, placements: Sequence[tuple[Part, Sequence[Part]]], radius: float
) -> Grasp:
    """The first grasp of ``spec`` whose footprint is clear at every placement."""
    for grasp in spec.grasps:
        if all(_grasp_clear(grasp, p, env, radius) for p, env in placements):
            return grasp
    raise PlanningError(
        f"part {spec.name!r}: every grasp point's finger footprint (radius "
        f"{length_text(radius, '.4g')}) "
        f"touches another object at the parts table or the work table"
    )


def grasp_reach(part: PartSpec, grasp: Grasp) -> float:
    """Largest distance (inch) from the grasp point to the part's vertices."""
    return max(
        math.dist((float(grasp.x), float(grasp.y)), (float(x), float(y))) for x, y in part.polygon
    )


def workspace_obstacles(spec: SceneSpec) -> list[Polygon]:
    """The workspace obstacles as shapely polygons (robot frame)."""
    return [Polygon([(float(x), float(y)) for x, y in o.polygon]) for o in spec.obstacles]


def global_path(
    start: Sequence[float],
    goal: Sequence[float],
    obstacles: Sequence[Polygon],
    radius: float,
) -> tuple[tuple[float, float], ...]:
    """A short collision-free path for a disk of ``radius`` from ``start`` to ``goal``.

    The obstacles are grown by ``radius + GLOBAL_CLEARANCE``; the path is the
    shortest one through the grown obstacles' corners (a visibility graph,
    searched with networkx) and keeps at least ``radius + GLOBAL_CLEARANCE / 2``
    from every obstacle.  Returns the waypoints after ``start``, ending at ``goal``.

    Raises
    ------
    PlanningError
        ``start`` or ``goal`` is too close to an obstacle, or no path exists.

    Examples
    --------
    >>> wall = Polygon([(4, -1), (6, -1), (6, 1), (4, 1)])
    >>> [tuple(round(c, 2) for c in p) for p in global_path((0, 0), (10, 0), [wall], 0.5)]
    [(3.25, -1.75), (6.75, -1.75), (10.0, 0.0)]
    """
    grow = radius + GLOBAL_CLEARANCE
    nodes_from = [o.buffer(grow, join_style="mitre") for o in obstacles]
    keep_out = [o.buffer(radius + GLOBAL_CLEARANCE / 2, join_style="mitre") for o in obstacles]
    a, b = (float(start[0]), float(start[1])), (float(goal[0]), float(goal[1]))
    for name, p in (("start", a), ("goal", b)):
        if any(k.contains(Point(p)) for k in keep_out):
            raise PlanningError(
                f"global path: the {name} {point_text(p)} is within {length_text(grow, '.4g')} "
                "of a workspace obstacle"
            )
    corners = [tuple(c) for g in nodes_from for c in g.exterior.coords[:-1]]
    nodes = [a, b, *(c for c in corners if not any(k.contains(Point(c)) for k in keep_out))]
    graph = nx.Graph()
    graph.add_nodes_from(nodes)
    for i, p in enumerate(nodes):
        for q in nodes[i + 1 :]:
            segment = LineString([p, q])
            if not any(segment.intersects(k) for k in keep_out):
                graph.add_edge(p, q, weight=math.dist(p, q))
    try:
        path = nx.shortest_path(graph, a, b, weight="weight")
    except nx.NetworkXNoPath:
        raise PlanningError(
            f"global path: no collision-free path from {a} to {b} around the obstacles"
        ) from None
    return tuple((float(x), float(y)) for x, y in path[1:])
