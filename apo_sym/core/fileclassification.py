"""Classifying a configuration file: the contact state of every configuration in it.

:func:`classify_file` reads a file of any format of :mod:`apo_sym.core.configfile`.
A configuration whose coordinates are all exact is classified exactly
(:func:`~apo_sym.core.classify`); those with any float coordinate go together
through one call of the vectorised numeric classifier
(:func:`~apo_sym.core.decide_batch`, tolerance ``tol``), their exact coordinates
rounded to floats.  A streamed file (``.npy``, Parquet) is numeric throughout.

:func:`classify_chunks` classifies a streamed file chunk by chunk instead, with
bounded memory, for files too large to hold their results.

Files of spatial configurations are classified by :mod:`apo_sym.spatial.files`
(which uses the same readers and result types); here they are refused by name.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from apo_sym._io import input_file
from apo_sym.core.classification import classify
from apo_sym.core.configfile import (
    STREAM_CHUNK,
    STREAM_READERS,
    Configuration,
    ConfigurationChunk,
    ConfigurationStream,
    file_format,
    read_configurations,
    stream_configurations,
)
from apo_sym.core.numeric import (
    DEFAULT_TOLERANCE,
    STATE_CODES,
    BatchDecision,
    check_tol,
    classify_batch,
    decide_batch,
)
from apo_sym.core.states import State
from apo_sym.errors import ApoSymError, InputFileError

__all__ = [
    "ClassifiedChunk",
    "ClassifiedConfiguration",
    "ClassifiedStream",
    "FileClassification",
    "classify_chunks",
    "classify_file",
]


@dataclass(frozen=True)
class ClassifiedConfiguration:
    """The contact state of one configuration of a file.

    Attributes
    ----------
    label
        The configuration's label in the file.
    state
        Its contact state.
    exact
        True: decided in exact arithmetic; False: by the numeric classifier.
    n_contacts
        Its number of contacts.
    maintained
        Indices of the contacts that every feasible motion keeps closed.
    maintained_by_translations
        Indices of the contacts that every feasible translation keeps closed.
    """

    label: str
    state: State
    exact: bool
    n_contacts: int
    maintained: tuple[int, ...]
    maintained_by_translations: tuple[int, ...]

    @property
    def name(self) -> str:
        """The state's name, e.g. ``"A1"``."""
        return self.state.value

    def as_dict(self) -> dict[str, Any]:
        """The JSON object of ``apo-sym classify --json`` for this configuration."""
        return {
            "label": self.label,
            "state": self.name,
            "exact": self.exact,
            "contacts": self.n_contacts,
            "maintained": list(self.maintained),
            "maintained_by_translations": list(self.maintained_by_translations),
        }


@dataclass(frozen=True)
class FileClassification:
    """The result of :func:`classify_file`: one :class:`ClassifiedConfiguration` each, in order.

    Iterating, ``len`` and indexing go over :attr:`configurations`.
    """

    path: Path
    #: The tolerance of the numeric decisions.
    tol: float
    configurations: tuple[ClassifiedConfiguration, ...]

    def __iter__(self) -> Iterator[ClassifiedConfiguration]:
        return iter(self.configurations)

    def __len__(self) -> int:
        return len(self.configurations)

    def __getitem__(self, index: int) -> ClassifiedConfiguration:
        return self.configurations[index]

    def as_dict(self) -> dict[str, Any]:
        """The JSON object printed by ``apo-sym classify --json``."""
        return {"tolerance": self.tol, "configurations": [c.as_dict() for c in self]}


@dataclass(frozen=True)
class ClassifiedChunk:
    """The states of one :class:`~apo_sym.core.configfile.ConfigurationChunk` of a streamed file."""

    #: The configurations' labels, as in the chunk.
    labels: Sequence[Any]
    #: ``(n,)`` state names, as :func:`~apo_sym.core.classify_batch` returns them.
    names: np.ndarray


@dataclass(frozen=True)
class ClassifiedStream:
    """The result of :func:`classify_chunks`: iterate once for its :class:`ClassifiedChunk`."""

    chunks: Iterator[ClassifiedChunk]
    #: Number of configurations, when the format knows it before reading (``.npy``).
    total: int | None

    def __iter__(self) -> Iterator[ClassifiedChunk]:
        return self.chunks


def classify_file(
    path: str | Path,
    *,
    fmt: str | None = None,
    tol: float = DEFAULT_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
    chunk: int = STREAM_CHUNK,
) -> FileClassification:
    """The contact state of every configuration in a configuration file.

    Parameters
    ----------
    path
        A file in one of the formats of :mod:`apo_sym.core.configfile`.
    fmt
        Its format (a key of :data:`~apo_sym.core.configfile.CONFIGURATION_READERS`
        or :data:`~apo_sym.core.configfile.STREAM_READERS`); by default its extension.
    tol, workers, backend
        Of the numeric classifier, as for :func:`~apo_sym.core.classify_batch`.
    chunk
        Configurations read at a time from a streamed file.

    Raises
    ------
    InputFileError
        For a malformed file, naming the line or entry and the field.
    InvalidInputError
        For a bad tolerance.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "c.csv"
    >>> _ = p.write_text("config,px,py,nx,ny\\na,0,0,0,1\\na,3/5,0,0,1\\nb,0.0,0,0,1\\n")
    >>> [(c.label, c.name, c.exact) for c in classify_file(p)]
    [('a', 'A1', True), ('b', 'A', False)]
    """
    path = input_file(path)
    tol = check_tol(tol)
    options = {"tol": tol, "workers": workers, "backend": backend}
    if file_format(path, fmt) in STREAM_READERS:
        stream = _planar(stream_configurations(path, fmt, chunk=chunk), path)
        results = [r for c in stream for r in _classify_chunk(c, **options)]
    else:
        results = _classify_configurations(read_configurations(path, fmt), **options)
    return FileClassification(path, tol, tuple(results))


def classify_chunks(
    path: str | Path,
    *,
    fmt: str | None = None,
    chunk: int = STREAM_CHUNK,
    tol: float = DEFAULT_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
) -> ClassifiedStream:
    """Classify a streamed (``.npy``, Parquet) file *chunk* configurations at a time.

    The file is opened and checked at once; each chunk is read and classified
    (:func:`~apo_sym.core.classify_batch`) as the result is iterated.

    Raises
    ------
    InputFileError
        For a file that is not a streamed configuration file, or malformed.
    InvalidInputError
        For a bad tolerance or chunk size.
    """
    tol = check_tol(tol)
    stream = _planar(stream_configurations(path, fmt, chunk=chunk), input_file(path))
    chunks = (
        ClassifiedChunk(
            c.labels, classify_batch(c.points, c.normals, tol=tol, workers=workers, backend=backend)
        )
        for c in stream
    )
    return ClassifiedStream(chunks, stream.total)


def _planar(stream: ConfigurationStream, path: Path) -> ConfigurationStream:
    if stream.dimension != 2:
        raise InputFileError(
            f"{path}: holds spatial configurations (3-D contacts); classify it with "
            "apo_sym.spatial.classify_file or apo-sym classify"
        )
    return stream


def _classify_configurations(
    configs: list[Configuration], **options: Any
) -> list[ClassifiedConfiguration]:
    """The exact configurations one by one, then the float ones in one batch; in file order."""
    results = [_classify_exact(c) if c.exact else None for c in configs]
    numeric = [k for k, c in enumerate(configs) if not c.exact]
    if numeric:
        decided = _classify_numeric([configs[k] for k in numeric], **options)
        for k, r in zip(numeric, decided, strict=True):
            results[k] = r
    return [r for r in results if r is not None]


def _classify_exact(config: Configuration) -> ClassifiedConfiguration:
    r = classify(config.contacts)
    return ClassifiedConfiguration(
        config.label,
        r.state,
        True,
        len(config.contacts),
        r.maintained,
        r.maintained_by_translations,
    )


def _classify_numeric(
    configs: list[Configuration], **options: Any
) -> list[ClassifiedConfiguration]:
    width = max(len(c.contacts) for c in configs)
    points = np.full((len(configs), width, 2), np.nan)
    normals = np.full((len(configs), width, 2), np.nan)
    for row, config in enumerate(configs):
        for j, c in enumerate(config.contacts):
            try:  # the exact contacts of a float configuration are rounded
                px, py, nx, ny = c.as_floats()
            except ApoSymError as exc:
                raise InputFileError(f"{config.where}: contact {j}: {exc}") from None
            points[row, j], normals[row, j] = (px, py), (nx, ny)
    batch = decide_batch(points, normals, **options)
    return [_from_batch(batch, row, c.label, len(c.contacts)) for row, c in enumerate(configs)]


def _classify_chunk(chunk: ConfigurationChunk, **options: Any) -> list[ClassifiedConfiguration]:
    batch = decide_batch(chunk.points, chunk.normals, **options)
    absent = np.isnan(chunk.points).all(axis=2) & np.isnan(chunk.normals).all(axis=2)
    counts = (~absent).sum(axis=1)
    return [
        _from_batch(batch, row, str(label), int(counts[row]))
        for row, label in enumerate(chunk.labels)
    ]


def _from_batch(batch: BatchDecision, row: int, label: str, n: int) -> ClassifiedConfiguration:
    return ClassifiedConfiguration(
        label,
        STATE_CODES[batch.codes[row]],
        False,
        n,
        _indices(batch.maintained[row]),
        _indices(batch.maintained_by_translations[row]),
    )


def _indices(mask: np.ndarray) -> tuple[int, ...]:
    return tuple(int(i) for i in np.flatnonzero(mask))
