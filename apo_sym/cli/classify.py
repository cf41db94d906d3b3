"""``apo-sym classify FILE``: the contact state of every configuration in a file.

File formats (chosen by the extension ``.json``, ``.csv``, ``.npy`` or ``.parquet``, or
``--format``):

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

Spatial configurations (recognised by their content, no option needed)
    The same formats with 3-D points and normals: JSON contacts ``{"point": [x,
    y, z], "normal": [x, y, z]}``; the CSV header ``config,px,py,pz,nx,ny,nz``
    (six empty fields: no contacts); an ``.npy`` array of shape ``(N, m, 6)``
    (``px, py, pz, nx, ny, nz``, six NaN for an absent contact); Parquet
    columns ``config, px, py, pz, nx, ny, nz``.  Their states are the spatial
    ones (``apo-sym prove --spatial``), decided as ``apo_sym.spatial.classify``
    decides them; ``--tol`` defaults to the spatial default tolerance.

A configuration whose coordinates are all exact is classified exactly; one with
any float goes, with all the other float configurations of the file, through the
vectorised numeric classifier (tolerance ``--tol``).  Output: one line per
configuration, ``label<TAB>state<TAB>exact|numeric`` (a tab or line break in a
label written as its escape); ``--json`` prints one JSON object instead.  A
malformed file gives one error line naming the line or entry and field, and exit
status 2.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from apo_sym.cli._common import file_command, flag, output_path, printable, workers
from apo_sym.errors import InputFileError, InvalidInputError

__all__ = ["register", "run"]

HELP = "classify the planar or spatial contact configurations in a file"


def register(sub: argparse._SubParsersAction) -> None:
    p = file_command(
        sub, "classify", run, HELP, __doc__, "configurations (.json, .csv, .npy or .parquet)"
    )
    flag(p, "--json", "machine-readable JSON output")
    fmt = p.add_argument("--format", help="file format (default: by extension)")
    p.add_argument("--tol", type=float, default=None, help="tolerance of the numeric classifier")
    chunk = p.add_argument("--chunk", type=int)
    p.add_argument("--workers", type=workers, default=1, help="threads of the numeric classifier")
    p.add_argument("--out", type=output_path, help="streamed input: write the states to this .npy")

    def complete() -> None:  # the formats and the chunk size are the library's
        from apo_sym.core.configfile import CONFIGURATION_READERS, STREAM_CHUNK, STREAM_READERS

        fmt.choices = [*CONFIGURATION_READERS, *STREAM_READERS]
        chunk.default = STREAM_CHUNK
        chunk.help = f"configurations per chunk of a streamed input (default {STREAM_CHUNK})"

    p.when_used(complete)


def run(args: argparse.Namespace) -> int:
    from apo_sym.core import (
        DEFAULT_TOLERANCE,
        STREAM_READERS,
        check_tol,
        classify_file,
        file_dimension,
        file_format,
    )

    spatial = file_dimension(args.file, args.format) == 3
    if args.tol is not None:
        tol = check_tol(args.tol)
    elif spatial:
        from apo_sym.spatial import DEFAULT_SPATIAL_TOLERANCE

        tol = DEFAULT_SPATIAL_TOLERANCE
    else:
        tol = DEFAULT_TOLERANCE
    if file_format(args.file, args.format) in STREAM_READERS:
        return _run_stream(args, tol, spatial)
    if args.out is not None:
        streamed = ", ".join(f".{name}" for name in STREAM_READERS)
        raise InputFileError(f"--out is for streamed inputs ({streamed})")
    if spatial:
        from apo_sym.spatial import classify_spatial_file

        result: Any = classify_spatial_file(args.file, fmt=args.format, tol=tol)
    else:
        result = classify_file(args.file, fmt=args.format, tol=tol)
    if args.json:
        print(json.dumps(result.as_dict(), indent=1))
    else:
        for c in result:
            print(f"{printable(c.label)}\t{c.name}\t{'exact' if c.exact else 'numeric'}")
    return 0


def _run_stream(args: argparse.Namespace, tol: float, spatial: bool) -> int:
    """Print (or write to ``--out``) the states of a streamed input, chunk by chunk."""
    import contextlib
    import sys

    import numpy as np

    from apo_sym._io import atomic_path
    from apo_sym.core import classify_chunks

    if isinstance(args.chunk, bool) or args.chunk < 1:
        raise InputFileError(
            f"--chunk must be a positive number of configurations, got {args.chunk}"
        )
    if args.out is not None and _same_file(args.out, args.file):
        raise InvalidInputError(f"--out {args.out} is the input file: name another file")
    classify: Any = classify_chunks
    if spatial:
        from apo_sym.spatial import classify_spatial_chunks as classify
    stream = classify(args.file, fmt=args.format, chunk=args.chunk, tol=tol, workers=args.workers)
    progress = sys.stderr.isatty()
    if args.out is not None and stream.total is None:
        raise InputFileError("--out needs an input whose length is known (.npy)")
    width = "<U3" if spatial else "<U2"  # the longest state names: K11, A1
    with contextlib.ExitStack() as stack:
        out = None
        if args.out is not None:  # written beside --out, renamed into place when complete
            out = stack.enter_context(open(stack.enter_context(atomic_path(args.out)), "wb"))
            header = {"descr": width, "fortran_order": False, "shape": (stream.total,)}
            np.lib.format.write_array_header_1_0(out, header)
        done = 0
        for chunk in stream:
            if out is not None:  # appended, not memory-mapped: a full disk is an error, not SIGBUS
                out.write(np.asarray(chunk.names, dtype=width).tobytes())
            else:
                _print_chunk(chunk.labels, chunk.names)
            done += len(chunk.names)
            if progress:
                _show_progress(done, stream.total)
        if progress:
            sys.stderr.write("\n")
    return 0


def _same_file(a: Path, b: Path) -> bool:
    import os

    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet)
        return False


def _print_chunk(labels, names) -> None:
    import sys

    pairs = zip(labels, names, strict=True)
    lines = (f"{printable(label)}\t{name}\tnumeric\n" for label, name in pairs)
    sys.stdout.write("".join(lines))
    sys.stdout.flush()


def _show_progress(done: int, total: int | None) -> None:
    import sys

    shown = f"{done}/{total}" if total is not None else f"{done}"
    sys.stderr.write(f"\rclassified {shown} configurations")
    sys.stderr.flush()
