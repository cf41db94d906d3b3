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
options, outputs on ``/dev/full`` or below a file).  The later groups try the
surfaces added since: :mod:`apo_sym.solids` (poses, polyhedra, contacts, sweeps)
with floats, NaN, 10\\ :sup:`400` and degenerate bodies, and answers known by hand;
force balance; MuJoCo parameters; spatial configuration files (JSON, CSV, ``.npy`` ``(N, m, 6)``,
Parquet) through the library and ``apo-sym classify``; meshes through ``apo-sym
modes MESH --on FIXED``; ``transitions --spatial``, ``plan`` of a 3-D scene, and
outputs on a device or a named pipe, which must still be one afterwards.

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


# --- the surfaces added since: solids, force balance, spatial files, meshes ----------------

CUBE = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
TABLE = [(x, y, z) for x in (-2, 2) for y in (-2, 2) for z in (-1, 0)]
BIG = 10**400


def _moved(points, dx=0, dz=0, scale=1):
    return [(scale * x + dx, scale * y, scale * z + dz) for x, y, z in points]


def _solid_calls() -> dict:
    """Hand-picked odd calls of :mod:`apo_sym.solids`: name -> (call, argument tuple)."""
    from apo_sym import solids

    box = solids.ConvexPolyhedron(CUBE)
    beside = solids.ConvexPolyhedron(_moved(CUBE, dx=1))
    nan, inf = float("nan"), float("inf")
    rotation = ((0.6, 0.8, 0), (-0.8, 0.6, 0), (0, 0, 1))
    return {
        "polyhedron of floats": (solids.ConvexPolyhedron, ([tuple(map(float, p)) for p in CUBE],)),
        "polyhedron of 10**400": (solids.ConvexPolyhedron, (_moved(CUBE, scale=BIG),)),
        "polyhedron of 1/10**400": (
            solids.ConvexPolyhedron,
            (_moved(CUBE, scale=Fraction(1, BIG)),),
        ),
        "polyhedron flat": (
            solids.ConvexPolyhedron,
            ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)],),
        ),
        "polyhedron of one point": (solids.ConvexPolyhedron, ([(0, 0, 0)] * 5,)),
        "polyhedron of 2-D points": (solids.ConvexPolyhedron, ([(0, 0), (1, 0), (0, 1)],)),
        "polyhedron of strings": (solids.ConvexPolyhedron, ([("1", "0", "0")] * 4,)),
        "polyhedron of bools": (solids.ConvexPolyhedron, ([(True, False, False), *CUBE[:3]],)),
        "polyhedron of 120 hull points": (
            solids.ConvexPolyhedron,
            ([(i, i * i, i**3) for i in range(120)],),
        ),
        "contacts tol nan": (lambda a, b: solids.detect_contacts(a, b, tol=nan), (box, beside)),
        "contacts tol inf": (lambda a, b: solids.detect_contacts(a, b, tol=inf), (box, beside)),
        "contacts of lists": (solids.detect_contacts, (CUBE, CUBE)),
        "contacts of one box": (solids.detect_contacts, (box, box)),
        "penetration of None": (solids.penetration, (box, None)),
        "translation by 10**400": (solids.translation_is_free, (box, [beside], (1, 0, 0), BIG)),
        "translation by nan": (solids.translation_is_free, (box, [beside], (1, 0, 0), nan)),
        "translation along 0": (solids.translation_is_free, (box, [beside], (0, 0, 0), 1)),
        "translation along floats": (solids.translation_is_free, (box, [beside], (0.1, 0, 0), 1)),
        "screw of half-turn 10**400": (
            lambda m, o: solids.screw_motion_is_free(m, o, solids.Screw((0, 0, 0), (0, 0, 1), BIG)),
            (box, [beside]),
        ),
        "screw about a 10**300 axis": (
            lambda m, o: solids.screw_motion_is_free(
                m, o, solids.Screw((0, 0, 0), (0, 0, 10**300), 1)
            ),
            (box, [beside]),
        ),
        "screw of a tuple": (solids.screw_motion_is_free, (box, [beside], (0, 0, 1))),
        "pose of a float rotation": (solids.SpatialPose, (rotation,)),
        "pose with a reflection": (solids.SpatialPose, (((-1, 0, 0), (0, 1, 0), (0, 0, 1)),)),
        "pose from floats, t = 1e308": (solids.SpatialPose.from_float, (rotation, (1e308, 0, 0))),
        "pose from floats, nan": (solids.SpatialPose.from_float, (rotation, (nan, 0, 0))),
        "pose about a 1e-320 axis": (solids.SpatialPose.from_axis_angle_float, ((1e-320, 0, 0), 1)),
        "pose by 10**400 rad": (solids.SpatialPose.from_axis_angle_float, ((0, 0, 1), BIG)),
        "pose from the zero quaternion": (solids.SpatialPose.from_quaternion, (0, 0, 0, 0)),
    }


def _wrong_answers() -> dict:
    """Calls with a known right answer: name -> (call, expected)."""
    import math

    from apo_sym import solids

    def turned(axis):  # a 1 rad turn about (1, 1, 0) moves (0, 0, 1)
        pose = solids.SpatialPose.from_axis_angle_float(axis, 1.0)
        return pose.apply((0, 0, 1)) != (0, 0, 1)

    return {
        "a turn about (1, 1, 0)": (lambda: turned((1.0, 1.0, 0.0)), True),
        "a turn about (1e308, 1e308, 0)": (lambda: turned((1e308, 1e308, 0.0)), True),
        "a turn about (1e-200, 1e-200, 0)": (lambda: turned((1e-200, 1e-200, 0.0)), True),
        "a quarter-turn screw's angle": (
            lambda: math.isclose(solids.Screw((0, 0, 0), (0, 0, 1), 1).angle, math.pi / 2),
            True,
        ),
    }


def _balance_calls() -> dict:
    from apo_sym import modes

    box = modes.contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True)
    cube = modes.contact_modes([((x, y, 0), (0, 0, 1)) for x in (0, 1) for y in (0, 1)], planes=2)
    g = (0, -1, Fraction(-1, 2))
    return {
        "balance, mu 1e400 int": (modes.balanced_modes, (box, g, BIG)),
        "balance, mu float": (modes.balanced_modes, (box, g, 0.5)),
        "balance, mu '1/2'": (modes.balanced_modes, (box, g, "1/2")),
        "balance, wrench of 6 for planar": (modes.balanced_modes, (box, (0, 0, -1, 0, 0, 0), 1)),
        "balance, wrench (f, tau) pairs": (
            modes.balanced_modes,
            (cube, ((0, 0, -1), (0, 0, 0)), 1),
        ),
        "balance, limit '2'": (lambda *a: modes.balanced_modes(*a, limit="2"), (box, g, 1)),
        "balance, limit 0": (lambda *a: modes.balanced_modes(*a, limit=0), (box, g, 1)),
        "balance of a list": (modes.balanced_modes, (list(box), g, 1)),
        "force balance, mode None": (modes.force_balance, (box, None, g, 1)),
        "force balance, mode string": (modes.force_balance, (box, "00++", g, 1)),
        "force balance, another set's mode": (modes.force_balance, (box, cube[0], g, 1)),
        "polyhedron contacts of hulls": (
            lambda a, b: modes.polyhedron_contacts(a, b),
            (TABLE, _moved(CUBE, dz=Fraction(-1, 2))),
        ),
        "polyhedron contacts, 10**300": (
            modes.polyhedron_contacts,
            (_moved(TABLE, scale=10**300), _moved(CUBE, scale=10**300)),
        ),
        "polyhedron contacts, edge on edge": (
            modes.polyhedron_contacts,
            (CUBE, _moved(CUBE, dx=1, dz=1)),
        ),
        "cs of 3 for 2 contacts": (
            lambda c: modes.contact_modes(c, friction=True, cs="000"),
            ([((0, 0), (0, 1)), ((1, 0), (0, 1))],),
        ),
        "cs '0+'": (
            lambda c: modes.contact_modes(c, cs="0+"),
            ([((0, 0), (0, 1)), ((1, 0), (0, 1))],),
        ),
    }


SPATIAL_FILES = {  # spatial configuration files, for the library and the command line
    "json 3-D": (".json", b"[[[[0,0,0],[0,0,1]],[[1,0,0],[0,0,1]]]]"),
    "json 2-D among 3-D": (".json", b"[[[[0,0,0],[0,0,1]],[[1,0],[0,1]]]]"),
    "json 3-D '1/0'": (".json", b'[[[["1/0",0,0],[0,0,1]]]]'),
    "json 3-D of 4 coordinates": (".json", b"[[[[0,0,0,0],[0,0,1,0]]]]"),
    "json 3-D NaN": (".json", b"[[[[0,0,NaN],[0,0,1]]]]"),
    "json 3-D 5000 digits": (".json", b"[[[[0,0," + b"9" * 5000 + b"],[0,0,1]]]]"),
    "csv 3-D reordered header": (".csv", b"config,px,py,pz,nz,ny,nx\na,0,0,0,1,0,0\n"),
    "csv 3-D row of 2-D": (".csv", b"config,px,py,pz,nx,ny,nz\na,0,0,0,0,1\n"),
    "npy (N, m, 6) partial NaN": (".npy", _npy(np.array([[[0, 0, np.nan, 0, 0, 1]]]))),
    "npy (N, m, 6) 1e308": (".npy", _npy(np.array([[[0, 0, 0, 0, 0, 1], [1e308] * 6]]))),
    "npy (N, m, 6) object": (".npy", None),  # written with allow_pickle below
    "npy (N, 0, 6)": (".npy", _npy(np.zeros((3, 0, 6)))),
    "npy header of 10**11 rows": (
        ".npy",
        _npy(np.zeros((1, 3, 6))).replace(b"(1, 3, 6)", b"(99999999999, 3, 6)"),
    ),
    "parquet 3-D null nz": (".parquet", None),
    "parquet 3-D list column": (".parquet", None),
}


def _spatial_file_bytes(label: str, data: bytes | None) -> bytes:
    if data is not None:
        return data
    if label == "npy (N, m, 6) object":
        import io

        buffer = io.BytesIO()
        np.save(buffer, np.zeros((1, 1, 6), dtype=object), allow_pickle=True)
        return buffer.getvalue()
    base = {"config": ["a", "a"], "px": [0.0, 1.0], "py": [0.0] * 2, "pz": [0.0] * 2}
    base |= {"nx": [0.0] * 2, "ny": [0.0] * 2}
    nz = [1.0, None] if "null" in label else [[1.0], [1.0]]
    return _parquet(**base, nz=nz)


def _physics_calls() -> dict:
    """Odd parameters and arguments of the MuJoCo run (refused before any simulation)."""
    from apo_sym.physics import PhysicsParameters, run_physics

    def params(**kwargs):
        return lambda: PhysicsParameters(**kwargs)

    return {
        "timestep 1e-30 s": (params(timestep=1e-30), ()),
        "timestep 10 s": (params(timestep=10.0), ()),
        "control_steps 10**9": (params(control_steps=10**9), ()),
        "density 1e300": (params(density=1e300), ()),
        "friction nan": (params(friction=float("nan")), ()),
        "run of None": (run_physics, (None,)),
        "run of a file name": (run_physics, ("examples/two_parts.yaml",)),
    }


def new_library_cases() -> None:
    from apo_sym import spatial

    groups = [
        ("library: solids", _solid_calls()),
        ("library: balance", _balance_calls()),
        ("library: physics", _physics_calls()),
    ]
    for group, calls in groups:
        for name, (call, args) in calls.items():
            unchanged(group, name, call, *args)
    for name, (call, expected) in _wrong_answers().items():
        got = fuzzing.guarded("library: solids answers", name, call)
        if got is not None and got != expected:
            fuzzing.TALLY.fail("library: solids answers", name, f"{got!r}, expected {expected!r}")
    work = Path(tempfile.mkdtemp(prefix="apo-sym-campaign-"))
    for label, (suffix, data) in SPATIAL_FILES.items():
        path = work / f"s{suffix}"
        path.write_bytes(_spatial_file_bytes(label, data))
        for call in (
            spatial.classify_spatial_file,
            lambda p: list(spatial.classify_spatial_chunks(p)),
        ):
            fuzzing.guarded("library: spatial files", label, lambda c=call, p=path: c(p))
        path.unlink()
    for path in (None, 3, ""):  # a path that is not one
        for call in (spatial.classify_spatial_file, spatial.classify_spatial_chunks):
            fuzzing.guarded("library: spatial files", repr(path), lambda c=call, p=path: c(p))


def _obj(vertices, text: str = "") -> bytes:
    faces = [(1, 2, 4), (1, 4, 3), (5, 7, 8), (5, 8, 6), (1, 5, 6), (1, 6, 2)]
    faces += [(3, 4, 8), (3, 8, 7), (1, 3, 7), (1, 7, 5), (2, 6, 8), (2, 8, 4)]
    lines = [f"v {x} {y} {z}" for x, y, z in vertices] + [f"f {a} {b} {c}" for a, b, c in faces]
    return ("\n".join(lines) + "\n" + text).encode()


MESHES = {  # the moving mesh of ``apo-sym modes MESH --on table.obj``
    "cube on the table": _obj(CUBE),
    "cube above the table": _obj(_moved(CUBE, dz=1)),
    "cube sunk into the table": _obj(_moved(CUBE, dz=-0.5)),
    "a NaN vertex": _obj([(float("nan"), 0, 0), *CUBE[1:]]),
    "a cube of 1e-300": _obj(_moved(CUBE, scale=1e-300)),
    "a vertex of 5000 digits": _obj([*CUBE[:-1], ("1" * 5000, 1, 1)]),
    "face index 0": _obj(CUBE).replace(b"f 1 2 4\n", b"f 0 1 2\n"),
    "face index 99": _obj(CUBE).replace(b"f 1 2 4\n", b"f 1 2 99\n"),
    "20000 copies of the faces": _obj(CUBE) + b"f 1 2 4\n" * 20000,
    "a 3 MB line": b"v " + b"1" * 3_000_000 + b" 0 0\n",
    "binary junk": bytes(range(256)) * 10,
    "a negative index before the first vertex": _obj(CUBE).replace(b"f 1 2 4\n", b"f -9 2 4\n"),
    "a 2-coordinate vertex": _obj(CUBE).replace(b"v 0 0 0\n", b"v 0 0\n"),
    "a coordinate 1/3": _obj(CUBE).replace(b"v 0 0 0\n", b"v 1/3 0 0\n"),
}


def _stl(vertices, count: int | None = None) -> bytes:
    import struct

    faces = [(1, 2, 4), (1, 4, 3), (5, 7, 8), (5, 8, 6), (1, 5, 6), (1, 6, 2)]
    faces += [(3, 4, 8), (3, 8, 7), (1, 3, 7), (1, 7, 5), (2, 6, 8), (2, 8, 4)]
    body = b"".join(
        struct.pack("<12fH", 0, 0, 0, *(c for i in f for c in vertices[i - 1]), 0) for f in faces
    )
    return b"\0" * 80 + struct.pack("<I", len(faces) if count is None else count) + body


STL_MESHES = {  # the same, as binary STL files
    "STL cube on the table": _stl(CUBE),
    "STL whose triangle count lies": _stl(CUBE, count=99),
    "STL truncated": _stl(CUBE)[:300],
    "STL with a NaN": _stl([(float("nan"), 0, 0), *CUBE[1:]]),
    "STL header only": _stl(CUBE)[:84],
}

#: What the one error line must say (the words, not only the form), by mesh; None:
#: the command answers.
MESH_MESSAGES = {
    "cube on the table": None,
    "a cube of 1e-300": None,
    "STL cube on the table": None,
    "a NaN vertex": "line 1: vertex 1: coordinate 'nan' is not finite",
    "a vertex of 5000 digits": "vertex 8: coordinate '111111111111… (5000 characters)'",
    "face index 0": "face 1 has vertex index 0",
    "face index 99": "face 1 refers to vertex 99, but only 8 vertices come before it",
    "a negative index before the first vertex": "refers to vertex -9 (counted back)",
    "a 2-coordinate vertex": "vertex 1: 2 coordinates (a vertex needs x y z)",
    "a coordinate 1/3": "'1/3' is not a decimal number",
    "STL whose triangle count lies": "announcing 99 triangles needs 5034 bytes",
    "STL truncated": "the file has 300: truncated or damaged",
    "STL with a NaN": "has a coordinate that is not finite",
    "STL header only": "announcing 12 triangles needs 684 bytes, the file has 84",
}
#: Spatial scene files a new user writes: a number YAML 1.1 reads as a string, a
#: space that is not 3d; each with what ``apo-sym validate`` must say.
SCENE_EDITS = {
    "size 1e300": (
        ("size: [19, 19, 50]", "size: [1e300, 19, 50]"),
        "1.000000E+300 is out of range",
    ),
    "size 2e1": (("size: [19, 19, 50]", "size: [19, 19, 5e1]"), None),
    "space 4d": (("space: 3d", "space: 4d"), "space must be 3d"),
}


def _modes_options(paths: dict) -> list[list[str]]:
    cube, table = paths["cube"], paths["table"]
    return [
        ["modes", cube, "--on", cube],
        ["modes", cube],
        ["modes", cube, "--on", paths["json"]],
        ["modes", cube, "--on", paths["dir"]],
        ["modes", cube, "--on", "/dev/zero"],
        ["modes", cube, "--on", table, "--cs", "00"],
        ["modes", cube, "--on", table, "--count", "--json"],
        ["modes", cube, "--on", table, "--planes", "33"],
        ["modes", cube, "--on", table, "--format", "matlab", "--friction"],
        ["transitions", "--spatial", "--out", paths["below"]],
        ["transitions", "--spatial", "--states", str(ROOT / "proofs" / "states.json")],
        ["classify", paths["npy"], "--out", paths["pipe"]],
        ["plan", str(ROOT / "examples" / "two_parts.yaml"), "--json", "-o", "/dev/full"],
        ["plan", str(ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml"), "--physics"],
    ]


def new_cli_cases() -> None:
    import os
    import stat

    work = Path(tempfile.mkdtemp(prefix="apo-sym-campaign-"))
    (work / "table.obj").write_bytes(_obj(TABLE))
    (work / "cube.obj").write_bytes(_obj(CUBE))
    (work / "c.json").write_bytes(GOOD_JSON)
    np.save(work / "c.npy", GOOD)
    (work / "file").write_text("x")
    os.mkfifo(work / "pipe")
    for label, data in [*MESHES.items(), *STL_MESHES.items()]:
        path = work / ("moving.stl" if label in STL_MESHES else "moving.obj")
        path.write_bytes(data)
        argv = ["modes", str(path), "--on", str(work / "table.obj")]
        _said(
            fuzzing.check_cli("command line: meshes", argv, label), MESH_MESSAGES.get(label), label
        )
        path.unlink()
    _scene_cases(work)
    for label, (suffix, data) in SPATIAL_FILES.items():
        path = work / f"s{suffix}"
        path.write_bytes(_spatial_file_bytes(label, data))
        fuzzing.check_cli(
            "command line: spatial files", ["classify", str(path)], label, streamed=True
        )
        path.unlink()
    names = {"cube": "cube.obj", "table": "table.obj", "json": "c.json", "npy": "c.npy"}
    paths = {key: str(work / name) for key, name in names.items()}
    paths |= {"dir": str(work), "pipe": str(work / "pipe"), "below": str(work / "file" / "out")}
    for argv in _modes_options(paths):
        fuzzing.check_cli("command line: new options", argv, " ".join(argv[:1] + argv[2:]))
    for device, kind in (("/dev/full", stat.S_ISCHR), (paths["pipe"], stat.S_ISFIFO)):
        if not kind(os.stat(device).st_mode):  # an output renamed over it
            fuzzing.TALLY.fail("command line: new options", device, "replaced by a regular file")


def _said(result, label: str, expected: dict) -> None:
    """If *label* is in *expected*: None, the command answered; words, it refused, saying them."""
    if label not in expected:
        return
    status, _, err = result
    words = expected[label]
    if words is None and status != 0:
        fuzzing.TALLY.fail("command line: messages", label, f"refused: {err.strip()}")
    elif words is not None and words not in err:
        fuzzing.TALLY.fail("command line: messages", label, f"says {err.strip()!r}, not {words!r}")


def _scene_cases(work: Path) -> None:
    """The spatial starter scene, edited as a new user would, through ``apo-sym validate``."""
    import shutil

    example = ROOT / "examples" / "spatial" / "peg_in_hole_3d.yaml"
    shutil.copytree(example.parent / "meshes", work / "meshes", dirs_exist_ok=True)
    for label, ((old, new), words) in SCENE_EDITS.items():  # words None: valid
        text = example.read_text(encoding="utf-8")
        assert old in text, label
        (work / "s.yaml").write_text(text.replace(old, new, 1), encoding="utf-8")
        result = fuzzing.check_cli(
            "command line: scenes", ["validate", str(work / "s.yaml")], label
        )
        _said(result, label, {label: words})


def main() -> int:
    warnings.simplefilter("ignore")
    fuzzing.TALLY.collect = True
    fuzzing.warm_up()
    library_cases()
    cli_cases()
    new_library_cases()
    new_cli_cases()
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
