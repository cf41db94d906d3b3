"""Broken input files of every format the command line reads, made from small valid ones.

A :class:`Seed` is a small valid file and the command lines that read it
(``{in}`` is the file, ``{out}`` an output directory); :func:`damaged` gives the
generic damage of any file (empty, truncated at a length, one byte changed, junk
around it); the ``hostile_*`` functions the format-specific files no mutation would
find: ``.npy`` headers promising huge arrays or holding pickles, wrong dtypes,
NaN/inf, ``.npz`` archives that unpack to gigabytes, Parquet columns of strings or
lists.  ``tests/support/fuzzing.py`` runs the commands on them: each must answer or
print one error line, leave its input unchanged and leave no partial output.
"""

from __future__ import annotations

import functools
import io
import json
import warnings
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .paths import ROOT


@dataclass(frozen=True)
class Seed:
    """A small valid input file and the command lines (templates) that read it."""

    name: str
    suffix: str
    data: bytes
    commands: tuple[tuple[str, ...], ...]
    #: The bytes the exhaustive run puts in place of each byte (fewer for big files).
    replacements: tuple[bytes, ...] | None = None


@dataclass(frozen=True)
class Case:
    """One file to run one command line on."""

    label: str
    suffix: str
    data: bytes
    command: tuple[str, ...]

    def __repr__(self) -> str:  # what a failure report shows
        head = self.data[:120]
        more = f"... ({len(self.data)} bytes)" if len(self.data) > 120 else ""
        return f"Case({self.label!r}, {' '.join(self.command)!r}, {self.suffix}, {head!r}{more})"


STATES = ROOT / "proofs" / "states.json"
TRANSITIONS = ROOT / "proofs" / "transitions.json"

_CONFIGURATIONS = {
    "configurations": [
        {"label": "exact", "contacts": [[[0, 0], [0, 1]], [["3/5", 0], [0, 1]]]},
        {"label": "float", "contacts": [[[0.5, 0], [0, 1]], [[1, 0], [-1, 0.25]]]},
        [],
    ]
}
_CSV = "config,px,py,nx,ny\na,0,0,0,1\na,3/5,0,0,1\nb,0.5,0,0,1\nb,1,1,-1,0.25\nc,,,,\n"
_CUBE = [[[0, 0, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, 1]], [[0, 1, 0], [0, 0, 1]]]
_CLASSIFY = (("classify", "{in}"), ("classify", "--json", "{in}"))
_MODES = (("modes", "{in}"), ("modes", "--friction", "--format", "matlab", "{in}"))


def _npy(array: np.ndarray, **options) -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, array, **options)
    return buffer.getvalue()


def _npz(compress: bool = False, **arrays) -> bytes:
    buffer = io.BytesIO()
    (np.savez_compressed if compress else np.savez)(buffer, **arrays)
    return buffer.getvalue()


def _zip(members: dict[str, bytes], method: int = zipfile.ZIP_STORED) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=method) as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    return buffer.getvalue()


def configurations_array() -> np.ndarray:
    """A small ``(3, 2, 4)`` configuration array with one absent contact."""
    data = np.array(
        [[[0, 0, 0, 1], [1, 0, 0, 1]], [[0, 0, 0, 1], [np.nan] * 4], [[0, 0, 1, 0], [0, 1, -1, 0]]],
        dtype=float,
    )
    return data


def parquet_bytes(columns: dict[str, list], **options) -> bytes:
    """A Parquet file of *columns* (pyarrow infers the types unless given as arrays)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    sink = pa.BufferOutputStream()
    pq.write_table(pa.table(columns), sink, **options)
    return sink.getvalue().to_pybytes()


_PARQUET_COLUMNS = {
    "config": ["a", "a", "b"],
    "px": [0.0, 1.0, 0.5],
    "py": [0.0, 0.0, 0.0],
    "nx": [0.0, 0.0, 1.0],
    "ny": [1.0, 1.0, 0.0],
}


@functools.cache
def seeds() -> tuple[Seed, ...]:
    """The small valid files, one per format and reader."""
    from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE

    scene = json.loads(json.dumps(EXAMPLE_MINIMAL_SCENE))
    import yaml

    out = [
        Seed("configurations", ".json", json.dumps(_CONFIGURATIONS).encode(), _CLASSIFY + _MODES),
        Seed("configurations", ".csv", _CSV.encode(), _CLASSIFY + _MODES),
        Seed(
            "configurations",
            ".npy",
            _npy(configurations_array()),
            (("classify", "{in}"), ("classify", "--chunk", "1", "{in}", "--out", "{out}/s.npy")),
        ),
        Seed(
            "spatial", ".json", json.dumps([_CUBE]).encode(), (("modes", "--planes", "2", "{in}"),)
        ),
        Seed(
            "matrices",
            ".npz",
            _npz(A=np.array([[0.0, -1, 0], [0, -1, -1]]), b=np.zeros(2), T=np.eye(3)[[0, 0]]),
            (("modes", "{in}"), ("modes", "--friction", "--format", "contact_modes", "{in}")),
        ),
        Seed(
            "scene",
            ".yaml",
            yaml.safe_dump(scene).encode(),
            (("validate", "{in}"), ("plan", "--no-check", "{in}", "-o", "{out}/program.txt")),
        ),
        Seed("scene", ".json", json.dumps(scene).encode(), (("validate", "{in}"),)),
        Seed(
            "states",
            ".json",
            STATES.read_bytes(),
            (("figures", "--out", "{out}", "--states", "{in}", "--transitions", str(TRANSITIONS)),),
            FEW_REPLACEMENTS,
        ),
        Seed(
            "transitions",
            ".json",
            TRANSITIONS.read_bytes(),
            (("figures", "--out", "{out}", "--states", str(STATES), "--transitions", "{in}"),),
            FEW_REPLACEMENTS,
        ),
    ]
    try:
        parquet = parquet_bytes(_PARQUET_COLUMNS)
    except ImportError:  # pyarrow is optional: its reader says so, tested elsewhere
        return tuple(out)
    commands = (("classify", "{in}"), ("classify", "--chunk", "1", "{in}"))
    binary = (b"\xff", b"\x00", b"9")
    return (*out, Seed("configurations", ".parquet", parquet, commands, binary))


# --- generic damage -------------------------------------------------------------------

#: Bytes put in place of one byte of a file: each breaks a different layer (UTF-8, a
#: JSON token, a digit, a line, a length field).
REPLACEMENTS = (b"\xff", b"\x00", b"9", b"-", b'"', b"[", b"\n", b"\x7f")


#: The replacements of the exhaustive run in a large generated file (UTF-8, a number, a string).
FEW_REPLACEMENTS = (b"\xff", b"9", b'"')


def damaged(
    data: bytes, exhaustive: bool, step: int = 1, replacements: tuple[bytes, ...] = REPLACEMENTS
) -> Iterator[tuple[str, bytes]]:
    """``(what, bytes)`` of generic damage to *data*.

    Every truncation and every byte replaced by each of *replacements* when
    *exhaustive* (the long run), else every *step*-th truncation and byte, each
    replaced by one of them in turn.
    """
    yield "empty", b""
    stride = 1 if exhaustive else step
    for n in range(0, len(data), stride):
        yield f"truncated to {n} bytes", data[:n]
    for i in range(0, len(data), stride):
        for r in replacements if exhaustive else replacements[i % len(replacements) :][:1]:
            if data[i : i + 1] != r:
                yield f"byte {i} -> {r!r}", data[:i] + r + data[i + 1 :]
    yield "NUL appended", data + b"\x00"
    yield "doubled", data + data
    yield "UTF-16", data.decode("latin-1").encode("utf-16")
    yield "CRLF", data.replace(b"\n", b"\r\n")
    yield "1 MiB of zeros appended", data + bytes(2**20)


# --- format-specific hostile files ----------------------------------------------------


def _npy_with_header(
    header: str, body: bytes = b"\x00" * 96, version: bytes = b"\x01\x00"
) -> bytes:
    text = header.ljust(117) + "\n"
    size = len(text).to_bytes(2 if version == b"\x01\x00" else 4, "little")
    return b"\x93NUMPY" + version + size + text.encode("latin-1") + body


_HEADERS = [
    "{'descr': '<f8', 'fortran_order': False, 'shape': (2**62, 2**62, 4), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (10**30, 3, 4), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (2**40, 3, 4), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (9223372036854775807, 3, 4), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (-1, 3, 4), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3, 4.5), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': 'x', }",
    "{'descr': 'O', 'fortran_order': False, 'shape': (1, 3, 4), }",
    "{'descr': [('a', 'O')], 'fortran_order': False, 'shape': (1, 3, 4), }",
    "{'descr': '<f8', 'fortran_order': 1, 'shape': (1, 3, 4), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 3, 4), 'x': 1}",
    "{'descr': '<f99', 'fortran_order': False, 'shape': (1, 3, 4), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (" + "1, " * 30 + "), }",
    "{'descr': '<f8', 'fortran_order': False, 'shape': (((((((((((((((1,),),),),),),),),),),),),)}",
    "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]",
    "1e999999",
    "__import__('os').system('false')",
    "{",
]


class _Payload:
    """An object whose unpickling would be visible: it must never happen."""

    def __reduce__(self):
        return (print, ("UNPICKLED",))


def hostile_npy() -> Iterator[tuple[str, bytes]]:
    """``.npy`` files no truncation would make: headers, dtypes, shapes, values."""
    for header in _HEADERS:
        yield f"header {header[:50]}", _npy_with_header(header)
    yield "version 3.0", _npy_with_header(_HEADERS[0], version=b"\x03\x00")
    yield "version 9.9", b"\x93NUMPY\x09\x09" + bytes(120)
    yield "pickled objects", _npy(np.array([[[_Payload()] * 4]], dtype=object), allow_pickle=True)
    base = configurations_array()
    for dtype in ("complex128", "bool", "U3", "datetime64[s]", "float16", "longdouble", ">f8"):
        yield f"dtype {dtype}", _npy(np.nan_to_num(base).astype(dtype))
    yield "Fortran order", _npy(np.asfortranarray(base))
    yield "int64 extremes", _npy(np.full((1, 1, 4), np.iinfo(np.int64).max, dtype=np.int64))
    yield "uint64 max", _npy(np.full((1, 1, 4), np.iinfo(np.uint64).max, dtype=np.uint64))
    for shape in ((0, 2, 4), (2, 0, 4), (2, 2, 3), (2, 4), (1, 1, 1, 4), ()):
        yield f"shape {shape}", _npy(np.zeros(shape))
    for what, value in (("NaN", np.nan), ("inf", np.inf), ("-inf", -np.inf), ("1e308", 1e308)):
        for slot in (0, 2):
            bad = base.copy()
            bad[0, 0, slot] = value
            yield f"{what} at coordinate {slot}", _npy(bad)
    for what, normal in (("zero", (0, 0)), ("tiny", (5e-324, 0)), ("huge", (1e308, 1e308))):
        bad = base.copy()
        bad[2, 1, 2:] = normal
        yield f"{what} normal", _npy(bad)
    yield "all absent", _npy(np.full((2, 3, 4), np.nan))


def hostile_npz() -> Iterator[tuple[str, bytes]]:
    """``.npz`` archives: members, dtypes, shapes, values, compression, zip bombs."""
    A = np.array([[0.0, -1, 0], [0, -1, -1]])
    yield "compressed", _npz(True, A=A, b=np.zeros(2))
    yield "pickled A", _npz(A=np.array([[_Payload()] * 3], dtype=object))
    yield (
        "pickled extra member",
        _zip({"A.npy": _npy(A), "x.npy": _npy(np.array([_Payload()]), allow_pickle=True)}),
    )
    for dtype in ("U3", "bool", "complex128", "datetime64[s]", "float16", ">f8"):
        yield f"A of {dtype}", _npz(A=A.astype(dtype))
    for what, a in (
        ("1-D", np.zeros(3)),
        ("empty", np.zeros((0, 3))),
        ("no columns", np.zeros((2, 0))),
        ("NaN", np.array([[np.nan, 1, 0]])),
        ("inf", np.array([[np.inf, 1, 0]])),
        ("1e-200", np.full((3, 3), 1e-200) * np.array([[1, -1, 0], [0, 1, -1], [-1, 0, 1]])),
        ("1e300", np.array([[1e300, -1e300, 0.5]])),
        ("int64 max", np.array([[np.iinfo(np.int64).max, -1, 0]])),
        ("uint64 max", np.array([[np.iinfo(np.uint64).max, 1, 0]], dtype=np.uint64)),
        ("subnormal", np.array([[5e-324, -1, 0]])),
    ):
        yield f"A {what}", _npz(A=a)
    yield "no A", _npz(B=A)
    yield "b non-zero", _npz(A=A, b=np.ones(2))
    yield "b too long", _npz(A=A, b=np.zeros(7))
    yield "T wrong width", _npz(A=A, T=np.eye(2))
    yield "T NaN", _npz(A=A, T=np.full((2, 3), np.nan))
    big = _npy_with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (10**9, 3), }")
    yield "A header promising 24 GB", _zip({"A.npy": big})
    yield "A of a damaged header", _zip({"A.npy": _npy_with_header("{")})
    bomb = b"\x00" * (80 * 2**20)
    yield "zip bomb", _zip({"A.npy": bomb}, zipfile.ZIP_DEFLATED)
    for method in (zipfile.ZIP_BZIP2, zipfile.ZIP_LZMA):
        yield f"compression {method}", _zip({"A.npy": _npy(A)}, method)
    twice = io.BytesIO()
    with zipfile.ZipFile(twice, "w") as archive, warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "Duplicate name": the point
        archive.writestr("A.npy", _npy(A))
        archive.writestr("A.npy", _npy(np.zeros(3)))
    yield "A.npy twice, second 1-D", twice.getvalue()
    yield "a zip of text", _zip({"A.npy": b"not numpy"})
    yield "a zip in a zip", _zip({"A.npy": _npz(A=A)})
    crc = bytearray(_npz(A=A))
    crc[-60] ^= 0xFF  # inside the central directory
    yield "damaged central directory", bytes(crc)
    data = bytearray(_npz(A=A))
    data[100] ^= 0xFF  # inside A's data: the CRC no longer matches
    yield "CRC mismatch", bytes(data)
    encrypted = bytearray(_npz(A=A))
    encrypted[6] |= 0x01  # the local header's "encrypted" flag
    encrypted[encrypted.rfind(b"PK\x01\x02") + 8] |= 0x01
    yield "encrypted flag", bytes(encrypted)


def hostile_parquet() -> Iterator[tuple[str, bytes]]:
    """Parquet files: column types, missing and extra columns, values, labels."""
    import pyarrow as pa

    def with_column(name: str, values) -> bytes:
        return parquet_bytes({**_PARQUET_COLUMNS, name: values})

    yield "strings", with_column("px", ["x", "y", "z"])
    yield "lists", with_column("px", [[1.0], [2.0], []])
    yield "structs", with_column("py", [{"a": 1}, {"a": 2}, {"a": 3}])
    yield "null type", with_column("nx", pa.array([None, None, None]))
    yield "nulls", with_column("nx", [None, 0.0, 1.0])
    yield "booleans", with_column("ny", [True, True, False])
    yield "decimals", with_column("px", pa.array([1, 2, 3], pa.decimal128(5, 2)))
    yield "timestamps", with_column("px", pa.array([1, 2, 3], pa.timestamp("s")))
    yield "integers", with_column("px", [0, 1, 2])
    yield "float32", with_column("px", pa.array([0.0, 1.0, 0.5], pa.float32()))
    yield "NaN", with_column("px", [float("nan"), 1.0, 0.5])
    yield "inf", with_column("py", [float("inf"), 1.0, 0.5])
    yield "zero normal", with_column("ny", [0.0, 1.0, 0.0])
    yield "list labels", with_column("config", [["a"], ["a"], ["b"]])
    yield "integer labels", with_column("config", [1, 1, 2])
    yield "binary labels", with_column("config", [b"\xff", b"\xff", b"\x00"])
    yield "labels with line breaks", with_column("config", ["a\nb", "a\nb", "c\x0bd"])
    yield "dictionary labels", with_column("config", pa.array(["a", "a", "b"]).dictionary_encode())
    columns = dict(_PARQUET_COLUMNS)
    del columns["ny"]
    yield "missing column", parquet_bytes(columns)
    yield "extra column", parquet_bytes({**_PARQUET_COLUMNS, "nz": [0.0, 0.0, 0.0]})
    yield "no rows", parquet_bytes({k: pa.array([], pa.float64()) for k in _PARQUET_COLUMNS})
    yield "a row group per row", parquet_bytes(_PARQUET_COLUMNS, row_group_size=1)
    yield "magic only", b"PAR1PAR1"
    yield "a CSV named .parquet", _CSV.encode()


def hostile_text() -> Iterator[tuple[str, str, bytes]]:
    """``(suffix, what, bytes)`` of configuration and scene texts: limits and encodings."""
    yield ".json", "5000 levels deep", b"[" * 5000 + b"]" * 5000
    yield ".json", "a 5000-digit integer", b"[[[[" + b"1" * 5000 + b", 0], [0, 1]]]]"
    yield ".json", "NaN constant", b"[[[[NaN, 0], [0, 1]]]]"
    yield (
        ".csv",
        "a 200,000-character field",
        b"config,px,py,nx,ny\na," + b"1" * 200_000 + b",0,0,1\n",
    )
    yield ".csv", "an unterminated quote", b'config,px,py,nx,ny\n"a,0,0,0,1\n'
    yield ".csv", "a quoted line break", b'config,px,py,nx,ny\n"a\nb",0,0,0,1\n'
    yield ".csv", "NUL bytes", b"config,px,py,nx,ny\na,0\x00,0,0,1\n"
    yield ".csv", "100,000 fields", b"config,px,py,nx,ny\n" + b"1," * 100_000 + b"\n"
    yield ".yaml", "5000 levels deep", b"[" * 5000
    yield ".yaml", "a python tag", b"!!python/object/apply:os.system ['false']\n"
    yield ".yaml", "tab indentation", b"format:\n\t- x\n"


def hostile_cases() -> Iterator[Case]:
    """Every format-specific hostile file with the command lines of its format."""
    commands = {s.suffix: s.commands for s in seeds() if s.name == "configurations"}
    matrices = next(s for s in seeds() if s.suffix == ".npz").commands
    scene = next(s for s in seeds() if s.suffix == ".yaml").commands
    for what, data in hostile_npy():
        for command in commands[".npy"]:
            yield Case(what, ".npy", data, command)
    for what, data in hostile_npz():
        for command in matrices:
            yield Case(what, ".npz", data, command)
    if ".parquet" in commands:
        for what, data in hostile_parquet():
            for command in commands[".parquet"]:
                yield Case(what, ".parquet", data, command)
    for suffix, what, data in hostile_text():
        for command in commands.get(suffix, scene):
            yield Case(what, suffix, data, command)


def damaged_cases(exhaustive: bool, step: int = 1) -> Iterator[Case]:
    """Every generic damage of every seed, with each of its command lines."""
    for seed in seeds():
        replacements = seed.replacements or REPLACEMENTS
        for what, data in damaged(seed.data, exhaustive, step, replacements):
            for command in seed.commands:
                yield Case(f"{seed.name}{seed.suffix}: {what}", seed.suffix, data, command)


#: Largest file of an outside corpus tried (bytes).
CORPUS_FILE_LIMIT = 8 * 2**20


def corpus_cases(directory: Path) -> Iterator[Case]:
    """Every file under *directory* (a corpus made by others: parser test suites, files
    that crashed other readers) as every format, with each command line of that format."""
    commands: dict[str, list[tuple[str, ...]]] = {}
    for seed in seeds():
        for command in seed.commands:
            if command not in commands.setdefault(seed.suffix, []):
                commands[seed.suffix].append(command)
    for path in sorted(directory.rglob("*")):
        if not path.is_file() or path.stat().st_size > CORPUS_FILE_LIMIT:
            continue
        data = path.read_bytes()
        for suffix, lines in commands.items():
            for command in lines:
                yield Case(str(path.relative_to(directory)), suffix, data, command)


def all_cases(exhaustive: bool, step: int = 1) -> Callable[[], Iterator[Case]]:
    """Damaged seeds, then the hostile files."""

    def generate() -> Iterator[Case]:
        yield from damaged_cases(exhaustive, step)
        yield from hostile_cases()

    return generate
