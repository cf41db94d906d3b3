"""Classifying a file of spatial configurations: the state of every configuration in it.

The formats are those of :mod:`apo_sym.core.configfile` with 3-D points and normals
(JSON contacts of three coordinates, the CSV header ``config,px,py,pz,nx,ny,nz``, an
``.npy`` array of shape ``(N, m, 6)``, Parquet columns ``config, px, py, pz, nx,
ny, nz``), told apart from planar files by their content
(:func:`~apo_sym.core.configfile.file_dimension`).

:func:`classify_spatial_file` classifies a whole file: a configuration whose
coordinates are all exact exactly (:func:`~apo_sym.spatial.classify`), those with
any float together in one call of :func:`~apo_sym.spatial.decide_batch` (tolerance
``tol``, their exact coordinates rounded to floats), so each gets the state
:func:`~apo_sym.spatial.classify` gives it.  A streamed file (``.npy``, Parquet) is
numeric throughout; :func:`classify_spatial_chunks` classifies it chunk by chunk
with bounded memory.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from apo_sym._io import input_file
from apo_sym.core import (
    STREAM_CHUNK,
    STREAM_READERS,
    ClassifiedChunk,
    ClassifiedConfiguration,
    ClassifiedStream,
    ConfigurationStream,
    FileClassification,
    check_tol,
    file_format,
    read_spatial_configurations,
    stream_configurations,
)
from apo_sym.errors import ApoSymError, InputFileError
from apo_sym.spatial.batch import SPATIAL_STATE_CODES, SpatialBatchDecision, decide_batch
from apo_sym.spatial.classification import classify
from apo_sym.spatial.contact import SpatialContact
from apo_sym.spatial.states import SpatialState
from apo_sym.spatial.tolerance import DEFAULT_SPATIAL_TOLERANCE

__all__ = [
    "ClassifiedSpatialConfiguration",
    "SpatialFileClassification",
    "classify_spatial_chunks",
    "classify_spatial_file",
]


@dataclass(frozen=True)
class ClassifiedSpatialConfiguration(ClassifiedConfiguration):
    """The spatial contact state of one configuration of a file: the planar result's
    fields and JSON (:class:`~apo_sym.core.ClassifiedConfiguration`), with ``state``
    a :class:`~apo_sym.spatial.SpatialState`, decided exactly or by the tolerant float
    decision, and the label an ``.npy`` file's index."""

    state: SpatialState  # type: ignore[assignment]

    @property
    def name(self) -> str:
        """The state's name, e.g. ``"A1"``."""
        return self.state.name


@dataclass(frozen=True)
class SpatialFileClassification(FileClassification):
    """The result of :func:`classify_spatial_file`, one
    :class:`ClassifiedSpatialConfiguration` per configuration in order; otherwise a
    :class:`~apo_sym.core.FileClassification` (iteration, ``len``, indexing, JSON)."""


def classify_spatial_file(
    path: str | Path,
    *,
    fmt: str | None = None,
    tol: float = DEFAULT_SPATIAL_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
    chunk: int = STREAM_CHUNK,
) -> SpatialFileClassification:
    """The spatial contact state of every configuration in a file of spatial configurations.

    Parameters
    ----------
    path
        A spatial configuration file (see the module docstring).
    fmt
        Its format (``json``, ``csv``, ``npy``, ``parquet``); by default its extension.
    tol, workers, backend
        Of the float decision, as for :func:`~apo_sym.spatial.classify_batch`.
    chunk
        Configurations read at a time from a streamed file.

    Raises
    ------
    InputFileError
        For a file that is not a spatial configuration file, or malformed (naming
        the line or entry, or the configuration, and what is wrong).
    InvalidInputError
        For a bad tolerance.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "c.csv"
    >>> _ = p.write_text("config,px,py,pz,nx,ny,nz\\n"
    ...                  "box,0,0,0,0,0,1\\nbox,2,0,0,0,0,1\\nbox,0,2,0,0,0,1\\n"
    ...                  "noisy,0,0,0,0,0,1\\nnoisy,2,0,0,1e-9,0,1\\nnoisy,0,2,0,0,1e-9,1\\n")
    >>> [(c.label, c.name, c.exact) for c in classify_spatial_file(p)]
    [('box', 'A2', True), ('noisy', 'A2', False)]
    """
    path = input_file(path)
    tol = check_tol(tol)
    options = {"tol": tol, "workers": workers, "backend": backend}
    if file_format(path, fmt) in STREAM_READERS:
        stream = _spatial_stream(path, fmt, chunk)
        results = [r for c in stream for r in _from_arrays(c.labels, c.points, c.normals, options)]
    else:
        results = _classify_configurations(_read_whole(path, fmt), path, options)
    return SpatialFileClassification(path, tol, tuple(results))


def classify_spatial_chunks(
    path: str | Path,
    *,
    fmt: str | None = None,
    chunk: int = STREAM_CHUNK,
    tol: float = DEFAULT_SPATIAL_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
) -> ClassifiedStream:
    """Classify a streamed spatial file (``.npy``, Parquet) *chunk* configurations at a time.

    The file is opened and checked at once; each chunk is read and classified
    (:func:`~apo_sym.spatial.classify_batch`) as the result is iterated, so memory
    stays bounded by the chunk.

    Raises
    ------
    InputFileError
        For a file that is not a streamed spatial configuration file, or malformed.
    InvalidInputError
        For a bad tolerance or chunk size.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import numpy as np
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "c.npy"
    >>> data = np.full((3, 2, 6), np.nan)
    >>> data[:, 0] = (0, 0, 0, 0, 0, 1)
    >>> data[2, 1] = (0, 0, 1, 0, 0, -1)
    >>> np.save(p, data)
    >>> [c.names.tolist() for c in classify_spatial_chunks(p, chunk=2)]
    [['A', 'A'], ['C']]
    """
    tol = check_tol(tol)
    stream = _spatial_stream(input_file(path), fmt, chunk)

    def chunks() -> Iterator[ClassifiedChunk]:
        for c in stream:
            d = decide_batch(
                c.points, c.normals, tol=tol, workers=workers, backend=backend,
                with_maintained=False,
            )  # fmt: skip
            yield ClassifiedChunk(c.labels, d.names)

    return ClassifiedStream(chunks(), stream.total)


def _spatial_stream(path: Path, fmt: str | None, chunk: int) -> ConfigurationStream:
    stream = stream_configurations(path, fmt, chunk=chunk)
    if stream.dimension != 3:
        raise InputFileError(
            f"{path}: holds planar configurations (2-D contacts), not spatial ones; classify "
            "it with apo_sym.core.classify_file"
        )
    return stream


def _read_whole(path: Path, fmt: str | None) -> list[tuple[str, list[SpatialContact], str]]:
    """``(label, contacts, where)`` of a whole (JSON, CSV) spatial file, contacts validated."""
    configs = read_spatial_configurations(path, fmt)
    if configs is None:
        raise InputFileError(
            f"{path}: not a file of spatial configurations (JSON contacts of three coordinates "
            "each, or the CSV header config,px,py,pz,nx,ny,nz)"
        )
    out = []
    for k, (label, raw) in enumerate(configs):
        pairs: list[Any] = raw  # coordinates as read; SpatialContact validates them
        where = f"{path}: configuration {label!r}"
        contacts = []
        for j, (point, normal) in enumerate(pairs):
            try:
                contacts.append(SpatialContact(point, normal))
            except ApoSymError as exc:
                raise InputFileError(f"{where}: contact {j}: {exc}") from None
        out.append((label if label else str(k), contacts, where))
    return out


def _classify_configurations(
    configs: list[tuple[str, list[SpatialContact], str]], path: Path, options: dict[str, Any]
) -> list[ClassifiedSpatialConfiguration]:
    """The exact configurations one by one, then the float ones in one batch; in file order."""
    results: list[ClassifiedSpatialConfiguration | None] = [None] * len(configs)
    numeric = []
    for k, (label, contacts, _) in enumerate(configs):
        if all(c.exact for c in contacts):
            e = classify(contacts)
            results[k] = ClassifiedSpatialConfiguration(
                label, e.state, True, len(contacts), e.maintained, e.maintained_by_translations
            )
        else:
            numeric.append(k)
    if numeric:
        width = max(len(configs[k][1]) for k in numeric)
        points = np.full((len(numeric), width, 3), np.nan)
        normals = np.full((len(numeric), width, 3), np.nan)
        for row, k in enumerate(numeric):
            for j, c in enumerate(configs[k][1]):
                try:  # the exact coordinates of a float configuration are rounded
                    points[row, j], normals[row, j] = c.point, c.normal
                except OverflowError:
                    raise InputFileError(
                        f"{configs[k][2]}: contact {j}: an exact coordinate too large for a "
                        "float, in a configuration with float coordinates"
                    ) from None
        labels = [configs[k][0] for k in numeric]
        for k, r in zip(numeric, _from_arrays(labels, points, normals, options), strict=True):
            results[k] = r
    return [r for r in results if r is not None]


def _from_arrays(
    labels: Any, points: np.ndarray, normals: np.ndarray, options: dict[str, Any]
) -> list[ClassifiedSpatialConfiguration]:
    batch = decide_batch(points, normals, **options)
    counts = (~np.isnan(points).all(axis=2)).sum(axis=1)
    return [
        _from_batch(batch, row, str(label), int(counts[row])) for row, label in enumerate(labels)
    ]


def _from_batch(
    batch: SpatialBatchDecision, row: int, label: str, n: int
) -> ClassifiedSpatialConfiguration:
    return ClassifiedSpatialConfiguration(
        label,
        SPATIAL_STATE_CODES[batch.codes[row]],
        False,
        n,
        tuple(int(i) for i in np.flatnonzero(batch.maintained[row])),
        tuple(int(i) for i in np.flatnonzero(batch.maintained_by_translations[row])),
    )
