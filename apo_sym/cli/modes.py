"""``apo-sym modes FILE``: the exact contact modes of every configuration in a file.

Input (by extension):

``.json`` / ``.csv``
    Planar configurations in the format of ``apo-sym classify`` (see its help).  A
    JSON contact may also be spatial, ``{"point": [x, y, z], "normal": [x, y, z]}``.
``.npz``
    Matrices ``A`` (``n × d``, ``A x ≤ 0`` feasible), ``b`` (zeros, or the round-off
    CMGMP stores) and optionally ``T`` (``n·k × d`` tangent rows), the layout of the
    contact_modes and CMGMP test files; floats are made exact by the simplest-ratio
    rule, and every entry it moved is listed by ``--json``.

``.stl`` / ``.obj`` with ``--on FIXED`` (a mesh; repeat for several)
    Contacts from geometry: the moving body's mesh resting on the fixed ones,
    each read as the spatial scene files read meshes (closed, outward, convex;
    the file's units) and their contacts detected exactly; the contacts found are
    listed (``# contact``: point, normal from the fixed body into the moving one,
    the touching features) before the modes.  Overlapping bodies, or bodies that
    do not touch, are an error.

``--friction`` adds the sliding/sticking split (planar: one tangent per contact;
spatial: ``--planes K`` sliding planes, ``1 <= K <= 32``, default 2, exact directions
for 1, 2 and 4 and rational ones within 1e-6 rad of ``π/K`` apart otherwise;
``.npz``: the rows ``T``).
Output: per configuration a header line ``# label: M modes``, then one line per
mode in the chosen ``--format``: ``apo`` (string, dimension, state, witness),
``modus`` (``0``/``-`` then ``+``/``-``/``0``), ``contact_modes`` (``c``/``s`` or
±1/0 entries) or ``matlab`` (codes 0 1 2 3, planar friction).  ``--json`` prints
one JSON object, ``--count`` only the number of modes of each configuration (with
``--json``: ``{"configurations": [{"label": ..., "count": ...}, ...]}``).
``--cs MODE`` (a string of ``0`` kept and ``-`` separating, one per contact) gives
only the sliding modes of that cs mode, computed on demand.  Bad input gives one
error line and exit status 2.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from apo_sym.cli._common import file_command, flag, input_path, printable
from apo_sym.errors import InputFileError

__all__ = ["register", "run"]

HELP = "enumerate the exact contact modes of contact configurations or .npz matrices"


def register(sub: argparse._SubParsersAction) -> None:
    files = "configurations (.json, .csv), matrices (.npz) or a moving mesh (.stl, .obj)"
    p = file_command(sub, "modes", run, HELP, __doc__, files)
    flag(p, "--friction", "split kept contacts by sliding")
    p.add_argument("--planes", type=int, default=None, metavar="K", help="spatial sliding planes")
    fmt = p.add_argument("--format", default="apo", help="how to write each mode (default apo)")
    flag(p, "--json", "machine-readable JSON output")
    p.add_argument(
        "--cs", default=None, metavar="MODE", help="only the sliding modes of this cs mode (0/-)"
    )
    flag(p, "--count", "print the number of modes of each configuration, not the modes")
    p.add_argument(
        "--on",
        action="append",
        type=input_path,
        default=None,
        metavar="FIXED",
        help="a fixed mesh (.stl, .obj) the mesh FILE rests on; repeat for several",
    )

    def complete() -> None:  # the formats are the library's registry
        from apo_sym.modes.formats import MODE_FORMATS

        fmt.choices = list(MODE_FORMATS)

    p.when_used(complete)


def run(args: argparse.Namespace) -> int:
    from apo_sym.modes import file_modes, is_matrix_file, write_modes

    path: Path = args.file
    if is_matrix_file(path) and args.planes is not None:
        raise InputFileError(f"{path}: --planes does not apply to .npz input (T gives them)")
    friction = args.friction or args.planes is not None
    is_mesh = path.suffix.lower() in MESH_SUFFIXES
    if is_mesh != (args.on is not None):
        raise InputFileError(
            f"{path}: --on FIXED goes with a mesh FILE (.stl, .obj), and a mesh FILE needs it"
        )
    detected: tuple[Any, ...] = ()
    results = []
    if is_mesh:
        detected, item = _mesh_modes(path, args.on, friction, args.planes, args.cs)
        results.append(item)
    else:
        for item in file_modes(path, friction=friction, planes=args.planes, cs=args.cs):
            if item.kind == "planar" and args.planes is not None:
                raise InputFileError(f"{path}: --planes applies to spatial contacts only")
            results.append(item)
    if args.count and args.json:
        counts = [{"label": r.label, "count": len(r.modes)} for r in results]
        print(json.dumps({"configurations": counts}, indent=1))
        return 0
    if args.count:
        print("\n".join(f"{printable(r.label)}\t{len(r.modes)}" for r in results))
        return 0
    # The whole output is made before any of it is printed: an error (a format that
    # does not apply to these modes) leaves stdout empty.
    if args.json:
        configurations = [_json(r.label, r.modes, args.format) for r in results]
        if detected:
            configurations[0]["detected"] = [_detected_json(d) for d in detected]
        lines = [json.dumps({"configurations": configurations}, indent=1)]
    else:
        lines = [_detected_line(i, d) for i, d in enumerate(detected)]
        for r in results:
            lines.append(f"# {printable(r.label)}: {len(r.modes)} modes ({r.modes.rule})")
            lines.extend(write_modes(r.modes, args.format))
    if lines:
        print("\n".join(lines))
    return 0


#: The suffixes of mesh files (read by :func:`apo_sym.apo3d.mesh_pieces`).
MESH_SUFFIXES = (".stl", ".obj")


def _mesh_modes(
    path: Path, fixed: list[Path], friction: bool, planes: int | None, cs: str | None
) -> tuple[tuple[Any, ...], Any]:
    """The contacts of the mesh *path* on the meshes *fixed*, and their modes."""
    from apo_sym.apo3d import mesh_contacts
    from apo_sym.modes import FileModes, contact_modes

    detected = mesh_contacts(path, fixed)
    pairs = [(d.contact.point, d.contact.normal) for d in detected]
    label = f"{path.name} on {', '.join(f.name for f in fixed)}"
    ms = contact_modes(pairs, friction=friction, planes=planes, cs=cs)
    return detected, FileModes(label, ms, "spatial")


def _vector(v: Any) -> str:
    return "(" + ", ".join(str(x) for x in v) + ")"


def _detected_line(i: int, d: Any) -> str:
    c = d.contact
    return f"# contact {i}: point {_vector(c.point)} normal {_vector(c.normal)} {d.kind}"


def _detected_json(d: Any) -> dict[str, Any]:
    c = d.contact
    return {
        "point": [str(x) for x in c.point],
        "normal": [str(x) for x in c.normal],
        "kind": d.kind,
        "moving": d.moving_touching.solid,
        "fixed": d.fixed_touching.solid,
    }


def _json(label: str, ms: Any, fmt: str) -> dict[str, Any]:
    from apo_sym.modes import write_modes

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
            for m, line in zip(ms, write_modes(ms, fmt), strict=True)
        ],
    }
