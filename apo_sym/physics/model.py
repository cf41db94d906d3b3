"""The MuJoCo model of a planned scene, built in code (``mujoco.MjSpec``).

What is modelled, in SI units (the scene's inches times :data:`INCH`):

* **Fixtures** of both tables and the **workspace obstacles** are static geoms of
  the world body: each polygon cut into convex pieces
  (:func:`~apo_sym.physics.pieces.convex_pieces`) extruded to prisms standing on
  the table, ``thickness`` tall (obstacles rise above the safe height).
* **Parts** are bodies whose geoms are the prisms of their convex pieces (moved in
  by ``clearance``, the play of a fit the plan takes as exact), with
  joints slide-x, slide-y, slide-z and hinge-z: a planar part moves in its plane
  and turns about the vertical, and it can be lifted, but it cannot tip.  A
  free joint would let it tip and rock on the table on numerical noise, and the
  plan's contact states are planar ones, so the planar scenes get the planar
  joint set; a 3-D part would get a free joint, the rest unchanged.  The table is
  the lower limit of the slide-z joint (a part rests on it under gravity), and its
  friction is dry friction (``frictionloss``) on the three planar joints while the
  part rests on it: ``μ · m · g`` on each slide, times the footprint's polar radius
  of gyration on the hinge (a decoupled approximation of Coulomb friction spread
  over the footprint), ``μ`` the part's table coefficient
  (:func:`~apo_sym.physics.friction.table_friction`).
* **The gripper** is a mocap body (the tool point, driven by the controllers) with
  no geometry of its own, and one weld per part, between a site on the tool and a
  site on the part, inactive until the gripper closes on that part (the site is
  then moved to where the tool holds it, so the grasp holds the part where it
  was).  The weld models fingers that clamp the part firmly but not rigidly (its
  compliance is the wrist's); a load beyond what the fingers hold (``grip_force``)
  makes the part slip out of them, which the verdicts report.
  The fingers' own clearance is the kinematic check's business.
* **Contacts** between everything, each geom with its body's Coulomb coefficient
  (:func:`~apo_sym.physics.friction.body_friction`: the scene's, a part's or
  fixture's own, or the parameters' override; MuJoCo gives a pair the larger), soft
  (``contact_timeconst``), listed from :data:`CONTACT_PRESENCE_TOLERANCE` apart
  (MuJoCo's gap: a contact in the list, whose force acts only once they touch).

Examples
--------
>>> from apo_sym.apo.plan import plan_scene
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> task_model = plan_scene(scene_from_data(EXAMPLE_MINIMAL_SCENE))
>>> built = build_model(task_model)
>>> built.parts, sorted(set(built.geom_owner))
(('block',), ['base', 'block', 'fence'])
>>> built.model.nbody, built.model.neq   # world, block, tool; one weld
(3, 1)
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from shapely.geometry import Polygon

from apo_sym.apo.scenefile import SceneSpec, TableSpec
from apo_sym.apo.tables import table_origin, table_to_robot
from apo_sym.apo.taskmodel import TaskModel
from apo_sym.errors import InvalidGeometryError
from apo_sym.geometry.poses import Pose
from apo_sym.physics.friction import body_friction, table_friction
from apo_sym.physics.parameters import CONTACT_PRESENCE_TOLERANCE, INCH, PhysicsParameters
from apo_sym.physics.pieces import convex_pieces, prism_vertices

__all__ = ["BuiltModel", "build_model", "fixture_names", "initial_data", "storage_poses"]

_GRAVITY = 9.81  # m/s²
_HOME = (0.0, 0.0)


@dataclass(frozen=True)
class BuiltModel:
    """A compiled model and what its indices mean.

    Attributes
    ----------
    model
        The compiled ``mujoco.MjModel``.
    spec
        The ``mujoco.MjSpec`` it was compiled from (``spec.to_xml()`` is its MJCF).
    parts
        The part names, in the order of their bodies.
    geom_owner
        For every geom, the name of the part, fixture or obstacle it belongs to.
    polygons
        Each part's polygon in its own frame (inch).
    tables
        ``(name, outline)`` of both tables, outlines in the robot frame (inch).
    table_friction
        Per part, the ``frictionloss`` of its slide-x, slide-y and hinge-z joints
        while it rests on the table.
    start
        The start configuration (``qpos``): each part's x, y, z (m) and angle (rad).
        (The joints measure from ``qpos0``, the zero configuration.)
    friction
        The Coulomb coefficient of every part, fixture and obstacle (by the names of
        ``geom_owner``).
    table_coefficients
        Per part, its Coulomb coefficient on a table.
    """

    model: Any  # a mujoco.MjModel
    spec: Any  # a mujoco.MjSpec
    parts: tuple[str, ...]
    geom_owner: tuple[str, ...]
    polygons: Mapping[str, tuple[tuple[float, float], ...]]
    tables: tuple[tuple[str, tuple[tuple[float, float], ...]], ...]
    table_friction: Mapping[str, tuple[float, float, float]]
    start: np.ndarray
    friction: Mapping[str, float]
    table_coefficients: Mapping[str, float]

    def body(self, part: str) -> int:
        """The body id of a part."""
        return self.parts.index(part) + 1

    def qpos(self, part: str) -> slice:
        """The part's coordinates in ``qpos``: x, y, z (m) and the angle (rad)."""
        i = self.parts.index(part)
        return slice(4 * i, 4 * i + 4)

    def weld(self, part: str) -> int:
        """The equality id of the weld that holds a part."""
        return self.parts.index(part)

    def site(self, part: str) -> int:
        """The site id of the part's grip site (the tool's site is the last one)."""
        return self.parts.index(part)


def storage_poses(task_model: TaskModel) -> dict[str, Pose]:
    """Every part's localised storage pose in the robot frame (inch, radians)."""
    table = task_model.scene.parts_table
    return {t.part.name: table_to_robot(t.storage.localised, table) for t in task_model.tasks}


def _metres(points: Sequence[Sequence[float]], shift: Sequence[float] = (0.0, 0.0)) -> list:
    return [((float(x) + shift[0]) * INCH, (float(y) + shift[1]) * INCH) for x, y in points]


def _add_prisms(
    spec: mujoco.MjSpec,
    body: mujoco.MjsBody,
    polygon: Sequence[tuple[float, float]],
    top: float,
    params: PhysicsParameters,
    owner: tuple[str, float],
    owners: list[str],
) -> None:
    """The convex pieces of ``polygon`` (metres) as prism geoms of ``body``, ``top`` tall:
    a rectangle as a box (MuJoCo's box collider is exact and several times faster),
    any other piece as the convex mesh of its prism's vertices.  ``owner`` is the
    body's name and Coulomb coefficient."""
    for piece in convex_pieces(polygon):
        geom = _add_geom(body, params, owner, owners)
        box = _rectangle(piece)
        if box is not None:
            (cx, cy), (hx, hy), angle = box
            geom.type = mujoco.mjtGeom.mjGEOM_BOX
            geom.size = [hx, hy, top / 2]
            geom.pos = [cx, cy, top / 2]
            geom.quat = [math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)]
        else:
            _make_convex(spec, geom, prism_vertices(piece, 0.0, top))


def _make_convex(spec: mujoco.MjSpec, geom: mujoco.MjsGeom, vertices: Sequence[float]) -> None:
    """Make ``geom`` the convex hull of ``vertices`` (flat x, y, z list, metres): the one
    shape a convex piece of any part, planar or 3-D, becomes."""
    mesh = spec.add_mesh()
    mesh.name = f"m{geom.name[1:]}"
    mesh.uservert = list(vertices)
    geom.type = mujoco.mjtGeom.mjGEOM_MESH
    geom.meshname = mesh.name


def _add_geom(
    body: mujoco.MjsBody, params: PhysicsParameters, owner: tuple[str, float], owners: list[str]
) -> mujoco.MjsGeom:
    """A geom of ``owner`` (name, Coulomb coefficient) with the scene's material and
    contact settings (its shape is set by the caller), named by its index in ``owners``."""
    geom = body.add_geom()
    geom.name = f"g{len(owners)}"
    geom.density = params.density
    geom.friction = [owner[1], 0.0, 0.0]
    geom.condim = 3
    # listed from CONTACT_PRESENCE_TOLERANCE apart (a pair sums its geoms' gaps), force
    # only when touching (margin 0)
    geom.margin, geom.gap = 0.0, CONTACT_PRESENCE_TOLERANCE * INCH / 2
    geom.solref = [params.contact_timeconst, 1.0]
    owners.append(owner[0])
    return geom


def _rectangle(piece: Sequence[tuple[float, float]]):
    """``(centre, half sizes, angle)`` of a piece that is a rectangle, else None."""
    if len(piece) != 4:
        return None
    p = np.asarray(piece, dtype=float)
    edges = np.roll(p, -1, axis=0) - p
    lengths = np.linalg.norm(edges, axis=1)
    for i in range(4):
        a, b = edges[i], edges[(i + 1) % 4]
        if abs(float(a @ b)) > 1e-9 * lengths[i] * lengths[(i + 1) % 4]:
            return None
    angle = math.atan2(edges[0][1], edges[0][0])
    return tuple(p.mean(axis=0)), (lengths[0] / 2, lengths[1] / 2), angle


def fixture_names(spec: SceneSpec) -> dict[tuple[str, str], str]:
    """A unique name per fixture: its own, or ``table.name`` when two tables share it."""
    tables = (spec.parts_table, spec.work_table)
    names = [f.name for t in tables for f in t.fixtures]
    taken = set(p.name for p in spec.parts) | set(o.name for o in spec.obstacles)
    return {
        (t.name, f.name): f.name
        if names.count(f.name) == 1 and f.name not in taken
        else f"{t.name}.{f.name}"
        for t in tables
        for f in t.fixtures
    }


def _add_static(spec: mujoco.MjSpec, scene: SceneSpec, params: PhysicsParameters, owners) -> None:
    """Fixtures of both tables and the workspace obstacles, as world geoms."""
    height = params.thickness * INCH
    names = fixture_names(scene)
    table: TableSpec
    for table in (scene.parts_table, scene.work_table):
        origin = table_origin(table)
        for fixture in table.fixtures:
            poly = _metres(fixture.polygon, origin)
            owner = (names[table.name, fixture.name], body_friction(scene, fixture, params))
            _add_prisms(spec, spec.worldbody, poly, height, params, owner, owners)
    tall = (float(scene.robot.safe_height) + params.thickness) * INCH
    for obstacle in scene.obstacles:
        owner = (obstacle.name, body_friction(scene, obstacle, params))
        _add_prisms(spec, spec.worldbody, _metres(obstacle.polygon), tall, params, owner, owners)


def _add_joints(body: mujoco.MjsBody, params: PhysicsParameters) -> None:
    """Slide x, y, z (z stopped by the table) and hinge z, in this order."""
    axes = (("x", 1, (1, 0, 0)), ("y", 1, (0, 1, 0)), ("z", 1, (0, 0, 1)), ("yaw", 0, (0, 0, 1)))
    for name, slide, axis in axes:
        joint = body.add_joint()
        joint.name = f"{body.name}:{name}"
        joint.type = mujoco.mjtJoint.mjJNT_SLIDE if slide else mujoco.mjtJoint.mjJNT_HINGE
        joint.axis = list(axis)
        if name == "z":
            joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            joint.range = [0.0, 10.0]
            joint.solref_limit = [params.contact_timeconst, 1.0]  # the table is as hard


def _shrunk(polygon: Sequence[tuple[float, float]], clearance: float) -> list:
    """The polygon moved in by ``clearance`` on every side (mitred corners)."""
    if clearance == 0:
        return list(polygon)
    inner = Polygon(polygon).buffer(-clearance, join_style="mitre")
    if inner.geom_type != "Polygon" or inner.is_empty:
        raise InvalidGeometryError(f"a part is too thin for the clearance {clearance} inch")
    return list(inner.exterior.coords[:-1])


def _gyration_radius(polygon: Sequence[tuple[float, float]]) -> float:
    """The polar radius of gyration (same unit as the polygon) about its frame's origin."""
    area = polar = 0.0
    n = len(polygon)
    for i in range(n):
        (x0, y0), (x1, y1) = polygon[i], polygon[(i + 1) % n]
        cross = x0 * y1 - x1 * y0
        area += cross / 2
        polar += cross * (x0 * x0 + x0 * x1 + x1 * x1 + y0 * y0 + y0 * y1 + y1 * y1) / 12
    return math.sqrt(abs(polar / area))


def _add_gripper(spec: mujoco.MjSpec, scene: SceneSpec, parts: Sequence[str], params) -> None:
    """The tool (a mocap body with a site) and one inactive weld per part."""
    tool = spec.worldbody.add_body()
    tool.name = "tool"
    tool.mocap = True
    tool.pos = [_HOME[0] * INCH, _HOME[1] * INCH, float(scene.robot.safe_height) * INCH]
    tool.add_site().name = "tool"
    for name in parts:
        weld = spec.add_equality()
        weld.name = f"grasp:{name}"
        weld.type = mujoco.mjtEq.mjEQ_WELD
        weld.objtype = mujoco.mjtObj.mjOBJ_SITE
        weld.name1, weld.name2 = "tool", f"grip:{name}"
        weld.active = False
        weld.solref = [params.weld_timeconst, 1.0]


def build_model(
    task_model: TaskModel,
    starts: Mapping[str, Pose] | None = None,
    params: PhysicsParameters | None = None,
) -> BuiltModel:
    """The MuJoCo model of ``task_model``'s scene with its parts at ``starts``.

    Parameters
    ----------
    task_model
        The plan; its scene gives the tables, fixtures, obstacles and parts.
    starts
        Each part's start pose (robot frame, inch); by default its localised storage
        pose (:func:`storage_poses`).
    params
        The physical parameters (default :class:`PhysicsParameters`); their
        ``friction`` and ``table_friction``, when set, override the scene's
        (:mod:`~apo_sym.physics.friction`).
    """
    params = PhysicsParameters() if params is None else params
    scene = task_model.scene
    starts = storage_poses(task_model) if starts is None else starts
    spec = mujoco.MjSpec()
    spec.modelname = "apo_sym"
    spec.option.timestep = params.timestep
    spec.option.gravity = [0.0, 0.0, -_GRAVITY]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER  # no damping to integrate
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    owners: list[str] = []
    parts = tuple(t.part.name for t in task_model.tasks)
    polygons = {
        t.part.name: tuple((float(x), float(y)) for x, y in t.part.polygon)
        for t in task_model.tasks
    }
    specs = {t.part.name: t.part for t in task_model.tasks}
    for name in parts:
        body = spec.worldbody.add_body()
        body.name = name
        _add_joints(body, params)
        _add_prisms(
            spec,
            body,
            _metres(_shrunk(polygons[name], params.clearance)),
            params.thickness * INCH,
            params,
            (name, body_friction(scene, specs[name], params)),
            owners,
        )
        body.add_site().name = f"grip:{name}"
    _add_static(spec, scene, params, owners)
    _add_gripper(spec, scene, parts, params)
    # a diverging state is an error to report, not one for MuJoCo to reset silently
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    try:
        model = spec.compile()
    except ValueError as exc:  # MuJoCo's compiler refuses the geometry
        raise InvalidGeometryError(f"MuJoCo cannot build the scene's model: {exc}") from None
    model.site_sameframe[:] = 0  # grip sites are moved at run time: never skip their pose
    on_table = {name: table_friction(scene, specs[name], params) for name in parts}
    friction = {}
    for i, name in enumerate(parts):
        weight = on_table[name] * float(model.body_mass[i + 1]) * _GRAVITY
        radius = _gyration_radius(polygons[name]) * INCH
        friction[name] = (weight, weight, weight * radius)
    tables = tuple(
        (
            t.name,
            tuple(
                (float(x) + table_origin(t)[0], float(y) + table_origin(t)[1]) for x, y in t.outline
            ),
        )
        for t in (scene.parts_table, scene.work_table)
    )
    # compiled geoms are ordered by body (the world's first): map them back by name
    owner = tuple(owners[int(model.geom(g).name[1:])] for g in range(model.ngeom))
    start = np.zeros(model.nq)
    for i, name in enumerate(parts):
        pose = starts[name]
        start[4 * i : 4 * i + 4] = [
            float(pose.x) * INCH,
            float(pose.y) * INCH,
            0.0,
            float(pose.theta),
        ]
    coefficients = {owner[g]: float(model.geom_friction[g][0]) for g in range(model.ngeom)}
    return BuiltModel(
        model, spec, parts, owner, polygons, tables, friction, start, coefficients, on_table
    )


def initial_data(built: BuiltModel) -> tuple[Any, Any]:
    """A copy of the model to run (a ``mujoco.MjModel``: a run changes its grip sites and
    frictions) and a fresh ``mujoco.MjData`` at the start poses, every part resting
    (table friction on)."""
    model = copy.copy(built.model)
    data = mujoco.MjData(model)
    data.qpos[:] = built.start
    for i, name in enumerate(built.parts):
        model.dof_frictionloss[[4 * i, 4 * i + 1, 4 * i + 3]] = built.table_friction[name]
    mujoco.mj_forward(model, data)
    return model, data
