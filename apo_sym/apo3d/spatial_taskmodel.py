"""The 3-D task model: per part, its key frames and the steps between them.

The spatial sibling of :mod:`apo_sym.apo.taskmodel`, with the same :class:`Stage` and
:class:`Basis`: disassembly at the parts table (off the storage), the global move
(up to the safe height, across, down), and assembly through the observed key frames.
Poses are exact :class:`~apo_sym.solids.SpatialPose` s in the robot frame (the table
frame moved by the table's origin); motions are exact
:class:`~apo_sym.apo3d.spatial_motions.SpatialMotion` s in the robot frame.

A step's basis is a planar :class:`Basis`, or :class:`SpatialBasis`
``DERIVED_NOT_GRADUAL``: the spatial graph's derivation found and executed the
transition, but M4 left it out (it does not decrease the contacts gradually).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from fractions import Fraction

from apo_sym.apo.taskmodel import Basis, Stage
from apo_sym.apo3d.spatial_motions import SpatialMotion
from apo_sym.apo3d.spatial_recognition import SpatialKeyFrame
from apo_sym.apo3d.spatial_spec import SpatialPartSpec, SpatialSceneSpec, SpatialTableSpec
from apo_sym.solids import SpatialPose

__all__ = [
    "SpatialBasis",
    "SpatialGlobalMove",
    "SpatialPartTask",
    "SpatialStep",
    "SpatialTaskModel",
    "table_pose",
]


class SpatialBasis(StrEnum):
    """A basis of a 3-D step beyond the planar :class:`Basis` (its value is the name in
    the plan's text and JSON)."""

    #: Derived and executed by the spatial graph's derivation (M5) but skipped by M4,
    #: which keeps only gradual decreases of the contacts: a known, proved motion, not
    #: an edge (``skipped`` in the certificate).
    DERIVED_NOT_GRADUAL = "derived, not gradual"


def table_pose(table: SpatialTableSpec, pose: SpatialPose) -> SpatialPose:
    """A pose in *table*'s frame as a pose in the robot frame (exact).

    >>> from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE, spatial_scene_from_data
    >>> t = spatial_scene_from_data(EXAMPLE_SPATIAL_SCENE).work_table
    >>> [float(v) for v in table_pose(t, SpatialPose()).translation]
    [20.0, 0.0, 0.0]
    """
    return SpatialPose(translation=table.origin).compose(pose)


@dataclass(frozen=True)
class SpatialGlobalMove:
    """Part poses (robot frame) the move passes through: up to the safe height, a turn
    there when the orientations differ, across, and down."""

    waypoints: tuple[SpatialPose, ...]
    motions: tuple[SpatialMotion, ...]


@dataclass(frozen=True, kw_only=True)
class SpatialStep:
    """One transition of a part's 3-D task model (built with keywords only).

    Attributes
    ----------
    stage, basis
        Where it happens and why it is possible (:class:`~apo_sym.apo.taskmodel.Stage`,
        :class:`~apo_sym.apo.taskmodel.Basis` or :class:`SpatialBasis`).
    source, target
        The spatial states' names before and after.
    label, macro
        The spatial graph's macro label (``T1``, ``R3``; ``obs`` for a motion planned
        from the observations; ``move`` for the global move) and its name.
    motion
        The exact motion (robot frame), or the :class:`SpatialGlobalMove`.
    start, end
        The part's poses before and after (robot frame).
    in_graph
        False when the observed transition between two states is not an edge of the
        derived spatial graph (it is planned as observed; flagged unless its basis is
        :attr:`SpatialBasis.DERIVED_NOT_GRADUAL`).
    kept
        The contacts the motion keeps, as ``"body: kind"`` texts.
    mode
        The robot's mode for it: ``free``, ``guarded`` (a contact is made) or
        ``compliant`` (contacts are kept, none made).
    note
        Why the motion is not the observed one, when it is not (an approach from free
        space no observation shows, a detaching move), else None.
    """

    stage: Stage
    source: str
    target: str
    label: str
    macro: str
    motion: SpatialMotion | SpatialGlobalMove
    start: SpatialPose
    end: SpatialPose
    basis: Basis | SpatialBasis = Basis.GRAPH
    in_graph: bool = True
    kept: tuple[str, ...] = ()
    mode: str = "free"
    note: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "stage", Stage(self.stage))
        basis = self.basis
        known = basis in {b.value for b in Basis}
        object.__setattr__(self, "basis", Basis(basis) if known else SpatialBasis(basis))


@dataclass(frozen=True)
class SpatialPartTask:
    """The task model of one part: its key frames (table frames), grasp, steps and the
    readings near each key frame (``near``: label -> texts)."""

    part: SpatialPartSpec
    grasp: tuple[Fraction, Fraction, Fraction]
    storage: SpatialKeyFrame
    frames: tuple[SpatialKeyFrame, ...]
    steps: tuple[SpatialStep, ...]
    near: dict[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def final(self) -> SpatialKeyFrame:
        """The recognised final key frame."""
        return self.frames[-1]


@dataclass(frozen=True)
class SpatialTaskModel:
    """The 3-D task model of a scene: one :class:`SpatialPartTask` per observation, in
    assembly order, and the safe height (inch, robot frame) of the global moves."""

    scene: SpatialSceneSpec
    tasks: tuple[SpatialPartTask, ...]
    safe_height: Fraction
