"""Where the NumPy fallback should stop enumerating: CPU time per configuration by m.

For each m, the same random float configurations (small-integer coordinates, so
degenerate states are common) are decided two ways in this run:

* ``enumerate``: the NumPy reference's tolerant enumeration of pairs, triples and
  quadruples (``_decide_block``, work growing as m⁴);
* ``lp``: the exact LP route, one configuration at a time
  (:func:`apo_sym.core.decide_exactly`, which calls
  :func:`apo_sym.core.decide_rows_lp` above ``EXACT_QUADRUPLE_LIMIT`` rows; below it the
  exact enumeration, so ``lp`` is measured by ``decide_rows_lp`` directly).

It prints CPU seconds per configuration of each and the ratio ``enumerate / lp``;
the crossover (ratio above 1) is where ``NUMPY_QUADRUPLE_LIMIT`` belongs.  The
machine is shared: compare the ratios of one run.

Usage: ``python benchmarks/numpy_fallback.py [--quick]``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from apo_sym.core import decide_rows_lp, integer_row_function
from apo_sym.core.numeric import _decide_block, _presence


def sample(count: int, m: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    points = rng.integers(-4, 5, size=(count, m, 2)).astype(float)
    normals = rng.integers(-2, 3, size=(count, m, 2)).astype(float)
    normals[(normals == 0).all(axis=2)] = (0.0, 1.0)
    return points, normals


def cpu(fn) -> float:
    best = float("inf")
    for _ in range(3):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return best


def measure(m: int, count: int, rng: np.random.Generator) -> dict:
    p, n = sample(count, m, rng)
    present = _presence(p, n)
    row = integer_row_function()
    rows = [
        [row(int(a), 1, int(b), 1, int(c), 1, int(d), 1) for a, b, c, d in q.tolist()]
        for q in np.concatenate([p, n], axis=2)
    ]
    enum = cpu(lambda: _decide_block(p, n, present, 1e-9)) / count
    lp = cpu(lambda: [decide_rows_lp(r) for r in rows]) / count
    return {"m": m, "enumerate_s": enum, "lp_s": lp, "ratio": enum / lp}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer sizes and configurations")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    sizes = (8, 16, 24) if args.quick else (6, 8, 10, 12, 14, 16, 18, 20, 24, 28, 32, 40)
    rows = [measure(m, 20 if args.quick else 100, rng) for m in sizes]
    crossover = next((r["m"] for r in rows if r["ratio"] > 1), None)
    print(json.dumps({"rows": rows, "first_m_where_lp_wins": crossover}, indent=1))


if __name__ == "__main__":
    main()
