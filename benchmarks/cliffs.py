"""The exact routes that used to fall off a cliff, timed against the routes they replaced.

* ``spatial``: ``spatial.classify_batch(..., tol=0)`` on one configuration of ``m``
  float contacts, decided exactly at the floats' binary values.  The route before
  (:func:`old_spatial_decision`, kept here as the baseline) solved one exact LP per
  handful of closed rows, each over every row as Fractions (work growing as m²); the
  route now merges positive multiples, closes every row in the span of the closed
  ones without an LP (at most 7 LPs), and works on integer rows.
* configurations: random floats (every row closed, ``K12``), a box on a table with
  ``m`` contacts on a grid of its bottom (many rows on one ray, none closed), and
  the box held from above too (every row closed, many duplicates).

* ``modes``: ``contact_modes`` of ``m`` coplanar contacts (a part lying on a plane,
  points random on a small integer grid, one normal) with ``planes`` sliding planes
  each.  The face keeping every contact is cut by ``planes · m`` tangent rows into
  thousands of cells; the route before (``benchmarks/refinement_before.py``, the
  refinement as it was, swapped in for the timing) visited every cell for every row,
  the route now finds the few cells each row cuts for all cells at once (NumPy on
  the signs of the row on the pool's rays) and splits only those.  The answers
  (every mode, in order, with its witness) are compared.

Each size is timed both ways in this run (CPU seconds, best of a few) and the two
answers are compared; the ratio ``before / now`` is printed.  The machine is
shared: compare the ratios of one run.

Usage: ``python benchmarks/cliffs.py [--quick]`` (``--quick``: small sizes only, the
check of ``tests/spatial/test_classification.py``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import cdd
import cdd.gmp

from apo_sym.spatial import decide_batch
from apo_sym.spatial.contact import spatial_row
from apo_sym.spatial.states import SpatialSignature

# --- the spatial route before (the baseline) ---------------------------------------------


def old_exact_rank(vectors: Sequence[Sequence[Fraction]]) -> int:
    """Rank by Fraction Gaussian elimination (the route before)."""
    rows = [[Fraction(x) for x in v] for v in vectors]
    rank = 0
    width = len(rows[0]) if rows else 0
    for col in range(width):
        pivot = next((i for i in range(rank, len(rows)) if rows[i][col] != 0), None)
        if pivot is None:
            continue
        rows[rank], rows[pivot] = rows[pivot], rows[rank]
        p = rows[rank]
        for i in range(rank + 1, len(rows)):
            f = rows[i][col] / p[col]
            if f:
                rows[i] = [a - f * b for a, b in zip(rows[i], p, strict=True)]
        rank += 1
    return rank


def old_lineality_support(vectors: Sequence[Sequence[Fraction]]) -> frozenset[int]:
    """One exact LP over every undecided row per step, every closed row an equality."""
    vecs = [tuple(Fraction(x) for x in v) for v in vectors]
    if not vecs:
        return frozenset()
    dim = len(vecs[0])
    closed = {i for i, v in enumerate(vecs) if not any(v)}
    undecided = [i for i in range(len(vecs)) if i not in closed]
    while undecided:
        known = sorted(closed - {i for i, v in enumerate(vecs) if not any(v)})
        array = [[Fraction(0), *vecs[i], Fraction(-1)] for i in undecided]
        array += [[Fraction(0), *vecs[j], Fraction(0)] for j in known]
        array.append([Fraction(1)] + [Fraction(0)] * dim + [Fraction(-1)])
        mat = cdd.gmp.matrix_from_array(
            array,
            lin_set=set(range(len(undecided), len(undecided) + len(known))),
            rep_type=cdd.RepType.INEQUALITY,
            obj_type=cdd.LPObjType.MAX,
            obj_func=[Fraction(0)] * (dim + 1) + [Fraction(1)],
        )
        lp = cdd.gmp.linprog_from_matrix(mat)
        cdd.gmp.linprog_solve(lp, cdd.LPSolverType.CRISS_CROSS)
        if lp.obj_value > 0:
            break
        proved = {undecided[k] for k, y in lp.dual_solution if k < len(undecided) and y != 0}
        closed |= proved
        undecided = [i for i in undecided if i not in proved]
    return frozenset(closed)


def old_spatial_decision(points: np.ndarray, normals: np.ndarray) -> tuple:
    """Signature and supports of one float configuration at its binary values, as before."""
    rows = [
        spatial_row([Fraction(x) for x in pt], [Fraction(x) for x in nm])
        for pt, nm in zip(points.tolist(), normals.tolist(), strict=True)
    ]
    units = [r[:3] for r in rows]
    z, zt = old_lineality_support(rows), old_lineality_support(units)
    sig = SpatialSignature(
        old_exact_rank(rows),
        old_exact_rank([rows[i] for i in sorted(z)]),
        old_exact_rank(units),
        old_exact_rank([units[i] for i in sorted(zt)]),
    )
    return tuple(sig), sorted(z), sorted(zt)


def new_spatial_decision(points: np.ndarray, normals: np.ndarray) -> tuple:
    """The same through the library: ``decide_batch(..., tol=0)`` of one configuration."""
    d = decide_batch(points[None], normals[None], tol=0)
    return (
        tuple(d.signatures[0].tolist()),
        np.flatnonzero(d.maintained[0]).tolist(),
        np.flatnonzero(d.maintained_by_translations[0]).tolist(),
    )


def spatial_configuration(kind: str, m: int, rng: np.random.Generator) -> tuple:
    """``(points, normals)`` of shape ``(m, 3)``: random, on a table, or clamped."""
    if kind == "random":
        return rng.uniform(-1, 1, (m, 3)), rng.normal(size=(m, 3))
    side = int(np.ceil(np.sqrt(m)))
    grid = np.array([(i % side, i // side, 0) for i in range(m)], dtype=float) / side
    up = np.tile([0.0, 0.0, 1.0], (m, 1))
    if kind == "table":
        return grid, up
    top = grid + np.array([0, 0, 1])  # "clamped": every other contact pushes down from above
    return np.where(np.arange(m)[:, None] % 2 == 0, grid, top), np.where(
        np.arange(m)[:, None] % 2 == 0, up, -up
    )


# --- the ss-mode refinement before and now -------------------------------------------------


def coplanar_contacts(m: int, seed: int) -> list:
    """*m* contacts of a part lying on the plane ``z = 0``, points on a small grid."""
    rng = np.random.default_rng(seed)
    return [((int(x), int(y), 0), (0, 0, 1)) for x, y in rng.integers(-9, 10, size=(m, 2))]


def modes_answer(contacts: list, planes: int, before: bool) -> list:
    """Every mode (kept contacts, tangent signs, dimension, witness), by either route."""
    from unittest import mock

    from apo_sym.modes import _lattice, contact_modes

    if before:
        old = _load("refinement_before")
        with mock.patch.object(_lattice, "refine", old.refine):
            ms = contact_modes(contacts, planes=planes)
    else:
        ms = contact_modes(contacts, planes=planes)
    return [(m.contacts, m.tangents, m.dim, tuple(m.witness)) for m in ms]


def _load(name: str) -> Any:
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, Path(__file__).with_name(f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def modes_rows(sizes: Sequence[int], planes: int, repeat: int) -> list[dict]:
    out = []
    for m in sizes:
        contacts = coplanar_contacts(m, m)
        before, old = cpu(lambda c=contacts: modes_answer(c, planes, True), repeat)
        now, new = cpu(lambda c=contacts: modes_answer(c, planes, False), repeat)
        out.append(
            {
                "cliff": f"coplanar modes, planes={planes}",
                "m": m,
                "modes": len(new),
                "before_s": round(before, 4),
                "now_s": round(now, 4),
                "ratio": round(before / max(now, 1e-9), 1),
                "same_answer": old == new,
            }
        )
    return out


# --- timing --------------------------------------------------------------------------------


def cpu(fn: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    """Best CPU seconds of *repeat* runs, and the answer."""
    best, answer = float("inf"), None
    for _ in range(repeat):
        start = time.process_time()
        answer = fn()
        best = min(best, time.process_time() - start)
    return best, answer


def spatial_rows(sizes: Sequence[int], repeat: int) -> list[dict]:
    out = []
    for kind in ("random", "table", "clamped"):
        for m in sizes:
            p, n = spatial_configuration(kind, m, np.random.default_rng(m))
            before, old = cpu(lambda p=p, n=n: old_spatial_decision(p, n), repeat)
            now, new = cpu(lambda p=p, n=n: new_spatial_decision(p, n), repeat)
            out.append(
                {
                    "cliff": "spatial tol=0",
                    "configuration": kind,
                    "m": m,
                    "before_s": round(before, 4),
                    "now_s": round(now, 4),
                    "ratio": round(before / max(now, 1e-9), 1),
                    "same_answer": old == new,
                    "signature": list(new[0]),
                }
            )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (the suite's check)")
    args = parser.parse_args()
    sizes = (8, 40) if args.quick else (100, 300, 1000)
    rows = spatial_rows(sizes, 1)
    rows += modes_rows((4, 8) if args.quick else (10, 20, 40), 4, 1)
    print(json.dumps({"rows": rows}, indent=1))


if __name__ == "__main__":
    main()
