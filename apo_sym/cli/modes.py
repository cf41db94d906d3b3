"""``apo-sym modes FILE``: the exact contact modes of every configuration in a file.

Input (by extension):

``.json`` / ``.csv``
    Planar configurations in the format of ``apo-sym classify`` (see its help).  A
    JSON contact may also be spatial, ``{"point": [x, y, z], "normal": [x, y, z]}``.
``.npz``
    Matrices ``A`` (``n × d``, ``A x ≤ 0`` feasible), ``b`` (zeros) and optionally
    ``T`` (``n·k × d`` tangent rows), the layout of the contact_modes and CMGMP test
    files; floats are made exact by the simplest-rational rule.

``--friction`` adds the sliding/sticking split (planar: one tangent per contact;
spatial: ``--planes K`` sliding planes, default 2; ``.npz``: the rows ``T``).
Output: per configuration a header line ``# label: M modes``, then one line per
mode in the chosen ``--format``: ``apo`` (string, dimension, state, witness),
``modus`` (``0``/``-`` then ``+``/``-``/``0``), ``contact_modes`` (``c``/``s`` or
±1/0 entries) or ``matlab`` (codes 0 1 2 3, planar friction).  ``--json`` prints
one JSON object.  Bad input gives one error line and exit status 2.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from apo_sym.errors import ApoSymError, InputFileError

__all__ = ["read_spatial_json", "register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "modes",
        help="enumerate the exact contact modes of contact configurations or .npz matrices",
        description=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("file", type=Path, help="configurations (.json, .csv) or matrices (.npz)")
    p.add_argument("--friction", action="store_true", help="split kept contacts by sliding")
    p.add_argument("--planes", type=int, default=None, metavar="K", help="spatial sliding planes")
    p.add_argument(
        "--format",
        choices=["apo", "modus", "contact_modes", "matlab"],
        default="apo",
        help="how to write each mode (default apo)",
    )
    p.add_argument("--json", action="store_true", help="machine-readable JSON output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from apo_sym.modes import contact_modes, modes_from_npz

    path: Path = args.file
    friction = args.friction or args.planes is not None
    results: list[tuple[str, Any]] = []
    if path.suffix.lower() == ".npz":
        if args.planes is not None:
            raise InputFileError(f"{path}: --planes does not apply to .npz input (T gives them)")
        results.append((path.stem, modes_from_npz(path, friction=friction)))
    else:
        for label, contacts, planar in _configurations(path):
            try:
                ms = contact_modes(
                    contacts,
                    friction=friction,
                    planes=None if planar else args.planes,
                )
            except ApoSymError as exc:
                raise type(exc)(f"{path}: configuration {label}: {exc}") from None
            if planar and args.planes is not None:
                raise InputFileError(f"{path}: --planes applies to spatial contacts only")
            results.append((label, ms))
    if args.json:
        print(
            json.dumps(
                {"configurations": [_json(label, ms, args.format) for label, ms in results]},
                indent=1,
            )
        )
    else:
        for label, ms in results:
            print(f"# {label}: {len(ms)} modes ({ms.rule})")
            for line in _lines(ms, args.format):
                print(line)
    return 0


def _configurations(path: Path) -> list[tuple[str, list[Any], bool]]:
    from apo_sym.cli.classify import read_configurations

    fmt = path.suffix.lower().lstrip(".")
    if fmt == "json":
        spatial = read_spatial_json(path)
        if spatial is not None:
            return spatial
    configs = read_configurations(path)
    return [(c.label, c.contacts, True) for c in configs]


def read_spatial_json(path: Path) -> list[tuple[str, list[Any], bool]] | None:
    """Configurations of a JSON file whose contacts are 3-D, or None if they are planar.

    Raises
    ------
    InputFileError
        For a malformed spatial file.
    """
    from apo_sym.cli.classify import _bad_constant, _json_number, _JsonFloat

    try:
        data = json.loads(
            path.read_text(encoding="utf-8"), parse_float=_JsonFloat, parse_constant=_bad_constant
        )
    except (json.JSONDecodeError, UnicodeDecodeError, ValueError):
        return None  # the planar reader reports the error precisely
    if isinstance(data, dict):
        data = data.get("configurations")
    if not isinstance(data, list):
        return None
    out = []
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
            if isinstance(c, dict) and set(c) == {"point", "normal"}:
                point, normal = c["point"], c["normal"]
            elif isinstance(c, list) and len(c) == 2:
                point, normal = c
            else:
                return None
            if not (isinstance(point, list) and isinstance(normal, list)):
                return None
            if len(point) != 3 or len(normal) != 3:
                if len(point) == 2 and len(normal) == 2:
                    return None
                raise InputFileError(f"{where}: expected 3-D point and normal")
            contacts.append(
                (
                    tuple(_json_number(v, f"{where}.point") for v in point),
                    tuple(_json_number(v, f"{where}.normal") for v in normal),
                )
            )
        out.append((label, contacts, False))
    return out if out and all(c for _, c, _ in out) else None


def _lines(ms: Any, fmt: str) -> list[str]:
    from apo_sym.modes import to_contact_modes, to_matlab, to_modus

    if fmt == "modus":
        return to_modus(ms)
    if fmt == "contact_modes":
        return [" ".join(str(v) for v in row) for row in to_contact_modes(ms).tolist()]
    if fmt == "matlab":
        return [" ".join(str(v) for v in row) for row in to_matlab(ms)]
    return [
        "\t".join(
            [m.string, f"dim={m.dim}", f"state={m.state or '-'}", ",".join(map(str, m.witness))]
        )
        for m in ms
    ]


def _json(label: str, ms: Any, fmt: str) -> dict[str, Any]:
    return {
        "label": label,
        "contacts": ms.n_contacts,
        "tangents_per_contact": ms.k,
        "rule": ms.rule,
        "snapped": [
            {
                "matrix": e.matrix,
                "row": e.row,
                "col": e.col,
                "value": e.value,
                "exact": str(e.exact),
            }
            for e in ms.snapped
        ],
        "modes": [
            {
                "string": m.string,
                "dim": m.dim,
                "state": m.state,
                "witness": list(m.witness),
                "as": line,
            }
            for m, line in zip(ms, _lines(ms, fmt), strict=True)
        ],
    }
