"""Spatial classifier (ranks + one exact LP per cone) against two double descriptions.

One run, the same inputs for both: random configurations of m contacts with integer
points in [-3, 3]³ and normals in {-1, 0, 1}³ (so degenerate states are common), for
m = 4, 8, 16, 32, 64.  The baseline is ``classify_by_double_description`` (cddlib's
exact double description of ``A*`` and ``A* ∩ T``); both results are compared.  Prints
one JSON object: seconds per configuration for each and the ratio baseline / classify,
measured by CPU time in this process (best of three).

Usage: ``python benchmarks/spatial_classify.py [--quick] [--seed N]``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from apo_sym.spatial import classify, classify_by_double_description


def configurations(rng: np.random.Generator, m: int, count: int) -> list[list]:
    out = []
    for _ in range(count):
        contacts = []
        while len(contacts) < m:
            n = tuple(int(x) for x in rng.integers(-1, 2, size=3))
            if any(n):
                contacts.append((tuple(int(x) for x in rng.integers(-3, 4, size=3)), n))
        out.append(contacts)
    return out


def best_time(fn, items) -> float:
    best = float("inf")
    for _ in range(3):
        start = time.process_time()
        for c in items:
            fn(c)
        best = min(best, time.process_time() - start)
    return best / len(items)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer configurations")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    count = 3 if args.quick else 10
    result = {}
    for m in (4, 8, 16, 32, 64):
        items = configurations(rng, m, count)
        for c in items:
            a, b = classify(c), classify_by_double_description(c)
            if (a.signature, a.maintained, a.maintained_by_translations) != (
                b.signature,
                b.maintained,
                b.maintained_by_translations,
            ):
                raise SystemExit(f"disagreement on {c}")
        t_lp = best_time(classify, items)
        t_dd = best_time(classify_by_double_description, items)
        result[str(m)] = {
            "classify_s": round(t_lp, 5),
            "double_description_s": round(t_dd, 5),
            "ratio_dd_over_classify": round(t_dd / t_lp, 2),
        }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
