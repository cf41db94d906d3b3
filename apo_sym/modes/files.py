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

import lzma
import struct
import zipfile
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from apo_sym._io import input_file
from apo_sym.core.configfile import (
    CONFIGURATION_READERS,
    file_format,
    read_configurations,
    read_spatial_configurations,
)
from apo_sym.core.npyfile import read_npy_bytes
from apo_sym.errors import ApoSymError, InputFileError, InvalidInputError
from apo_sym.modes.contacts import contact_modes
from apo_sym.modes.enumeration import ModeSet, enumerate_modes
from apo_sym.modes.matrix import SNAP_TOLERANCE, SnappedEntry, as_exact_matrix

__all__ = [
    "NPZ_SIZE_LIMIT",
    "FileModes",
    "StoredModes",
    "file_modes",
    "is_matrix_file",
    "load_npz",
    "modes_from_npz",
    "stored_modes",
]

#: Largest ``.npz`` file read, and largest total of its arrays once unpacked (bytes).
NPZ_SIZE_LIMIT = 64 * 2**20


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
    path: str | Path,
    *,
    friction: bool = False,
    planes: int | None = None,
    cs: str | None = None,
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
    cs
        Only the sliding modes of this cs mode (:func:`~apo_sym.modes.enumerate_modes`).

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
    path = input_file(path)
    if is_matrix_file(path):
        yield FileModes(path.stem, modes_from_npz(path, friction=friction, cs=cs), "matrices")
        return
    for label, contacts, kind in _configurations(path):
        try:
            ms = contact_modes(
                contacts,
                friction=friction,
                planes=planes if kind == "spatial" else None,
                cs=cs,
            )
        except ApoSymError as exc:
            raise type(exc)(f"{path}: configuration {label}: {exc}") from None
        yield FileModes(label, ms, kind)


def _configurations(path: Path) -> list[tuple[str, list[Any], str]]:
    """``(label, contacts, kind)`` of every configuration: spatial JSON, else planar."""
    fmt = file_format(path)
    if fmt not in CONFIGURATION_READERS:  # read_configurations would suggest --format
        known = ", ".join(f".{name}" for name in CONFIGURATION_READERS)
        raise InputFileError(f"{path}: cannot tell the format; modes are read from .npz, {known}")
    if fmt == "json":
        spatial = read_spatial_configurations(path)
        if spatial is not None:
            return [(label, contacts, "spatial") for label, contacts in spatial]
    return [(c.label, c.contacts, "planar") for c in read_configurations(path)]


def load_npz(path: str | Path) -> tuple[Any, Any, Any]:
    """``(A, b, T)`` from an ``.npz`` file (``b`` and ``T`` are ``None`` when absent).

    Only the layout is checked here; :func:`modes_from_npz` makes the entries exact
    and refuses a ``b`` that is not 0 (after snapping: the anchors store round-off
    such as ``1.7e-17``).

    The file is read with bounded memory: at most :data:`NPZ_SIZE_LIMIT` bytes,
    compressed or not; each array's header is checked against the bytes that hold
    it before it is read; arrays of Python objects (pickles) are refused, never
    unpickled.  The arrays are read-only.

    Raises
    ------
    InputFileError
        For an unreadable, empty, truncated or damaged file, a missing ``A``, an
        array that does not hold real numbers or bad shapes.
    """
    path = input_file(path)
    arrays = _read_arrays(path)
    if "A" not in arrays:
        raise InputFileError(f"{path}: expected an array A (n x d, A x <= 0 feasible)")
    for name in ("A", "b", "T"):
        array = arrays.get(name)
        if array is not None and array.dtype.kind not in "fiu":
            raise InputFileError(f"{path}: {name} must hold real numbers, got {array.dtype}")
    A = arrays["A"]
    if A.ndim != 2 or A.shape[0] == 0 or A.shape[1] == 0:
        raise InputFileError(f"{path}: A must be a non-empty 2-D array, got shape {A.shape}")
    b = arrays.get("b")
    if b is not None and b.size == 0:
        b = None
    if b is not None and (b.size != A.shape[0] or b.ndim > 2):
        raise InputFileError(
            f"{path}: b must hold one entry per row of A ({A.shape[0]}), got shape {b.shape}"
        )
    T = arrays.get("T")
    if T is not None and T.size == 0:
        T = None
    if T is not None and (T.ndim != 2 or T.shape[1] != A.shape[1] or T.shape[0] % A.shape[0]):
        raise InputFileError(
            f"{path}: T must be (n*k) x {A.shape[1]} with n = {A.shape[0]}, got shape {T.shape}"
        )
    return A, b, T


#: What reading a damaged zip archive raises (zipfile, and its decompressors).
_ZIP_ERRORS = (
    zipfile.BadZipFile,
    zlib.error,
    lzma.LZMAError,
    EOFError,
    OSError,
    ValueError,
    RuntimeError,  # an encrypted member, and an unknown compression (a subclass of it)
    OverflowError,
    struct.error,
)


def _read_arrays(path: Path) -> dict[str, Any]:
    """Every array of an ``.npz`` file (a zip of ``.npy`` members), or one clear error."""
    try:
        size = path.stat().st_size
        if size == 0:
            raise InputFileError(f"{path}: not a readable .npz file (the file is empty)")
        if size > NPZ_SIZE_LIMIT:
            raise InputFileError(f"{path}: larger than {NPZ_SIZE_LIMIT} bytes (the limit); refused")
        with path.open("rb") as f:
            if f.read(6) == b"\x93NUMPY":
                raise InputFileError(f"{path}: not a readable .npz file (a single .npy array?)")
        with zipfile.ZipFile(path) as archive:
            members = {
                info.filename.removesuffix(".npy"): info
                for info in archive.infolist()
                if info.filename.endswith(".npy")
            }
            unpacked = sum(info.file_size for info in members.values())
            if unpacked > NPZ_SIZE_LIMIT:
                raise InputFileError(
                    f"{path}: its arrays unpack to {unpacked} bytes, more than {NPZ_SIZE_LIMIT} "
                    "(the limit); refused"
                )
            data = {name: archive.read(info) for name, info in members.items()}
    except _ZIP_ERRORS as exc:
        raise InputFileError(f"{path}: not a readable .npz file ({_reason(exc)})") from None
    return {name: read_npy_bytes(raw, f"{path}: {name}") for name, raw in data.items()}


def _reason(exc: BaseException) -> str:
    """The error of a failed read on one line (an OSError's reason without its path)."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return " ".join(str(exc).split()) or type(exc).__name__


@dataclass(frozen=True)
class StoredModes:
    """The mode list an anchor stored beside its matrices (CMGMP/modus test files).

    ``cs_modes`` holds one row of ``'c'``/``'s'`` character codes (``uint32``) per cs
    mode; an ss file holds, under each cs string (``"cscs"``), the modus strings of
    that face's ss modes as character codes.  The anchors' ss lists leave out the
    zero twist's mode and the all-separating mode.
    """

    #: ``"cs"`` or ``"ss"``.
    kind: str
    #: Tangent rows per contact of the keys (0 for cs modes).
    k: int
    #: The stored modes as mode keys (:attr:`apo_sym.modes.Mode.key`), in file order.
    keys: tuple[tuple[str, tuple[tuple[int, ...], ...]], ...]


def stored_modes(path: str | Path) -> StoredModes | None:
    """The modes stored in an anchor's ``.npz`` test file, or ``None`` when it has none.

    Raises
    ------
    InputFileError
        For an unreadable file or a stored list that is not of the layout above.
    """
    from apo_sym.modes.formats import from_contact_modes, from_modus

    path = input_file(path)
    arrays = _read_arrays(path)
    A, _, T = load_npz(path)
    n = A.shape[0]
    k = T.shape[0] // n if T is not None else 0
    try:
        if "cs_modes" in arrays:
            rows = [list(_characters(r, path)) for r in _code_rows(arrays["cs_modes"], path)]
            return StoredModes("cs", 0, tuple(from_contact_modes(rows, n)))
        faces = [key for key in arrays if len(key) == n and set(key) <= {"c", "s"}]
        if not faces:
            return None
        keys = []
        for face in faces:
            strings = [_characters(r, path) for r in _code_rows(arrays[face], path)]
            for key in from_modus(strings, n, k):
                if key[0] != face.replace("c", "0").replace("s", "-"):
                    raise InvalidInputError(f"mode {key[0]} stored under the face {face}")
                keys.append(key)
        return StoredModes("ss", k, tuple(keys))
    except InvalidInputError as exc:
        raise InputFileError(f"{path}: stored modes: {exc}") from None


def _code_rows(array: Any, path: Path) -> list[list[int]]:
    if array.ndim != 2 or array.dtype.kind not in "iu":
        raise InputFileError(f"{path}: stored modes must be 2-D character codes")
    return array.tolist()


def _characters(codes: list[int], path: Path) -> str:
    try:
        return "".join(map(chr, codes))
    except (ValueError, OverflowError):
        raise InputFileError(f"{path}: stored modes hold a code that is no character") from None


def modes_from_npz(
    path: str | Path,
    *,
    friction: bool = True,
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
    cs: str | None = None,
) -> ModeSet:
    """:func:`~apo_sym.modes.enumerate_modes` of the matrices in an ``.npz`` file (``A x ≤ 0``).

    Each row ``(A_i, b_i)`` is made exact as one homogeneous row (its ``b_i`` is
    snapped relative to the row, like any entry, and recorded in
    :attr:`~apo_sym.modes.ModeSet.snapped` as matrix ``"b"``); the snapped ``b`` must
    be 0 (modes of a cone).  With ``friction=False`` the tangent rows ``T`` are
    ignored (cs modes only).

    Raises
    ------
    InputFileError
        For a malformed file, a ``b`` that is not 0, or matrices
        :func:`~apo_sym.modes.enumerate_modes` refuses.
    """
    import numpy as np

    A, b, T = load_npz(path)
    n, d = A.shape
    try:
        if b is not None:
            A = np.hstack([A, np.asarray(b).reshape(n, 1)])
        aug = as_exact_matrix(A, "A", snap=snap)
        nonzero = [i for i, row in enumerate(aug.rows) if len(row) > d and row[d] != 0]
        if nonzero:
            i = nonzero[0]
            raise InputFileError(
                f"{path}: b must be 0 (modes of a cone); row {i} has "
                f"b = {float(aug.rows[i][d])!r}, not round-off at the rule ({aug.rule})"
            )
        rows = [row[:d] for row in aug.rows]
        snapped = tuple(
            e if e.col < d else SnappedEntry("b", e.row, 0, e.value, e.exact) for e in aug.snapped
        )
        ms = enumerate_modes(
            rows,
            T if friction else None,
            feasible="le",
            include_zero=include_zero,
            include_separating=include_separating,
            snap=snap,
            cs=cs,
        )
    except InvalidInputError as exc:
        raise InputFileError(f"{path}: {exc}") from None
    rule = aug.rule if ms.rule == "exact input" else ms.rule
    return replace(ms, rule=rule, snapped=snapped + ms.snapped)
