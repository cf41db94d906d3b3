"""Throughput of the spatial batch classifier against the exact spatial classifier.

One run, the same inputs for both: random configurations of m contacts with integer
points in [-3, 3]³ and normals in {-1, 0, 1}³ (so degenerate states are common), as
floats for ``apo_sym.spatial.classify_batch`` (default tolerance, one worker) and as
integers for the exact ``apo_sym.spatial.classify``, for m = 1 … 12.  Pinned to one
core, CPU time, best of three.  The batch's answers are checked against the exact ones
on every configuration both ran.

Sections of the printed JSON object:

* ``configs_per_second``: ``batch`` (the default backend) and ``exact`` per m, and
  ``microseconds_per_configuration`` of the batch;
* ``ratios``: batch over exact per m, in this run;
* ``growth``: the exponent ``k`` of the batch's cost ``∝ m^k`` between m = 6 and 12;
* ``m6``: at m = 6, configurations per second of the pure-Python reference, of a
  batched ``numpy.linalg.svd`` of the rows alone (the first step a NumPy
  implementation would need), and of the batch on one and on two workers (wall time,
  best of three, measured before the process is pinned);
* ``agree`` per m, and ``targets``.

The machine may be shared: compare the ratios of one run (``load`` records the load
average at the start).

Usage: ``python benchmarks/spatial_batch.py [--quick] [--seed N] [--out FILE.json]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import time
from pathlib import Path

import numpy as np

from apo_sym.spatial import active_spatial_backend, classify, classify_batch, decide_batch

M_TABLE = tuple(range(1, 13))


def configurations(rng: np.random.Generator, count: int, m: int):
    """Integer points and non-zero integer normals, ``(count, m, 3)`` each."""
    points = rng.integers(-3, 4, size=(count, m, 3))
    normals = rng.integers(-1, 2, size=(count, m, 3))
    normals[(normals == 0).all(axis=2)] = (0, 0, 1)
    return points, normals


def exact_lists(points: np.ndarray, normals: np.ndarray) -> list:
    return [
        [(tuple(map(int, p)), tuple(map(int, n))) for p, n in zip(ps, ns, strict=True)]
        for ps, ns in zip(points, normals, strict=True)
    ]


def rate(fn, count: int, repeats: int = 3) -> float:
    """Configurations per CPU second of this process, best of *repeats* runs."""
    best = math.inf
    for _ in range(repeats):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return count / best


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def sizes(m: int, quick: bool) -> tuple[int, int]:
    """(batch configurations, exact configurations) for m contacts."""
    batch, exact = (200_000 if m <= 6 else 50_000), (120 if m <= 6 else 40)
    return (batch // 20, exact // 4) if quick else (batch, exact)


def wall_rate(fn, count: int, repeats: int = 3) -> float:
    """Configurations per wall-clock second, best of *repeats* runs (for threads)."""
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return count / best


def m6_section(rng: np.random.Generator, quick: bool) -> dict:
    """The reference, a batched SVD of the rows and the batch's threads at m = 6."""
    points, normals = configurations(rng, 20_000 if quick else 400_000, 6)
    p, n = points.astype(float), normals.astype(float)
    rows = np.concatenate([n, np.cross(p, n)], axis=2)[:20_000]
    few = 20 if quick else 200
    out = {
        "reference": round(rate(lambda: decide_batch(p[:few], n[:few], backend="reference"), few)),
        "numpy_svd_of_rows": round(rate(lambda: np.linalg.svd(rows, compute_uv=False), len(rows))),
    }
    for workers in (1, 2):
        run = lambda w=workers: classify_batch(p, n, workers=w)  # noqa: E731
        out[f"batch_{workers}_worker"] = round(wall_rate(run, len(p)))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--out", type=Path, help="also write the JSON object to this file")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    out = {
        "cpu": cpu_name(),
        "cores": os.cpu_count(),
        "load": [round(x, 2) for x in os.getloadavg()],
        "numpy": np.__version__,
        "backend": active_spatial_backend(),
    }
    out["m6"] = m6_section(rng, args.quick)
    cores = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    if cores:
        os.sched_setaffinity(0, {min(cores)})
    out["pinned_to_one_core"] = bool(cores)
    per_second, micro, ratios, agree = {}, {}, {}, {}
    for m in M_TABLE:
        count, few = sizes(m, args.quick)
        points, normals = configurations(rng, count, m)
        p, n = points.astype(float), normals.astype(float)
        exact = exact_lists(points[:few], normals[:few])
        classify_batch(p[:10], n[:10])  # warm up
        batch_rate = rate(lambda p=p, n=n: classify_batch(p, n), count)
        exact_rate = rate(lambda e=exact: [classify(c) for c in e], few)
        names = classify_batch(p[:few], n[:few]).tolist()
        agree[m] = names == [classify(c).state.name for c in exact]
        per_second[m] = {"batch": round(batch_rate), "exact": round(exact_rate)}
        micro[m] = round(1e6 / batch_rate, 3)
        ratios[m] = round(batch_rate / exact_rate, 1)
    out["configs_per_second"] = per_second
    out["microseconds_per_configuration"] = micro
    out["ratios"] = ratios
    out["growth"] = round(math.log(micro[12] / micro[6]) / math.log(2), 2)
    out["agree"] = agree
    out["targets"] = {
        "batch_at_least_1000x_exact_at_m6": ratios[6] >= 1000,
        "batch_agrees_with_exact": all(agree.values()),
    }
    text = json.dumps(out, indent=1)
    print(text)
    if args.out:
        args.out.write_text(text + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
