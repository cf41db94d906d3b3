"""Contact-configuration files: their formats and readers.

=============  ========  ==================================================================
format         read      content
=============  ========  ==================================================================
``json``       whole     ``{"configurations": [{"label": "L-part", "contacts": [{"point":
                         [0, 0], "normal": [0, 1]}, ...]}, ...]}``; a bare list of
                         configurations, a configuration as just its list of contacts, a
                         contact as ``[[px, py], [nx, ny]]``.  A coordinate is a JSON
                         integer or a string such as ``"3/5"`` or ``"0.25"`` (exact), or a
                         number with a fraction or exponent such as ``0.5`` (a float).
``csv``        whole     A header ``config,px,py,nx,ny``, then one contact per line; lines
                         of one ``config`` label form one configuration, in order of first
                         appearance, and a label with four empty fields is a configuration
                         without contacts.  A field is exact when it is an integer or
                         ``p/q`` and a float otherwise; ``#`` lines and blank lines are
                         skipped.
``npy``        streamed  A real array of shape ``(N, m, 4)``: configuration, contact slot,
                         ``px, py, nx, ny``; a slot of four NaN is an absent contact.  Read
                         memory-mapped once its header is checked against the file
                         (:func:`~apo_sym.core.npyfile.open_npy`: pickles are refused).
``parquet``    streamed  Columns ``config, px, py, nx, ny`` (labels, then numbers), one
                         contact per row, the rows of one configuration consecutive.  Read
                         by record batches (needs pyarrow).
=============  ========  ==================================================================

Spatial configurations (contacts with 3-D points and normals) are the same formats
with a third coordinate, recognised by their content (:func:`file_dimension`): JSON
contacts of three coordinates each; the CSV header ``config,px,py,pz,nx,ny,nz``; an
``.npy`` array of shape ``(N, m, 6)`` (``px, py, pz, nx, ny, nz``, six NaN for an
absent contact); Parquet columns ``config, px, py, pz, nx, ny, nz``.  Whole spatial
files are read by :func:`read_spatial_configurations`, streamed ones by
:func:`stream_configurations` (chunks of 3-D arrays).

A whole file is UTF-8 text (a byte-order mark is accepted) of at most
:data:`INPUT_SIZE_LIMIT` bytes, nested at most 100 levels deep, read into
:class:`Configuration` objects of validated contacts: :func:`read_configurations`.
A streamed file is read in chunks (by default of :data:`STREAM_CHUNK`
configurations, at most :data:`STREAM_CHUNK_SLOTS` contact slots) as float arrays,
with bounded memory: :func:`stream_configurations`; each slot is four NaN or four
finite numbers with a non-zero normal.  The format is the file's extension unless
named.

Every malformed file raises one :class:`~apo_sym.errors.InputFileError` naming the
file, the line or entry and the field.

:data:`CONFIGURATION_READERS` and :data:`STREAM_READERS` map each format name to
its reader, so a new format is one entry (the ``apo-sym classify --format``
choices are their names).
"""

from __future__ import annotations

import csv
import json
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from apo_sym._io import check_structure, error_reason, input_file, read_text_limited
from apo_sym.core.contact import Contact
from apo_sym.core.npyfile import open_npy
from apo_sym.errors import ApoSymError, InputFileError, InvalidInputError
from apo_sym.exact import parse_rational

__all__ = [
    "CONFIGURATION_READERS",
    "INPUT_SIZE_LIMIT",
    "STREAM_CHUNK",
    "STREAM_CHUNK_SLOTS",
    "STREAM_READERS",
    "Configuration",
    "ConfigurationChunk",
    "ConfigurationStream",
    "file_dimension",
    "file_format",
    "read_configurations",
    "read_spatial_configurations",
    "stream_configurations",
]

#: Largest configuration file read whole (bytes).
INPUT_SIZE_LIMIT = 64 * 2**20

#: Configurations per chunk of a streamed (.npy, Parquet) input.
STREAM_CHUNK = 65536
#: Most contact slots in one chunk of a streamed input, and in one Parquet
#: configuration (4 Mi slots: 128 MiB of coordinates), so a wide file still streams
#: in bounded memory.
STREAM_CHUNK_SLOTS = 2**22

_HEADER = ["config", "px", "py", "nx", "ny"]
_SPATIAL_HEADER = ["config", "px", "py", "pz", "nx", "ny", "nz"]
_HEADERS = {2: _HEADER, 3: _SPATIAL_HEADER}  # contact dimension -> columns
_FIELD_LIMIT = 4300  # characters of one CSV number: Python's default limit on int digits

_Triple = tuple[Fraction | int | float, ...]
_SpatialConfiguration = tuple[str, list[tuple[_Triple, _Triple]]]  # label, (point, normal)s


@dataclass
class Configuration:
    """One configuration read from a file.

    Attributes
    ----------
    label
        Its label: the ``label`` (JSON) or ``config`` (CSV) field, else its index.
    contacts
        Its validated :class:`~apo_sym.core.Contact` objects, in file order.
    where
        Where it stands in the file (``"c.csv: line 3"``, ``"c.json:
        configurations[2]"``), for error messages.
    """

    label: str
    contacts: list[Contact]
    where: str

    @property
    def exact(self) -> bool:
        """Whether every coordinate is exact (the configuration is classified exactly)."""
        return all(c.exact for c in self.contacts)


@dataclass(frozen=True)
class ConfigurationChunk:
    """Consecutive configurations of a streamed file, as float arrays."""

    #: The configurations' labels: their indices (``.npy``) or ``config`` values (Parquet).
    labels: Sequence[Any]
    #: ``(n, m, d)`` contact points (``d = 2``, or 3 for spatial), NaN for an absent contact.
    points: np.ndarray
    #: ``(n, m, d)`` contact normals, NaN for an absent contact.
    normals: np.ndarray


@dataclass(frozen=True)
class ConfigurationStream:
    """The configurations of a streamed file, read as it is iterated (once).

    Iterating gives :class:`ConfigurationChunk` objects; a malformed configuration
    further on raises when its chunk is read.
    """

    chunks: Iterator[ConfigurationChunk]
    #: Number of configurations, when the format knows it before reading (``.npy``).
    total: int | None
    #: Dimension of the contacts' points and normals: 2 (planar) or 3 (spatial).
    dimension: int = 2

    def __iter__(self) -> Iterator[ConfigurationChunk]:
        return self.chunks


def file_format(path: str | Path, fmt: str | None = None) -> str:
    """*fmt*, or the format named by the extension of *path*.

    >>> file_format("data/Run.CSV"), file_format("x.txt", "json")
    ('csv', 'json')
    """
    return fmt or Path(path).suffix.lower().lstrip(".")


def file_dimension(path: str | Path, fmt: str | None = None) -> int:
    """3 when *path* holds spatial configurations (3-D contacts), else 2.

    Told by the content: an ``.npy`` array's last axis (6), the Parquet columns or
    CSV header with ``pz``, JSON contacts of three coordinates.  A file that is
    neither is 2, and its reader reports what is wrong with it.

    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "c.csv"
    >>> _ = p.write_text("config,px,py,pz,nx,ny,nz\\na,0,0,0,0,0,1\\n")
    >>> file_dimension(p)
    3
    """
    path = input_file(path)
    fmt = file_format(path, fmt)
    try:
        if fmt == "npy":
            shape = np.load(path, mmap_mode="r", allow_pickle=False).shape
            return 3 if len(shape) == 3 and shape[2] == 6 else 2
        if fmt == "parquet":
            import pyarrow.parquet as pq

            names = pq.ParquetFile(path).schema_arrow.names
            return 3 if sorted(names) == sorted(_SPATIAL_HEADER) else 2
        if fmt == "csv":
            return 3 if _csv_header(path) == _SPATIAL_HEADER else 2
    except Exception:  # unreadable: the format's reader names the problem
        return 2
    if fmt == "json":
        try:
            return 2 if read_spatial_configurations(path) is None else 3
        except InputFileError:  # 3-D contacts, one of them bad: the spatial reader names it
            return 3
    return 2


def _csv_header(path: Path) -> list[str]:
    """The fields of the first line that is neither blank nor a ``#`` comment."""
    with open(path, encoding="utf-8-sig") as handle:
        for line in iter(lambda: handle.readline(_FIELD_LIMIT * 8), ""):
            if line.strip() and not line.lstrip().startswith("#"):
                return [h.strip() for h in next(csv.reader([line]))]
    return []


def read_configurations(path: str | Path, fmt: str | None = None) -> list[Configuration]:
    """Read and validate the configurations of a whole-file (JSON, CSV) configuration file.

    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "c.csv"
    >>> _ = p.write_text("config,px,py,nx,ny\\na,0,0,0,1\\na,3/5,0,0,1\\n")
    >>> [(c.label, len(c.contacts), c.exact) for c in read_configurations(p)]
    [('a', 2, True)]

    Raises
    ------
    InputFileError
        Naming the line (CSV) or entry (JSON) and the field at fault, or the
        format when it is not one of :data:`CONFIGURATION_READERS` (naming every
        format, the streamed ones of :data:`STREAM_READERS` too).
    """
    path = input_file(path)
    fmt = file_format(path, fmt)
    reader = CONFIGURATION_READERS.get(fmt)
    if fmt in STREAM_READERS:
        raise InputFileError(f"{path}: .{fmt} is a streamed format; use stream_configurations")
    if reader is None:  # every format a configuration file can have, streamed ones too
        known = ", ".join(f".{name}" for name in (*CONFIGURATION_READERS, *STREAM_READERS))
        raise InputFileError(f"{path}: cannot tell the format; use {known} or --format")
    return reader(read_text_limited(path, INPUT_SIZE_LIMIT, "configuration file"), path)


def stream_configurations(
    path: str | Path, fmt: str | None = None, *, chunk: int = STREAM_CHUNK
) -> ConfigurationStream:
    """Open a streamed (``.npy``, Parquet) configuration file, *chunk* configurations at a time.

    The file is opened and its layout checked at once; the configurations are read
    as the stream is iterated.

    Raises
    ------
    InputFileError
        For a file that cannot be read as its format, or of the wrong layout.
    InvalidInputError
        For a *chunk* that is not a positive integer.
    """
    path = input_file(path)
    fmt = file_format(path, fmt)
    if fmt not in STREAM_READERS:
        known = ", ".join(f".{name}" for name in STREAM_READERS)
        raise InputFileError(f"{path}: {fmt!r} is not a streamed format ({known})")
    if isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1:
        raise InvalidInputError(f"chunk must be a positive number of configurations, got {chunk}")
    # a chunk never holds more than STREAM_CHUNK_SLOTS contacts, so never more configurations
    return STREAM_READERS[fmt](path, min(chunk, STREAM_CHUNK_SLOTS))


# --- JSON -------------------------------------------------------------------------------


class _JsonFloat(float):
    """A JSON number written with a fraction or exponent: a float, marked as such."""


def _bad_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a coordinate (coordinates must be finite)")


def _read_json(text: str, path: Path) -> list[Configuration]:
    try:
        data = json.loads(text, parse_float=_JsonFloat, parse_constant=_bad_constant)
    except json.JSONDecodeError as exc:
        raise InputFileError(f"{path}: line {exc.lineno} column {exc.colno}: {exc.msg}") from None
    except RecursionError:
        raise InputFileError(f"{path}: nested too deeply to read") from None
    except ValueError as exc:  # e.g. an integer of more digits than Python reads
        raise InputFileError(f"{path}: {_value_problem(exc)}") from None
    check_structure(data, str(path))
    if isinstance(data, dict):
        if "configurations" not in data:
            raise InputFileError(f'{path}: expected an object with "configurations" or a list')
        data = data["configurations"]
    if not isinstance(data, list):
        raise InputFileError(f"{path}: configurations must be a list, got {type(data).__name__}")
    return [_json_configuration(item, k, path) for k, item in enumerate(data)]


def _value_problem(exc: ValueError) -> str:
    if "integer string conversion" in str(exc):
        return f"an integer of more than {sys.get_int_max_str_digits()} digits (the limit)"
    return " ".join(str(exc).split())


def _json_configuration(item: Any, k: int, path: Path) -> Configuration:
    where = f"{path}: configurations[{k}]"
    label = str(k)
    if isinstance(item, dict):
        unknown = set(item) - {"label", "contacts"}
        if unknown or "contacts" not in item:
            raise InputFileError(
                f'{where}: expected keys "label" (optional) and "contacts", got {sorted(item)}'
            )
        label = str(item.get("label", label))
        item = item["contacts"]
    if not isinstance(item, list):
        raise InputFileError(f"{where}: contacts must be a list, got {type(item).__name__}")
    contacts = [_json_contact(c, f"{where}.contacts[{j}]") for j, c in enumerate(item)]
    return Configuration(label, contacts, where)


def _json_contact(item: Any, where: str) -> Contact:
    if isinstance(item, dict):
        if set(item) != {"point", "normal"}:
            raise InputFileError(f'{where}: expected keys "point" and "normal", got {sorted(item)}')
        point, normal = item["point"], item["normal"]
    elif isinstance(item, list) and len(item) == 2:
        point, normal = item
    else:
        raise InputFileError(f'{where}: expected {{"point": [x, y], "normal": [x, y]}}')
    coords = []
    for name, pair in (("point", point), ("normal", normal)):
        if not isinstance(pair, list) or len(pair) != 2:
            raise InputFileError(f"{where}.{name}: expected two coordinates [x, y], got {pair!r}")
        coords.append([_json_number(v, f"{where}.{name}") for v in pair])
    (px, py), (nx, ny) = coords
    try:
        return Contact((px, py), (nx, ny))
    except ApoSymError as exc:
        raise InputFileError(f"{where}: {exc}") from None


def _json_number(value: Any, where: str) -> Fraction | int | float:
    if isinstance(value, bool) or value is None:
        raise InputFileError(f"{where}: expected a number, got {json.dumps(value)}")
    if isinstance(value, _JsonFloat):
        return float(value)
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        try:
            return parse_rational(value, "coordinate")
        except ApoSymError as exc:
            raise InputFileError(f"{where}: {exc}") from None
    raise InputFileError(f"{where}: expected a number, got {type(value).__name__}")


# --- spatial JSON -------------------------------------------------------------------------


def read_spatial_configurations(
    path: str | Path, fmt: str | None = None
) -> list[_SpatialConfiguration] | None:
    """The ``(label, [(point, normal), ...])`` of a JSON or CSV file whose contacts are 3-D.

    The JSON layout is the planar one with three coordinates per point and
    normal; the CSV one has the header ``config,px,py,pz,nx,ny,nz`` (a label with
    six empty fields is a configuration without contacts).  ``None`` when the file
    is not a spatial configuration file (its contacts are planar, or it is
    malformed in a way :func:`read_configurations` reports precisely); the
    contacts are validated by whoever uses them.

    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "c.csv"
    >>> _ = p.write_text("config,px,py,pz,nx,ny,nz\\nbox,0,0,0,0,0,1\\nbox,2,0,0,0,0,0.5\\n")
    >>> [(label, len(contacts), contacts[1][1][2]) for label, contacts in
    ...  read_spatial_configurations(p)]
    [('box', 2, 0.5)]

    Raises
    ------
    InputFileError
        For a contact that is neither 2-D nor 3-D, a 2-D contact among 3-D ones, or
        a bad coordinate.
    """
    path = input_file(path)
    if file_format(path, fmt) == "csv":
        return _read_spatial_csv(path)
    data = _spatial_data(path)
    if isinstance(data, dict):
        data = data.get("configurations")
    if not isinstance(data, list):
        return None
    out = []
    planar = None  # where the first 2-D contact is
    for k, item in enumerate(data):
        label = str(k)
        if isinstance(item, dict):
            label = str(item.get("label", label))
            item = item.get("contacts")
        if not isinstance(item, list):
            return None
        contacts = []
        for j, c in enumerate(item):
            where = f"{path}: configurations[{k}].contacts[{j}]"
            contact = _spatial_contact(c, where)
            if contact is None:
                planar = planar or where
            else:
                contacts.append(contact)
        out.append((label, contacts))
    if planar is not None and any(c for _, c in out):
        raise InputFileError(f"{planar}: a 2-D contact in a file of 3-D contacts")
    return out if out and planar is None and all(c for _, c in out) else None


def _spatial_data(path: Path) -> Any:
    """The parsed JSON of *path*, or None where the planar reader reports the problem."""
    try:
        text = read_text_limited(path, INPUT_SIZE_LIMIT, "configuration file")
    except InputFileError:
        return None
    try:
        return json.loads(text, parse_float=_JsonFloat, parse_constant=_bad_constant)
    except (ValueError, RecursionError):  # JSONDecodeError is a ValueError
        return None


def _spatial_contact(item: Any, where: str) -> tuple[_Triple, _Triple] | None:
    if isinstance(item, dict) and set(item) == {"point", "normal"}:
        point, normal = item["point"], item["normal"]
    elif isinstance(item, list) and len(item) == 2:
        point, normal = item
    else:
        return None
    if not (isinstance(point, list) and isinstance(normal, list)):
        return None
    if len(point) != 3 or len(normal) != 3:
        if len(point) == 2 and len(normal) == 2:
            return None
        raise InputFileError(
            f"{where}: expected 3-D point and normal (or 2-D ones, a planar file), got "
            f"{len(point)} and {len(normal)} coordinates"
        )
    return (
        tuple(_json_number(v, f"{where}.point") for v in point),
        tuple(_json_number(v, f"{where}.normal") for v in normal),
    )


def _read_spatial_csv(path: Path) -> list[_SpatialConfiguration] | None:
    """The configurations of a CSV file with the spatial header, else None."""
    text = read_text_limited(path, INPUT_SIZE_LIMIT, "configuration file")
    lines = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines or [h.strip() for h in next(csv.reader([lines[0][1]]))] != _SPATIAL_HEADER:
        return None
    configs: dict[str, list[tuple[_Triple, _Triple]]] = {}
    for n, line in lines[1:]:
        where = f"{path}: line {n}"
        fields = [f.strip() for f in next(csv.reader([line]))]
        if len(fields) != len(_SPATIAL_HEADER):
            raise InputFileError(
                f"{where}: expected {len(_SPATIAL_HEADER)} fields ({','.join(_SPATIAL_HEADER)}), "
                f"got {len(fields)}"
            )
        if not fields[0]:
            raise InputFileError(f"{where}, field config: the label is empty")
        contacts = configs.setdefault(fields[0], [])
        if any(fields[1:]):  # else a configuration without contacts
            values = [
                _csv_number(v, f"{where}, field {h}", 6)
                for v, h in zip(fields[1:], _SPATIAL_HEADER[1:], strict=True)
            ]
            contacts.append((tuple(values[:3]), tuple(values[3:])))
    return list(configs.items())


# --- CSV --------------------------------------------------------------------------------


def _read_csv(text: str, path: Path) -> list[Configuration]:
    lines = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    headers = f"{','.join(_HEADER)} (or, spatial, {','.join(_SPATIAL_HEADER)})"
    if not lines:
        raise InputFileError(f"{path}: empty file; expected the header {headers}")
    n, header = lines[0]
    if _csv_fields(header, f"{path}: line {n}") != _HEADER:
        raise InputFileError(f"{path}: line {n}: expected the header {headers}")
    configs: dict[str, Configuration] = {}
    for n, line in lines[1:]:
        _csv_line(line, f"{path}: line {n}", configs)
    return list(configs.values())


def _csv_line(line: str, where: str, configs: dict[str, Configuration]) -> None:
    """Add the contact of one CSV line to its configuration in *configs*."""
    fields = _csv_fields(line, where)
    if len(fields) != len(_HEADER):
        raise InputFileError(
            f"{where}: expected {len(_HEADER)} fields ({','.join(_HEADER)}), got {len(fields)}"
        )
    label, values = fields[0], fields[1:]
    if not label:
        raise InputFileError(f"{where}, field config: the label is empty")
    config = configs.setdefault(label, Configuration(label, [], where))
    if not any(values):
        return  # a configuration without contacts
    numbers = [
        _csv_number(v, f"{where}, field {h}") for v, h in zip(values, _HEADER[1:], strict=True)
    ]
    try:
        px, py, nx, ny = numbers
        config.contacts.append(Contact((px, py), (nx, ny)))
    except ApoSymError as exc:
        raise InputFileError(f"{where}: {exc}") from None


def _csv_fields(line: str, where: str) -> list[str]:
    try:
        return [f.strip() for f in next(csv.reader([line]))]
    except csv.Error as exc:  # e.g. a field beyond the csv module's size limit
        raise InputFileError(f"{where}: not a CSV line ({exc})") from None


def _csv_number(text: str, where: str, count: int = 4) -> Fraction | float:
    if not text:
        raise InputFileError(f"{where}: empty (a contact needs all {count} coordinates)")
    if "_" in text:
        raise InputFileError(f"{where}: not a number: {text!r} (no digit separators)")
    if len(text) > _FIELD_LIMIT:
        raise InputFileError(f"{where}: a number of {len(text)} characters (limit {_FIELD_LIMIT})")
    try:
        if any(ch in text for ch in ".eE") or text.lower().lstrip("+-") in ("inf", "nan"):
            return float(text)
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise InputFileError(f"{where}: not a number: {text!r}") from None


# --- streamed: .npy and Parquet -----------------------------------------------------------


def _npy_stream(path: Path, chunk: int) -> ConfigurationStream:
    data = open_npy(path)
    if data.ndim != 3 or data.shape[2] not in (4, 6) or data.dtype.kind not in "fiu":
        raise InputFileError(
            f"{path}: expected a real array of shape (N, m, 4) (px, py, nx, ny) or, spatial, "
            f"(N, m, 6) (px, py, pz, nx, ny, nz), got {data.dtype} {data.shape}"
        )
    d = data.shape[2] // 2
    rows = _rows_per_chunk(chunk, data.shape[1])

    def generate() -> Iterator[ConfigurationChunk]:
        for start in range(0, data.shape[0], rows):
            block = np.array(data[start : start + rows], dtype=np.float64)
            labels = range(start, start + len(block))
            _check_block(block, labels, path, d)
            yield ConfigurationChunk(labels, block[..., :d], block[..., d:])

    return ConfigurationStream(generate(), data.shape[0], d)


def _rows_per_chunk(chunk: int, width: int) -> int:
    """Configurations per chunk: *chunk*, fewer when they have many contact slots each."""
    return max(1, min(chunk, STREAM_CHUNK_SLOTS // max(width, 1)))


def _check_block(block: np.ndarray, labels: Sequence[Any], path: Path, d: int = 2) -> None:
    """Refuse a contact slot that is neither all NaN (absent) nor ``2 d`` finite numbers with
    a non-zero normal, naming the configuration by its label (the streamed formats' rule)."""
    absent = np.isnan(block).all(axis=2)
    bad_values = ~absent & ~np.isfinite(block).all(axis=2)
    zero_normal = ~absent & (block[..., d:] == 0).all(axis=2)
    for mask, problem in (
        (bad_values, "a coordinate is NaN or infinite (an absent contact is all NaN)"),
        (zero_normal, "the normal is zero"),
    ):
        if mask.any():
            k, j = (int(i) for i in np.argwhere(mask)[0])
            raise InputFileError(f"{path}: configuration {labels[k]!r}, contact {j}: {problem}")


def _parquet_stream(path: Path, chunk: int) -> ConfigurationStream:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise InputFileError(
            f"{path}: reading Parquet needs pyarrow (pip install 'apo-sym[parquet]')"
        ) from None
    try:
        reader = pq.ParquetFile(path)
        schema = reader.schema_arrow
        names = schema.names
    except (pa.ArrowException, OSError, UnicodeDecodeError) as exc:  # a name not UTF-8 too
        raise InputFileError(f"{path}: not a readable Parquet file ({error_reason(exc)})") from None
    d = next((d for d, header in _HEADERS.items() if sorted(names) == sorted(header)), None)
    if d is None:
        raise InputFileError(
            f"{path}: expected the columns {','.join(_HEADER)} or, spatial, "
            f"{','.join(_SPATIAL_HEADER)}, got {names}"
        )
    for name in _HEADERS[d]:
        kind = schema.field(name).type
        numeric = pa.types.is_integer(kind) or pa.types.is_floating(kind)
        if (name != "config" and not numeric) or pa.types.is_nested(kind):
            wanted = "labels (strings or integers)" if name == "config" else "numbers"
            raise InputFileError(f"{path}: column {name} holds {kind}, not {wanted}")
    rows = _parquet_rows(reader, chunk, path, pa.ArrowException, _HEADERS[d])
    return ConfigurationStream(_group_rows(rows, chunk, path, d), None, d)


def _parquet_rows(
    reader: Any, chunk: int, path: Path, arrow_error: type[Exception], header: list[str]
) -> Iterator[tuple]:
    batches = reader.iter_batches(batch_size=chunk, columns=header)
    while True:
        try:
            batch = next(batches, None)
            columns = None if batch is None else batch.to_pydict()
        except (arrow_error, OSError, UnicodeDecodeError) as exc:  # a damaged page, when read
            raise InputFileError(f"{path}: unreadable Parquet data ({error_reason(exc)})") from None
        if columns is None:
            return
        yield from zip(*(columns[h] for h in header), strict=True)


def _group_rows(
    rows: Iterator[tuple], chunk: int, path: Path, d: int = 2
) -> Iterator[ConfigurationChunk]:
    """Chunks of at most *chunk* configurations from contact rows
    ``(label, point..., normal...)`` of *d*-dimensional points and normals.

    Consecutive rows of one label form one configuration; a chunk is yielded only
    when the next configuration starts, since the last one may continue.  A chunk
    also ends at :data:`STREAM_CHUNK_SLOTS` contacts, and one configuration may
    have no more.
    """
    labels: list = []
    contacts: list[list[list[float]]] = []
    slots = 0
    for label, *coords in rows:
        if not labels or label != labels[-1]:
            if len(labels) >= chunk or slots >= STREAM_CHUNK_SLOTS:
                yield _pack(labels, contacts, path, d)
                labels, contacts, slots = [], [], 0
            labels.append(label)
            contacts.append([])
        if any(v is None for v in coords):
            raise InputFileError(f"{path}: configuration {label!r}: a missing coordinate")
        if len(contacts[-1]) >= STREAM_CHUNK_SLOTS:
            raise InputFileError(
                f"{path}: configuration {label!r}: more than {STREAM_CHUNK_SLOTS} contacts "
                "(STREAM_CHUNK_SLOTS)"
            )
        contacts[-1].append([float(v) for v in coords])
        slots += 1
    if labels:
        yield _pack(labels, contacts, path, d)


def _pack(
    labels: list, contacts: list[list[list[float]]], path: Path, d: int
) -> ConfigurationChunk:
    width = max((len(c) for c in contacts), default=0)
    block = np.full((len(contacts), width, 2 * d), np.nan)
    for k, c in enumerate(contacts):
        if c:
            block[k, : len(c)] = c
    _check_block(block, labels, path, d)
    return ConfigurationChunk(labels, block[..., :d], block[..., d:])


#: Whole-file formats: name → reader of the file's text, ``reader(text, path)``.
CONFIGURATION_READERS: dict[str, Callable[[str, Path], list[Configuration]]] = {
    "json": _read_json,
    "csv": _read_csv,
}

#: Streamed formats: name → opener, ``opener(path, chunk)``.
STREAM_READERS: dict[str, Callable[[Path, int], ConfigurationStream]] = {
    "npy": _npy_stream,
    "parquet": _parquet_stream,
}
