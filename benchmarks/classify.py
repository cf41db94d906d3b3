"""Throughput of the numeric batch classifier, the exact classifier and a cddlib baseline.

One run, the same inputs for all three: random configurations of m = 1 … 6
contacts with small rational coordinates (so degenerate states are common), as
exact numbers for ``apo_sym.classify`` and the baseline and as floats for
``apo_sym.classify_batch``.  The exact classifier and the baselines run on the
same first configurations of the set the numeric classifier runs on.

Baselines, as a user of cddlib without this toolkit would write them:

* ``cdd_one_dd``: one exact double description per configuration (``cdd.gmp``),
  the face structure of ``A*`` (lines, rays, rank) — the reference of the target;
* ``cdd_state``: two double descriptions (``A*`` and ``A* ∩ T``), enough to name
  the state.  It also checks that all three classifiers agree.

Prints one JSON object: configurations per second for each classifier and m, and
the ratios.  The process is pinned to one core and timed by its CPU time (best
of three runs each).  The numeric classifier uses
element-wise NumPy only (no BLAS), so the OPENBLAS_CORETYPE setting of this
machine does not affect it.

Usage: ``python benchmarks/classify.py [--quick] [--seed N]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from fractions import Fraction

import cdd
import cdd.gmp
import numpy as np

import apo_sym

SIZES = {"numeric": 1_000_000, "exact_and_cdd": 1000}
QUICK = {"numeric": 20_000, "exact_and_cdd": 100}


def configurations(rng: np.random.Generator, count: int, m: int):
    """Exact configurations as integer arrays: points (p / q), normals (integers)."""
    num = rng.integers(-6, 7, size=(count, m, 2))
    den = rng.integers(1, 4, size=(count, m, 2))
    normals = rng.integers(-2, 3, size=(count, m, 2))
    zero = (normals == 0).all(axis=2)
    normals[zero] = (0, 1)
    return num, den, normals


def exact_lists(num, den, normals, count):
    return [
        [
            ((Fraction(int(a), int(b)), Fraction(int(c), int(d))), (int(e), int(f)))
            for (a, c), (b, d), (e, f) in zip(num[k], den[k], normals[k], strict=True)
        ]
        for k in range(count)
    ]


def cdd_rows(config):
    return [[0, nx, ny, px * ny - py * nx] for (px, py), (nx, ny) in config]


def cdd_generators(rows, equality=False):
    if equality:
        rows = [*rows, [0, 0, 0, 1]]
    mat = cdd.gmp.matrix_from_array(
        rows, lin_set={len(rows) - 1} if equality else set(), rep_type=cdd.RepType.INEQUALITY
    )
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    lines = [v[1:] for i, v in enumerate(gen.array) if i in gen.lin_set]
    rays = [v[1:] for i, v in enumerate(gen.array) if i not in gen.lin_set and v[0] == 0]
    return lines, rays


def cdd_rank(vectors):
    if not vectors:
        return 0
    mat = cdd.gmp.matrix_from_array([[0, *v] for v in vectors], rep_type=cdd.RepType.GENERATOR)
    return cdd.gmp.matrix_rank(mat)[2]


def cdd_face_dims(rows, equality=False):
    if not rows:  # no contact: the whole space (cddlib returns no generators)
        return (2, 2) if equality else (3, 3)
    lines, rays = cdd_generators(rows, equality)
    return len(lines), cdd_rank(lines + rays)


def cdd_one_dd(config):
    """Face structure of A*: one double description."""
    return cdd_face_dims(cdd_rows(config))


def cdd_state(config):
    """The state from two double descriptions (A* and A* ∩ T)."""
    rows = cdd_rows(config)
    (d, k), (dt, kt) = cdd_face_dims(rows), cdd_face_dims(rows, True)
    return apo_sym.core.state_from_face_dims(tuple(range(d, k + 1)), tuple(range(dt, kt + 1))).value


def rate(fn, count, repeats=3):
    """Configurations per CPU second of this process, best of *repeats* runs.

    CPU time rather than wall time: the machine is shared, and the process is
    pinned to one core, so this is the one-core throughput.
    """
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return count / best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--no-pin", action="store_true", help="do not pin to one core")
    args = parser.parse_args()
    if not args.no_pin and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    sizes = QUICK if args.quick else SIZES
    rng = np.random.default_rng(args.seed)
    out = {
        "configurations": sizes,
        "cpu": platform.processor() or platform.machine(),
        "pinned_to_one_core": not args.no_pin,
        "numpy": np.__version__,
        "configs_per_second": {},
        "ratios": {},
        "agree": {},
    }
    for m in range(1, 7):
        num, den, normals = configurations(rng, sizes["numeric"], m)
        points = num / den
        fnormals = normals.astype(float)
        exact = exact_lists(num, den, normals, sizes["exact_and_cdd"])
        apo_sym.classify_batch(points[:10], fnormals[:10])  # compile and warm up
        numeric_rate = rate(
            lambda p=points, n=fnormals: apo_sym.core.classify_batch_codes(p, n), len(points)
        )
        exact_rate = rate(lambda e=exact: [apo_sym.classify(c) for c in e], len(exact))
        one_dd_rate = rate(lambda e=exact: [cdd_one_dd(c) for c in e], len(exact))
        state_rate = rate(lambda e=exact: [cdd_state(c) for c in e], len(exact))
        names = apo_sym.classify_batch(points[: len(exact)], fnormals[: len(exact)]).tolist()
        exact_names = [apo_sym.classify(c).name for c in exact]
        out["agree"][m] = names == exact_names and [cdd_state(c) for c in exact] == exact_names
        out["configs_per_second"][m] = {
            "numeric": round(numeric_rate),
            "exact": round(exact_rate),
            "cdd_one_dd": round(one_dd_rate),
            "cdd_state": round(state_rate),
        }
        out["ratios"][m] = {
            "exact_over_cdd_one_dd": round(exact_rate / one_dd_rate, 2),
            "exact_over_cdd_state": round(exact_rate / state_rate, 2),
            "numeric_over_exact": round(numeric_rate / exact_rate, 1),
        }
    at4 = out["configs_per_second"][4]
    out["targets"] = {
        "numeric_at_m4_at_least_1e6": at4["numeric"] >= 1_000_000,
        "exact_at_least_5x_cdd_one_dd_all_m": all(
            r["exact_over_cdd_one_dd"] >= 5 for r in out["ratios"].values()
        ),
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
