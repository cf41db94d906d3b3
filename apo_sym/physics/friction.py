"""The Coulomb friction coefficients of a physics run: from the scene, or overridden.

A scene file may give a ``friction`` (every body's) and a part or fixture its own
(:class:`~apo_sym.apo.scene_spec.SceneSpec`); without them the defaults
:data:`~apo_sym.apo.scene_spec.DEFAULT_FRICTION` (between bodies) and
:data:`~apo_sym.apo.scene_spec.DEFAULT_TABLE_FRICTION` (on the tables) apply.
:class:`~apo_sym.physics.parameters.PhysicsParameters` ``friction`` and
``table_friction``, when set, win over the scene: the first replaces the
coefficient of every part, fixture and obstacle (not the tables'), the second that
of every part on every table.

The pair rule is MuJoCo's: two bodies in contact take the larger of their two
coefficients (:func:`pair_friction`), which MuJoCo applies itself from the geoms'
frictions.  A part on a table takes the larger of the table's and, when it has
one, its own; a part without its own takes the table's (so the defaults keep
tables and parts apart).

Examples
--------
>>> from apo_sym.apo.scenefile import scene_from_data, EXAMPLE_MINIMAL_SCENE
>>> from apo_sym.physics.parameters import PhysicsParameters
>>> data = {**EXAMPLE_MINIMAL_SCENE, "friction": 0.5}
>>> data["parts"] = [{**EXAMPLE_MINIMAL_SCENE["parts"][0], "friction": 0.75}]
>>> scene = scene_from_data(data)
>>> block, fence = scene.parts[0], scene.parts_table.fixtures[0]
>>> body_friction(scene, block), body_friction(scene, fence), table_friction(scene, block)
(0.75, 0.5, 0.75)
>>> pair_friction(body_friction(scene, block), body_friction(scene, fence))
0.75
>>> override = PhysicsParameters(friction=0.2)
>>> body_friction(scene, block, override), table_friction(scene, block, override)
(0.2, 0.5)
"""

from __future__ import annotations

from apo_sym.apo.scene_spec import Fixture, PartSpec, SceneSpec
from apo_sym.physics.parameters import PhysicsParameters

__all__ = ["body_friction", "pair_friction", "table_friction"]


def body_friction(
    scene: SceneSpec, body: PartSpec | Fixture, params: PhysicsParameters | None = None
) -> float:
    """The Coulomb coefficient of a part, fixture or obstacle: ``params.friction`` when
    set, else the body's own, else the scene's (or the default)."""
    if params is not None and params.friction is not None:
        return float(params.friction)
    return float(scene.body_friction if body.friction is None else body.friction)


def table_friction(
    scene: SceneSpec, part: PartSpec, params: PhysicsParameters | None = None
) -> float:
    """The Coulomb coefficient of ``part`` resting on a table: ``params.table_friction``
    when set, else the scene's table coefficient, or the part's own when it has a
    larger one (and ``params.friction``, which does not reach the tables, is unset)."""
    if params is not None and params.table_friction is not None:
        return float(params.table_friction)
    table = float(scene.table_friction)
    if part.friction is None or (params is not None and params.friction is not None):
        return table
    return pair_friction(table, float(part.friction))


def pair_friction(a: float, b: float) -> float:
    """The coefficient of a contact between bodies of coefficients ``a`` and ``b``: the
    larger (MuJoCo's rule for geoms of equal priority)."""
    return max(a, b)
