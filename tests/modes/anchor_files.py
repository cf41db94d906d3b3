"""The anchors' ``.npz`` test files, rebuilt: ``python -m tests.modes.anchor_files DIR``.

CMGMP (github.com/XianyiCheng/CMGMP, ``cmgmp/external/modus/data/test``) stores its
mode-enumeration tests as ``.npz`` files that the project must read as they are; the
repository carries no licence, so its files are not copied here.  This module writes
files of the same layout, written the way CMGMP's ``gen_test_data.py`` writes them
(``numpy.savez_compressed``):

* ``cs_modes/<case>.npz``: ``A`` (``n × 6`` float64, ``A x ≤ 0``), ``b`` (``n × 1``
  float64 round-off, ``5 · 2⁻⁵⁸ ≈ 1.7347e-17`` as CMGMP stores), ``T`` (``2n × 6``,
  two tangent rows per contact) and ``cs_modes`` (``uint32`` codes of ``'c'``/``'s'``,
  one row per cs mode);
* ``ss_modes/<case>.npz``: ``A``, ``b``, ``T`` and, under each cs string
  (``"cscs"``), the ``uint32`` codes of the modus strings of its ss modes; like
  CMGMP's, the lists leave out the zero twist's mode and the all-separating mode.

The cases are CMGMP's: a unit cube centred at the origin on a table (``box-1``),
with one to four walls (``box-2`` … ``box-5``), and a 0.8-wide cube on it
(``box-box-1``, twists of both bodies).  The float rows carry round-off of the kind
CMGMP's do: normals tilted by ``2.22e-14``, so that ``0.5`` is stored as
``0.5000000000000111`` and ``0`` as ``2.2e-14`` or ``4.9e-28``.  The stored mode
lists are the independent LP refinement's
(:func:`apo_sym.modes.lp_refinement_modes`) on the exact geometry meant, not the
enumerator's.
"""

from __future__ import annotations

import sys
from fractions import Fraction
from pathlib import Path

import numpy as np

#: b of every contact, as CMGMP stores it (float round-off of a zero distance).
B_ROUND_OFF = 5 * 2.0**-58
#: The normals' tilt (a float residue of CMGMP's size: 100 machine epsilons).
TILT = 100 * 2.0**-52

HALF = Fraction(1, 2)
#: Faces of the unit cube centred at the origin: (normal into the cube, the axis it fixes).
WALLS = {
    "floor": ((0, 0, 1), 2, -HALF),
    "y-": ((0, 1, 0), 1, -HALF),
    "x-": ((1, 0, 0), 0, -HALF),
    "x+": ((-1, 0, 0), 0, HALF),
    "y+": ((0, -1, 0), 1, HALF),
}
CASES = {
    "box-1": ["floor"],
    "box-2": ["floor", "y-"],
    "box-3": ["floor", "y-", "x-"],
    "box-4": ["floor", "y-", "x-", "x+"],
    "box-5": ["floor", "y-", "x-", "x+", "y+"],
}
#: The anchors' counts, read from CMGMP's own files (commit 7d4d1c7): cs modes, and
#: ss modes without the zero twist's and the all-separating mode.
CS_COUNTS = {"box-1": 10, "box-2": 46, "box-3": 136, "box-4": 10, "box-5": 2, "box-box-1": 100}
SS_COUNTS = {"box-1": 194, "box-2": 226}


def face_contacts(wall: str, size: Fraction = Fraction(1)) -> list[tuple[tuple, tuple]]:
    """The four vertex contacts of one face: exact points and normals."""
    normal, axis, level = WALLS[wall]
    h = size / 2
    out = []
    for a in (-h, h):
        for b in (-h, h):
            p = [a, b]
            p.insert(axis, level)
            out.append((tuple(p), normal))
    return out


def exact_rows(contacts, planes: int):
    """``A x ≤ 0`` rows ``−(n, p × n)`` and tangent rows ``(d, p × d)``, exact."""
    from apo_sym.modes import spatial_rows

    rows, tangents = [], []
    for p, n in contacts:
        r, ts = spatial_rows(p, n, planes)
        rows.append([-v for v in r])
        tangents += [list(t) for t in ts]
    return rows, tangents


def float_rows(contacts, planes: int, tilt: float = TILT):
    """The same rows computed in float from normals tilted by *tilt* (CMGMP-like round-off)."""
    rows, tangents = [], []
    for index, (p, n) in enumerate(contacts):
        p = np.array([float(v) for v in p])
        n = np.array([float(v) for v in n])
        s = (0, -1, 1, -1)[index % 4] * tilt
        n = n + s * np.roll(np.abs(n), 1) - s * np.roll(np.abs(n), 2)
        rows.append(-np.concatenate([n, np.cross(p, n)]))
        axis = max(i for i in range(3) if abs(n[i]) == min(abs(n)))
        u1 = np.cross(n, np.eye(3)[axis])
        u2 = np.cross(n, u1) / np.linalg.norm(n)
        tangents += [np.concatenate([d, np.cross(p, d)]) for d in (u1, u2)[:planes]]
    return np.array(rows), np.array(tangents)


def stacked(planes: int, exact: bool):
    """``box-box-1``: the cube on the table, a 0.8-wide cube on it (12-D twists)."""
    lower = face_contacts("floor")
    upper = [((x, y, HALF), n) for (x, y, _), n in face_contacts("floor", Fraction(4, 5))]
    make = exact_rows if exact else float_rows
    r0, t0 = make(lower, planes)
    r1, t1 = make(upper, planes)
    zero = [0] * 6
    rows = [[*r, *zero] for r in r0] + [[*(-v for v in r), *r] for r in r1]
    tangents = [[*t, *zero] for t in t0] + [[*(-v for v in t), *t] for t in t1]
    return np.array(rows, dtype=object if exact else float), tangents


def case_rows(case: str, exact: bool):
    if case == "box-box-1":
        return stacked(2, exact)
    contacts = [c for wall in CASES[case] for c in face_contacts(wall)]
    return (exact_rows if exact else float_rows)(contacts, 2)


def _codes(strings: list[str]) -> np.ndarray:
    """Strings as CMGMP stores them: ``np.array(list of chars).view(np.uint32)``."""
    return np.array([list(s) for s in strings]).view(np.uint32)


def write_cs(case: str, directory: Path) -> Path:
    from apo_sym.modes import lp_refinement_modes

    A, T = case_rows(case, exact=False)
    rows, _ = case_rows(case, exact=True)
    ge = [[-Fraction(v) for v in r] for r in rows]
    keys = lp_refinement_modes(ge)
    cs = ["".join("c" if c == "0" else "s" for c in key[0]) for key in keys]
    b = np.full((len(A), 1), B_ROUND_OFF)
    path = directory / "cs_modes" / f"{case}.npz"
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, A=A, b=b, T=np.array(T, dtype=float), cs_modes=_codes(cs))
    return path


def write_ss(case: str, directory: Path) -> Path:
    from apo_sym.modes import lp_refinement_modes

    A, T = case_rows(case, exact=False)
    rows, tangents = case_rows(case, exact=True)
    ge = [[-Fraction(v) for v in r] for r in rows]
    keys = lp_refinement_modes(ge, [[Fraction(v) for v in t] for t in tangents], 2)
    n = len(rows)
    faces: dict[str, list[str]] = {}
    for cs, tan in keys:
        if "0" not in cs or ("-" not in cs and not any(any(t) for t in tan)):
            continue  # CMGMP's ss lists: no all-separating mode, no zero twist
        signs = "".join({1: "+", -1: "-", 0: "0"}[s] for t in tan for s in t)
        faces.setdefault(cs.replace("0", "c").replace("-", "s"), []).append(cs + signs)
    arrays = {face: _codes(strings) for face, strings in faces.items()}
    arrays.update(A=A, b=np.full((n, 1), B_ROUND_OFF), T=np.array(T, dtype=float))
    path = directory / "ss_modes" / f"{case}.npz"
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **arrays)
    return path


def main(argv: list[str]) -> None:
    directory = Path(argv[0]) if argv else Path(__file__).parents[1] / "data" / "anchors"
    for case in CS_COUNTS:
        print(write_cs(case, directory))
    for case in SS_COUNTS:
        print(write_ss(case, directory))


if __name__ == "__main__":
    main(sys.argv[1:])
