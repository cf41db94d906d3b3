"""``apo-sym classify FILE``: the contact state of every configuration in a file.

File formats (chosen by the extension ``.json`` or ``.csv``, or ``--format``):

JSON
    ``{"configurations": [{"label": "L-part", "contacts": [{"point": [0, 0],
    "normal": [0, 1]}, ...]}, ...]}``.  A bare list of configurations is accepted
    too, a configuration may be just its list of contacts, and a contact may be
    ``[[px, py], [nx, ny]]``.  A coordinate is a JSON integer or a string such as
    ``"3/5"`` or ``"0.25"`` (exact), or a JSON number with a fraction or exponent
    such as ``0.5`` (a float).

CSV
    A header ``config,px,py,nx,ny``, then one contact per line; lines with the
    same ``config`` label form one configuration, in order of first appearance.
    A line with a label and four empty fields is a configuration without
    contacts.  A field is exact when it is an integer or ``p/q`` (``3/5``) and a
    float otherwise (``0.5``, ``1e-3``); digit separators (``1_0``) are refused.
    Blank lines and lines starting with ``#`` are ignored.

A file is UTF-8 text (a byte-order mark is accepted) of at most 64 MiB, nested
at most 100 levels deep.  A configuration with any float coordinate is numeric:
its integers are rounded to floats, and one too large for a float is refused.

NPY (streamed)
    A float or integer array of shape ``(N, m, 4)``: configuration, contact slot,
    ``px, py, nx, ny``; a slot with all four NaN is an absent contact.  Read
    memory-mapped, ``--chunk`` configurations at a time, all numeric.

Parquet (streamed, needs pyarrow)
    Columns ``config, px, py, nx, ny`` (floats), one contact per row, the rows of
    one configuration consecutive (a label met again later starts a new
    configuration).  Read by record batches, all numeric.

Streamed inputs are classified chunk by chunk with bounded memory; each chunk's
lines are printed as soon as it is done, ``--out FILE.npy`` writes the states as a
``(N,)`` array of names instead (to a temporary file renamed into place when
complete), and on a terminal a progress line is shown on stderr.

A configuration whose coordinates are all exact is classified exactly; one with
any float goes, with all the other float configurations of the file, through the
vectorised numeric classifier (tolerance ``--tol``).  Output: one line per
configuration, ``label<TAB>state<TAB>exact|numeric``; ``--json`` prints one JSON
object instead.  A malformed file gives one error line naming the line or entry
and field, and exit status 2.
"""

from __future__ import annotations

import argparse
import csv
import json
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym.errors import ApoSymError, InputFileError

__all__ = ["Configuration", "read_configurations", "register", "run"]

_HEADER = ["config", "px", "py", "nx", "ny"]
#: Largest configuration file read (bytes).
INPUT_SIZE_LIMIT = 64 * 2**20

#: Configurations per chunk of a streamed (.npy, Parquet) input.
STREAM_CHUNK = 65536


@dataclass
class Configuration:
    """One configuration read from a file: its label and contacts."""

    label: str
    contacts: list[Any]  # validated apo_sym Contacts
    where: str  # "line 3" or "configuration 2": for error messages

    @property
    def exact(self) -> bool:
        return all(c.exact for c in self.contacts)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "classify",
        help="classify the contact configurations in a JSON or CSV file",
        description=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("file", type=Path, help="configurations (.json or .csv)")
    p.add_argument("--json", action="store_true", help="machine-readable JSON output")
    p.add_argument(
        "--format",
        choices=["json", "csv", "npy", "parquet"],
        help="file format (default: by extension)",
    )
    p.add_argument("--tol", type=float, default=None, help="tolerance of the numeric classifier")
    p.add_argument(
        "--chunk",
        type=int,
        default=STREAM_CHUNK,
        help=f"configurations per chunk of a streamed input (default {STREAM_CHUNK})",
    )
    p.add_argument("--workers", type=int, default=1, help="threads of the numeric classifier")
    p.add_argument("--out", type=Path, help="streamed input: write the states to this .npy")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from apo_sym.core.classification import classify
    from apo_sym.core.numeric import DEFAULT_TOLERANCE, STATE_CODES, check_tol, decide_batch

    tol = check_tol(DEFAULT_TOLERANCE if args.tol is None else args.tol)
    fmt = args.format or args.file.suffix.lower().lstrip(".")
    if fmt in ("npy", "parquet"):
        return _run_stream(args, fmt, tol)
    if args.out is not None:
        raise InputFileError("--out is for streamed inputs (.npy, .parquet)")
    configs = read_configurations(args.file, args.format)
    results: list[dict[str, Any] | None] = [None] * len(configs)
    numeric = [k for k, c in enumerate(configs) if not c.exact]
    for k, config in enumerate(configs):
        if config.exact:
            r = classify(config.contacts)
            results[k] = _result(config, r.name, True, r.maintained, r.maintained_by_translations)
    if numeric:
        import numpy as np

        width = max(len(configs[k].contacts) for k in numeric)
        points = np.full((len(numeric), width, 2), np.nan)
        normals = np.full((len(numeric), width, 2), np.nan)
        for row, k in enumerate(numeric):
            for j, c in enumerate(configs[k].contacts):
                try:  # the exact contacts of a float configuration are rounded
                    px, py, nx, ny = c.as_floats()
                except ApoSymError as exc:
                    raise InputFileError(f"{configs[k].where}: contact {j}: {exc}") from None
                points[row, j], normals[row, j] = (px, py), (nx, ny)
        batch = decide_batch(points, normals, tol=tol)
        for row, k in enumerate(numeric):
            state = STATE_CODES[batch.codes[row]].value
            keep = tuple(int(i) for i in np.flatnonzero(batch.maintained[row]))
            keep_t = tuple(int(i) for i in np.flatnonzero(batch.maintained_by_translations[row]))
            results[k] = _result(configs[k], state, False, keep, keep_t)
    if args.json:
        print(json.dumps({"tolerance": tol, "configurations": results}, indent=1))
    else:
        for r in results:
            assert r is not None
            print(f"{r['label']}\t{r['state']}\t{'exact' if r['exact'] else 'numeric'}")
    return 0


def _result(config: Configuration, state: str, exact: bool, keep, keep_t) -> dict[str, Any]:
    return {
        "label": config.label,
        "state": state,
        "exact": exact,
        "contacts": len(config.contacts),
        "maintained": list(keep),
        "maintained_by_translations": list(keep_t),
    }


def read_configurations(path: Path, fmt: str | None = None) -> list[Configuration]:
    """Read and validate the configurations of a JSON or CSV file.

    Raises
    ------
    InputFileError
        Naming the line (CSV) or entry (JSON) and the field at fault.
    """
    from apo_sym._io import read_text_limited

    fmt = fmt or path.suffix.lower().lstrip(".")
    if fmt not in ("json", "csv"):
        raise InputFileError(f"{path}: cannot tell the format; use .json or .csv or --format")
    text = read_text_limited(path, INPUT_SIZE_LIMIT, "configuration file")
    return _read_json(text, path) if fmt == "json" else _read_csv(text, path)


# --- JSON -------------------------------------------------------------------------------


def _read_json(text: str, path: Path) -> list[Configuration]:
    from apo_sym._io import check_structure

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
    import sys

    if "integer string conversion" in str(exc):
        return f"an integer of more than {sys.get_int_max_str_digits()} digits (the limit)"
    return " ".join(str(exc).split())


class _JsonFloat(float):
    """A JSON number written with a fraction or exponent: a float, marked as such."""


def _bad_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a coordinate (coordinates must be finite)")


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


def _json_contact(item: Any, where: str) -> Any:
    from apo_sym.core.contact import Contact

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
    try:
        return Contact(tuple(coords[0]), tuple(coords[1]))
    except ApoSymError as exc:
        raise InputFileError(f"{where}: {exc}") from None


def _json_number(value: Any, where: str) -> Fraction | int | float:
    from apo_sym.exact import parse_rational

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


# --- CSV --------------------------------------------------------------------------------


def _read_csv(text: str, path: Path) -> list[Configuration]:
    from apo_sym.core.contact import Contact

    lines = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise InputFileError(f"{path}: empty file; expected the header {','.join(_HEADER)}")
    n, header = lines[0]
    if [h.strip() for h in next(csv.reader([header]))] != _HEADER:
        raise InputFileError(f"{path}: line {n}: expected the header {','.join(_HEADER)}")
    configs: dict[str, Configuration] = {}
    for n, line in lines[1:]:
        fields = [f.strip() for f in next(csv.reader([line]))]
        where = f"{path}: line {n}"
        if len(fields) != len(_HEADER):
            raise InputFileError(
                f"{where}: expected {len(_HEADER)} fields ({','.join(_HEADER)}), got {len(fields)}"
            )
        label, values = fields[0], fields[1:]
        if not label:
            raise InputFileError(f"{where}, field config: the label is empty")
        config = configs.setdefault(label, Configuration(label, [], where))
        if not any(values):
            continue  # a configuration without contacts
        numbers = [
            _csv_number(v, f"{where}, field {h}") for v, h in zip(values, _HEADER[1:], strict=True)
        ]
        try:
            config.contacts.append(Contact(tuple(numbers[:2]), tuple(numbers[2:])))
        except ApoSymError as exc:
            raise InputFileError(f"{where}: {exc}") from None
    return list(configs.values())


_FIELD_LIMIT = 4300  # characters of one CSV number: Python's default limit on int digits


def _csv_number(text: str, where: str) -> Fraction | float:
    if not text:
        raise InputFileError(f"{where}: empty (a contact needs all four coordinates)")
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


# --- streamed inputs: .npy and Parquet ----------------------------------------------------


def _run_stream(args: argparse.Namespace, fmt: str, tol: float) -> int:
    import contextlib
    import sys

    import numpy as np

    from apo_sym._io import atomic_path
    from apo_sym.core.numeric import classify_batch

    if isinstance(args.chunk, bool) or args.chunk < 1:
        raise InputFileError(
            f"--chunk must be a positive number of configurations, got {args.chunk}"
        )
    chunks, total = (_npy_chunks if fmt == "npy" else _parquet_chunks)(args.file, args.chunk)
    progress = sys.stderr.isatty()
    if args.out is not None and total is None:
        raise InputFileError("--out needs an input whose length is known (.npy)")
    with contextlib.ExitStack() as stack:
        out = None
        if args.out is not None:  # written beside --out, renamed into place when complete
            tmp = stack.enter_context(atomic_path(args.out))
            out = np.lib.format.open_memmap(tmp, mode="w+", dtype="<U2", shape=(total,))
        done = 0
        for labels, points, normals in chunks:
            names = classify_batch(points, normals, tol=tol, workers=args.workers)
            if out is not None:
                out[done : done + len(names)] = names
            else:
                sys.stdout.write(
                    "".join(
                        f"{lab}\t{name}\tnumeric\n" for lab, name in zip(labels, names, strict=True)
                    )
                )
                sys.stdout.flush()
            done += len(names)
            if progress:
                shown = f"{done}/{total}" if total is not None else f"{done}"
                sys.stderr.write(f"\rclassified {shown} configurations")
                sys.stderr.flush()
        if progress:
            sys.stderr.write("\n")
        if out is not None:
            out.flush()
            del out  # close the memory map before the rename
    return 0


def _npy_chunks(path: Path, chunk: int):
    import numpy as np

    try:
        data = np.load(path, mmap_mode="r", allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{path}: not a readable .npy array: {exc}") from None
    if data.ndim != 3 or data.shape[2] != 4 or data.dtype.kind not in "fiu":
        raise InputFileError(
            f"{path}: expected a real array of shape (N, m, 4) (px, py, nx, ny), got "
            f"{data.dtype} {data.shape}"
        )

    def generate():
        for start in range(0, data.shape[0], chunk):
            block = np.asarray(data[start : start + chunk], dtype=np.float64)
            labels = range(start, start + len(block))
            yield labels, block[..., :2], block[..., 2:]

    return generate(), data.shape[0]


def _parquet_chunks(path: Path, chunk: int):
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise InputFileError(
            f"{path}: reading Parquet needs pyarrow (pip install 'apo-sym[parquet]')"
        ) from None
    import numpy as np

    try:
        reader = pq.ParquetFile(path)
    except Exception as exc:  # pyarrow raises its own error types for bad files
        raise InputFileError(f"{path}: not a readable Parquet file: {exc}") from None
    names = reader.schema_arrow.names
    if sorted(names) != sorted(_HEADER):
        raise InputFileError(f"{path}: expected the columns {','.join(_HEADER)}, got {names}")

    def pack(labels: list, rows: list) -> tuple[list, np.ndarray, np.ndarray]:
        width = max((len(r) for r in rows), default=0)
        block = np.full((len(rows), width, 4), np.nan)
        for k, r in enumerate(rows):
            if r:
                block[k, : len(r)] = r
        return labels, block[..., :2], block[..., 2:]

    def generate():
        labels: list = []
        rows: list = []
        for batch in reader.iter_batches(batch_size=max(1, chunk), columns=_HEADER):
            columns = batch.to_pydict()
            values = zip(*(columns[h] for h in _HEADER), strict=True)
            for label, *coords in values:
                if not labels or label != labels[-1]:
                    if len(labels) >= chunk:  # a full chunk: the last one may continue
                        yield pack(labels, rows)
                        labels, rows = [], []
                    labels.append(label)
                    rows.append([])
                if any(v is None for v in coords):
                    raise InputFileError(f"{path}: configuration {label!r}: a missing coordinate")
                rows[-1].append([float(v) for v in coords])
        if labels:
            yield pack(labels, rows)

    return generate(), None
