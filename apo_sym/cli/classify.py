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

from apo_sym.errors import ApoSymError, SceneFileError

__all__ = ["Configuration", "read_configurations", "register", "run"]

_HEADER = ["config", "px", "py", "nx", "ny"]
#: Largest configuration file read (bytes).
INPUT_SIZE_LIMIT = 64 * 2**20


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
    p.add_argument("--format", choices=["json", "csv"], help="file format (default: by extension)")
    p.add_argument("--tol", type=float, default=None, help="tolerance of the numeric classifier")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from apo_sym.core.classification import classify
    from apo_sym.core.numeric import DEFAULT_TOLERANCE, STATE_CODES, check_tol, decide_batch

    tol = check_tol(DEFAULT_TOLERANCE if args.tol is None else args.tol)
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
                    raise SceneFileError(f"{configs[k].where}: contact {j}: {exc}") from None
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
    SceneFileError
        Naming the line (CSV) or entry (JSON) and the field at fault.
    """
    from apo_sym._io import read_text_limited

    fmt = fmt or path.suffix.lower().lstrip(".")
    if fmt not in ("json", "csv"):
        raise SceneFileError(f"{path}: cannot tell the format; use .json or .csv or --format")
    text = read_text_limited(path, INPUT_SIZE_LIMIT, "configuration file")
    return _read_json(text, path) if fmt == "json" else _read_csv(text, path)


# --- JSON -------------------------------------------------------------------------------


def _read_json(text: str, path: Path) -> list[Configuration]:
    from apo_sym._io import check_structure

    try:
        data = json.loads(text, parse_float=_JsonFloat, parse_constant=_bad_constant)
    except json.JSONDecodeError as exc:
        raise SceneFileError(f"{path}: line {exc.lineno} column {exc.colno}: {exc.msg}") from None
    except RecursionError:
        raise SceneFileError(f"{path}: nested too deeply to read") from None
    except ValueError as exc:  # e.g. an integer of more digits than Python reads
        raise SceneFileError(f"{path}: {_value_problem(exc)}") from None
    check_structure(data, str(path))
    if isinstance(data, dict):
        if "configurations" not in data:
            raise SceneFileError(f'{path}: expected an object with "configurations" or a list')
        data = data["configurations"]
    if not isinstance(data, list):
        raise SceneFileError(f"{path}: configurations must be a list, got {type(data).__name__}")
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
            raise SceneFileError(
                f'{where}: expected keys "label" (optional) and "contacts", got {sorted(item)}'
            )
        label = str(item.get("label", label))
        item = item["contacts"]
    if not isinstance(item, list):
        raise SceneFileError(f"{where}: contacts must be a list, got {type(item).__name__}")
    contacts = [_json_contact(c, f"{where}.contacts[{j}]") for j, c in enumerate(item)]
    return Configuration(label, contacts, where)


def _json_contact(item: Any, where: str) -> Any:
    from apo_sym.core.contact import Contact

    if isinstance(item, dict):
        if set(item) != {"point", "normal"}:
            raise SceneFileError(f'{where}: expected keys "point" and "normal", got {sorted(item)}')
        point, normal = item["point"], item["normal"]
    elif isinstance(item, list) and len(item) == 2:
        point, normal = item
    else:
        raise SceneFileError(f'{where}: expected {{"point": [x, y], "normal": [x, y]}}')
    coords = []
    for name, pair in (("point", point), ("normal", normal)):
        if not isinstance(pair, list) or len(pair) != 2:
            raise SceneFileError(f"{where}.{name}: expected two coordinates [x, y], got {pair!r}")
        coords.append([_json_number(v, f"{where}.{name}") for v in pair])
    try:
        return Contact(tuple(coords[0]), tuple(coords[1]))
    except ApoSymError as exc:
        raise SceneFileError(f"{where}: {exc}") from None


def _json_number(value: Any, where: str) -> Fraction | int | float:
    from apo_sym.exact import parse_rational

    if isinstance(value, bool) or value is None:
        raise SceneFileError(f"{where}: expected a number, got {json.dumps(value)}")
    if isinstance(value, _JsonFloat):
        return float(value)
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        try:
            return parse_rational(value, "coordinate")
        except ApoSymError as exc:
            raise SceneFileError(f"{where}: {exc}") from None
    raise SceneFileError(f"{where}: expected a number, got {type(value).__name__}")


# --- CSV --------------------------------------------------------------------------------


def _read_csv(text: str, path: Path) -> list[Configuration]:
    from apo_sym.core.contact import Contact

    lines = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise SceneFileError(f"{path}: empty file; expected the header {','.join(_HEADER)}")
    n, header = lines[0]
    if [h.strip() for h in next(csv.reader([header]))] != _HEADER:
        raise SceneFileError(f"{path}: line {n}: expected the header {','.join(_HEADER)}")
    configs: dict[str, Configuration] = {}
    for n, line in lines[1:]:
        fields = [f.strip() for f in next(csv.reader([line]))]
        where = f"{path}: line {n}"
        if len(fields) != len(_HEADER):
            raise SceneFileError(
                f"{where}: expected {len(_HEADER)} fields ({','.join(_HEADER)}), got {len(fields)}"
            )
        label, values = fields[0], fields[1:]
        if not label:
            raise SceneFileError(f"{where}, field config: the label is empty")
        config = configs.setdefault(label, Configuration(label, [], where))
        if not any(values):
            continue  # a configuration without contacts
        numbers = [
            _csv_number(v, f"{where}, field {h}") for v, h in zip(values, _HEADER[1:], strict=True)
        ]
        try:
            config.contacts.append(Contact(tuple(numbers[:2]), tuple(numbers[2:])))
        except ApoSymError as exc:
            raise SceneFileError(f"{where}: {exc}") from None
    return list(configs.values())


_FIELD_LIMIT = 4300  # characters of one CSV number: Python's default limit on int digits


def _csv_number(text: str, where: str) -> Fraction | float:
    if not text:
        raise SceneFileError(f"{where}: empty (a contact needs all four coordinates)")
    if "_" in text:
        raise SceneFileError(f"{where}: not a number: {text!r} (no digit separators)")
    if len(text) > _FIELD_LIMIT:
        raise SceneFileError(f"{where}: a number of {len(text)} characters (limit {_FIELD_LIMIT})")
    try:
        if any(ch in text for ch in ".eE") or text.lower().lstrip("+-") in ("inf", "nan"):
            return float(text)
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise SceneFileError(f"{where}: not a number: {text!r}") from None
