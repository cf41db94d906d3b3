"""Input files of the mode enumerator: ``.npz`` matrices and contact-configuration files.

An ``.npz`` file holds the matrices of the contact_modes and CMGMP test files:
``A`` (``n × d``, ``A x ≤ 0`` feasible), ``b`` (zeros) and optionally ``T``
(``n·k × d`` tangent rows); its floats are made exact by the simplest-rational
rule (:data:`~apo_sym.modes.SNAP_TOLERANCE`).  Any other file is a
contact-configuration file of :mod:`apo_sym.core.configfile` (JSON or CSV), whose
JSON contacts may also be spatial, ``{"point": [x, y, z], "normal": [x, y, z]}``.
:func:`file_modes` enumerates the modes of either.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from apo_sym.core.configfile import file_format, read_configurations, read_spatial_configurations
from apo_sym.errors import ApoSymError, InputFileError, InvalidInputError
from apo_sym.modes.contacts import contact_modes
from apo_sym.modes.enumeration import ModeSet, enumerate_modes
from apo_sym.modes.matrix import SNAP_TOLERANCE

__all__ = ["FileModes", "file_modes", "is_matrix_file", "load_npz", "modes_from_npz"]


@dataclass(frozen=True)
class FileModes:
    """The modes of one configuration of a file (or of its matrices)."""

    #: The configuration's label (the file's stem for an ``.npz`` file).
    label: str
    modes: ModeSet
    #: ``"planar"`` or ``"spatial"`` contacts, or ``"matrices"`` (``.npz``).
    kind: str


def is_matrix_file(path: str | Path) -> bool:
    """Whether :func:`file_modes` reads *path* as ``.npz`` matrices (by its extension).

    >>> is_matrix_file("box.NPZ"), is_matrix_file("box.json")
    (True, False)
    """
    return Path(path).suffix.lower() == ".npz"


def file_modes(
    path: str | Path, *, friction: bool = False, planes: int | None = None
) -> Iterator[FileModes]:
    """The modes of every configuration in a file, or of the matrices of an ``.npz`` file.

    Each configuration's modes are enumerated (:func:`~apo_sym.modes.contact_modes`)
    when the iterator reaches it.

    Parameters
    ----------
    path
        An ``.npz`` file, or a JSON or CSV configuration file.
    friction
        Also split kept contacts into sticking and sliding (ss modes); for an
        ``.npz`` file, by the rows ``T``.
    planes
        Sliding planes of spatial contacts (planar contacts have one tangent, an
        ``.npz`` file its rows ``T``).

    Raises
    ------
    InputFileError
        For a malformed file.
    ApoSymError
        The error of :func:`~apo_sym.modes.contact_modes` for a configuration,
        naming the file and the configuration.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "box.csv"
    >>> _ = p.write_text("config,px,py,nx,ny\\nbox,0,0,0,1\\nbox,1,0,0,1\\n")
    >>> [(f.label, len(f.modes), f.kind) for f in file_modes(p)]
    [('box', 4, 'planar')]
    """
    path = Path(path)
    if is_matrix_file(path):
        yield FileModes(path.stem, modes_from_npz(path, friction=friction), "matrices")
        return
    for label, contacts, kind in _configurations(path):
        try:
            ms = contact_modes(
                contacts, friction=friction, planes=planes if kind == "spatial" else None
            )
        except ApoSymError as exc:
            raise type(exc)(f"{path}: configuration {label}: {exc}") from None
        yield FileModes(label, ms, kind)


def _configurations(path: Path) -> list[tuple[str, list[Any], str]]:
    """``(label, contacts, kind)`` of every configuration: spatial JSON, else planar."""
    if file_format(path) == "json":
        spatial = read_spatial_configurations(path)
        if spatial is not None:
            return [(label, contacts, "spatial") for label, contacts in spatial]
    return [(c.label, c.contacts, "planar") for c in read_configurations(path)]


def load_npz(path: str | Path) -> tuple[Any, Any, Any]:
    """``(A, b, T)`` from an ``.npz`` file (``T`` is ``None`` when absent).

    Raises
    ------
    InputFileError
        For an unreadable file, a missing ``A``, a non-zero ``b`` or bad shapes.
    """
    import numpy as np

    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {key: data[key] for key in data.files}
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{path}: not a readable .npz file ({exc})") from None
    if "A" not in arrays:
        raise InputFileError(f"{path}: expected an array A (n x d, A x <= 0 feasible)")
    A = arrays["A"]
    if A.ndim != 2 or A.shape[0] == 0:
        raise InputFileError(f"{path}: A must be a non-empty 2-D array, got shape {A.shape}")
    b = arrays.get("b")
    if b is not None:
        if b.size not in (0, A.shape[0]) or np.any(b != 0):
            raise InputFileError(
                f"{path}: b must be zeros of length {A.shape[0]} (modes of a cone)"
            )
    T = arrays.get("T")
    if T is not None and T.size == 0:
        T = None
    if T is not None and (T.ndim != 2 or T.shape[1] != A.shape[1] or T.shape[0] % A.shape[0]):
        raise InputFileError(
            f"{path}: T must be (n*k) x {A.shape[1]} with n = {A.shape[0]}, got shape {T.shape}"
        )
    return A, b, T


def modes_from_npz(
    path: str | Path,
    *,
    friction: bool = True,
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
) -> ModeSet:
    """:func:`~apo_sym.modes.enumerate_modes` of the matrices in an ``.npz`` file (``A x ≤ 0``).

    With ``friction=False`` the tangent rows ``T`` are ignored (cs modes only).
    """
    A, _, T = load_npz(path)
    try:
        return enumerate_modes(
            A,
            T if friction else None,
            feasible="le",
            include_zero=include_zero,
            include_separating=include_separating,
            snap=snap,
        )
    except InvalidInputError as exc:
        raise InputFileError(f"{path}: {exc}") from None
