"""A new user's campaign: hand-written inputs, independent of the fuzz strategies.

``tests/support/fuzzing.py`` and ``tests/support/fuzz_surfaces.py`` generate their
inputs; the inputs here were written one by one, as a new user would try the
library and the command line: number types from other libraries (sympy's
irrationals and floats, NumPy's ``longdouble``, ``float16``, ``uint8``, 0-d arrays,
``memoryview``, complex numbers), spellings of numbers (``"1/2"``, ``"0.5"``,
``Decimal``), extremes (``-0.0``, subnormals, ``1e308``, a fraction of 10\\ :sup:`-400`),
in every position of a contact, for every entry point that takes contacts or
rows; and the mistakes of a first session at the command line (a JSON file named
``.csv``, a semicolon CSV, CRLF line ends, ``.npy`` files of the wrong shape, byte
order or dtype, Parquet files with extra, missing or null columns, out-of-range
options, outputs on ``/dev/full`` or below a file).

Each library call must answer or raise one ApoSymError within ``HANG_SECONDS``
and leave its input unchanged; each command line must keep the one-line-error
property of ``tests/support/fuzzing.check_cli``.  Files made by other projects
(parser test suites) are run by ``benchmarks/fuzz.py --corpus DIR``.

Usage: ``python benchmarks/campaign.py``; prints one JSON object (inputs tried per
group, failures with their inputs); exit status 1 if anything failed.
"""

from __future__ import annotations

import decimal
import json
import sys
import tempfile
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np
import sympy

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.support import fuzzing  # noqa: E402
from tests.support.fuzz_surfaces import unchanged  # noqa: E402

VALUES = {
    "sympy sqrt(2)": sympy.sqrt(2),
    "sympy pi": sympy.pi,
    "sympy Float": sympy.Float("0.5"),
    "sympy Rational": sympy.Rational(1, 3),
    "longdouble": np.longdouble(0.5),
    "float16": np.float16(0.25),
    "float32 0.1": np.float32(0.1),
    "int64 max": np.int64(2**63 - 1),
    "uint8": np.uint8(255),
    "complex": 1 + 0j,
    "numpy bool": np.bool_(True),
    "'0.5'": "0.5",
    "'1/2'": "1/2",
    "Decimal 0.1": decimal.Decimal("0.1"),
    "1/10**400": Fraction(1, 10**400),
    "10**30": 10**30,
    "-0.0": -0.0,
    "subnormal": 5e-324,
    "1e308": 1e308,
    "0-d array": np.array(0.5),
    "memoryview": memoryview(b"ab"),
    "None": None,
    "nan": float("nan"),
}


def _entry_points() -> dict:
    from apo_sym import classify, classify_batch, modes, spatial

    def planar(v, at):
        c = [[[0, 0], [0, 1]], [[1, 0], [0, 1]]]
        c[0][at // 2][at % 2] = v
        return c

    def space(v, at):
        c = [[[0, 0, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, 1]], [[0, 1, 0], [0, 0, 1]]]
        c[1][at // 3][at % 3] = v
        return c

    return {
        "classify": (lambda c: classify(c).name, planar, 4),
        "contact_modes planar": (lambda c: len(modes.contact_modes(c, friction=True)), planar, 4),
        "spatial.classify": (lambda c: spatial.classify(c).state.name, space, 6),
        "spatial.classify tol": (lambda c: spatial.classify(c, tol=1e-6).state.name, space, 6),
        "contact_modes spatial": (lambda c: len(modes.contact_modes(c, planes=2)), space, 6),
        "enumerate_modes": (lambda r: len(modes.enumerate_modes(r)), lambda v, at: _rows(v, at), 6),
        "classify_batch": (lambda c: _batch(classify_batch, c), planar, 4),
        "spatial.classify_batch": (lambda c: _batch(spatial.classify_batch, c), space, 6),
        "from_modus": (lambda r: modes.from_modus([r], 2), lambda v, at: v, 1),
        "from_matlab": (lambda r: modes.from_matlab([[r, 1]]), lambda v, at: v, 1),
    }


def _batch(classify, contacts):
    points = [[p for p, _ in contacts]]
    normals = [[n for _, n in contacts]]
    return classify(points, normals).tolist()


def _rows(v, at):
    rows = [[1, 0, 0], [0, 1, -1]]
    rows[at // 3][at % 3] = v
    return rows


#: The exact value of each input that has one: an answer must be the exact value's.
EXACT = {
    "sympy Float": Fraction(1, 2),
    "sympy Rational": Fraction(1, 3),
    "longdouble": Fraction(1, 2),
    "float16": Fraction(1, 4),
    "int64 max": 2**63 - 1,
    "uint8": 255,
    "'0.5'": Fraction(1, 2),
    "'1/2'": Fraction(1, 2),
    "Decimal 0.1": Fraction(1, 10),
    "-0.0": 0,
    "0-d array": Fraction(1, 2),
}


def library_cases() -> None:
    for name, (call, build, places) in _entry_points().items():
        target = f"library: {name}"
        for label, value in VALUES.items():
            for at in range(places):
                case = f"{name}: {label} at {at}"
                answer = unchanged(target, case, call, build(value, at))
                if answer is None or label not in EXACT:
                    continue
                exact_input = build(EXACT[label], at)
                exact = fuzzing.guarded(target, case, lambda c=call, x=exact_input: c(x))
                if exact is not None and exact != answer:
                    fuzzing.TALLY.fail(target, case, f"{answer!r}, the exact value gives {exact!r}")


def _npy(array) -> bytes:
    import io

    buffer = io.BytesIO()
    np.save(buffer, array)
    return buffer.getvalue()


def _parquet(**columns) -> bytes:
    import io

    import pyarrow as pa
    import pyarrow.parquet as pq

    buffer = io.BytesIO()
    pq.write_table(pa.table(columns), buffer)
    return buffer.getvalue()


GOOD_JSON = (
    b'{"configurations": [{"label": "a", "contacts": [[[0, 0], [0, 1]], [[1, 0], [0, 1]]]}]}'
)
GOOD = np.array([[[0, 0, 0, 1], [1, 0, 0, 1]]], dtype=float)
BASE = {"config": ["a", "a"], "px": [0.0, 1.0], "py": [0.0, 0.0], "nx": [0.0, 0.0]}
FILES = {
    "json named .csv": (".csv", GOOD_JSON, ["classify"]),
    "csv named .json": (".json", b"config,px,py,nx,ny\na,0,0,0,1\n", ["classify"]),
    "semicolon csv": (".csv", b"config;px;py;nx;ny\na;0;0;0;1\n", ["classify"]),
    "crlf csv with a bom": (
        ".csv",
        b"\xef\xbb\xbfconfig,px,py,nx,ny\r\na,0,0,0,1\r\n",
        ["classify"],
    ),
    "tab separated": (".csv", b"config\tpx\tpy\tnx\tny\na\t0\t0\t0\t1\n", ["classify"]),
    "npy (N, m, 2)": (".npy", _npy(np.zeros((2, 2, 2))), ["classify"]),
    "npy int": (".npy", _npy(GOOD.astype(np.int64)), ["classify"]),
    "npy float16": (".npy", _npy(GOOD.astype(np.float16)), ["classify"]),
    "npy big-endian": (".npy", _npy(GOOD.astype(">f8")), ["classify"]),
    "npy fortran": (".npy", _npy(np.asfortranarray(np.repeat(GOOD, 3, 0))), ["classify"]),
    "npy complex": (".npy", _npy(GOOD.astype(complex)), ["classify"]),
    "npy 0 configurations": (".npy", _npy(np.zeros((0, 2, 4))), ["classify"]),
    "npy 0 slots": (".npy", _npy(np.zeros((3, 0, 4))), ["classify"]),
    "parquet extra column": (".parquet", _parquet(**BASE, ny=[1.0, 1.0], w=[1, 2]), ["classify"]),
    "parquet no ny": (".parquet", _parquet(**BASE), ["classify"]),
    "parquet nulls": (".parquet", _parquet(**BASE, ny=[1.0, None]), ["classify"]),
    "parquet int config": (
        ".parquet",
        _parquet(**{**BASE, "config": [1, 1]}, ny=[1.0, 1.0]),
        ["classify"],
    ),
    "modes of a csv": (".csv", b"config,px,py,nx,ny\na,0,0,0,1\n", ["modes", "--friction"]),
    "modes of an npy": (".npy", _npy(GOOD), ["modes"]),
    "npz without A": (".npz", b"", ["modes"]),
}
OPTIONS = [
    ["modes", "{json}", "--planes", "0"],
    ["modes", "{json}", "--planes", "33"],
    ["modes", "{json}", "--planes", "2"],
    ["modes", "{json}", "--format", "matlab"],
    ["classify", "{npy}", "--chunk", "0"],
    ["classify", "{npy}", "--workers", "0"],
    ["classify", "{npy}", "--tol", "-1"],
    ["classify", "{npy}", "--out", "/dev/full"],
    ["classify", "{npy}", "--out", "{json}/below.npy"],
    ["classify", "{npy}", "--out", "{dir}"],
    ["classify", "{json}", "--out", "x.npy"],
    ["figures", "--out", "{json}"],
    ["transitions", "--out", "/proc/self/nope"],
    ["prove", "--out", ""],
]


def cli_cases() -> None:
    work = Path(tempfile.mkdtemp(prefix="apo-sym-campaign-"))
    (work / "c.json").write_bytes(GOOD_JSON)
    np.save(work / "c.npy", GOOD)
    for label, (suffix, data, argv) in FILES.items():
        path = work / f"in{suffix}"
        path.write_bytes(data)
        fuzzing.check_cli("command line: files", [*argv, str(path)], label)
        path.unlink()
    paths = {"json": str(work / "c.json"), "npy": str(work / "c.npy"), "dir": str(work)}
    for template in OPTIONS:
        argv = [part.format(**paths) for part in template]
        fuzzing.check_cli("command line: options", argv, " ".join(template))


def main() -> int:
    warnings.simplefilter("ignore")
    fuzzing.TALLY.collect = True
    fuzzing.warm_up()
    library_cases()
    cli_cases()
    tally = fuzzing.TALLY
    failures = [{"target": t, "problem": p, "input": i} for t, p, i in tally.failures]
    report = {
        "groups": {name: tally.outcomes[name] for name in sorted(tally.outcomes)},
        "inputs_tried": sum(tally.tried.values()),
        "failures": len(failures),
        "failure_list": failures,
    }
    print(json.dumps(report, indent=1))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
