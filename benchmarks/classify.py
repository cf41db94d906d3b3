"""Throughput of the numeric batch classifier, the exact classifier and a cddlib baseline.

One run, the same inputs for all: random configurations of m contacts with small
rational coordinates (so degenerate states are common), as exact numbers for
``apo_sym.classify`` and the baselines and as floats for ``apo_sym.classify_batch``.

Sections of the printed JSON object:

* ``m4``: the numeric classifier at m = 4 — the NumPy reference path, the compiled
  kernel on one worker and on two (wall time, best of five), their ratios, and the
  fraction of the memory bound (128 bytes read and 1 written per configuration at
  the read bandwidth of this machine, measured in the same run);
* ``configs_per_second`` and ``ratios``: the m-scaling table over m = 1 … 64 for the
  numeric classifier (default backend), the exact classifier, one exact double
  description per configuration (``cdd_one_dd``: the face structure of ``A*``, the
  reference of the targets) and two (``cdd_state``: ``A*`` and ``A* ∩ T``, enough to
  name the state).  Pinned to one core, CPU time, best of three;
* ``dask`` (with ``--dask``): a dask.distributed local cluster of two workers against
  the single-process kernel on the same array.

The machine is shared: compare the ratios of one run, not rates across runs
(``load`` records the load average at the start).

Usage: ``python benchmarks/classify.py [--quick] [--dask] [--seed N]``.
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
import apo_sym.core

M_TABLE = (1, 2, 3, 4, 5, 6, 8, 12, 16, 24, 32, 48, 64)


def sizes(m: int, quick: bool) -> tuple[int, int]:
    """(numeric configurations, exact and cdd configurations) for m contacts."""
    numeric = 400_000 if m <= 6 else 40_000 if m <= 16 else 400
    exact = 400 if m <= 8 else 100 if m <= 24 else 30
    return (max(numeric // 20, 50), max(exact // 10, 5)) if quick else (numeric, exact)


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


def wall_rate(fn, count, repeats=5):
    """Configurations per wall-clock second, best of *repeats* runs (for threads)."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return count / best


def read_bandwidth() -> float:
    """Bytes per second read by a sum over a 256 MB array (best of five)."""
    data = np.ones(2**25)
    return wall_rate(data.sum, data.nbytes)


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def m4_section(rng: np.random.Generator, quick: bool) -> dict:
    count = 200_000 if quick else 2_000_000
    num, den, normals = configurations(rng, count, 4)
    points, fnormals = num / den, normals.astype(float)
    core = apo_sym.core

    def run(**kw):
        return lambda: core.classify_batch_codes(points, fnormals, **kw)

    reference = core.classify_batch_codes(points, fnormals, backend="numpy")
    out = {"configurations": count, "backend": core.active_backend()}
    out["numpy"] = round(wall_rate(run(backend="numpy"), count, 3))
    if core.active_backend() == "compiled":
        for workers in (1, 2):
            got = core.classify_batch_codes(points, fnormals, workers=workers)
            assert np.array_equal(got, reference), "compiled kernel differs from NumPy"
            out[f"compiled_{workers}_worker"] = round(wall_rate(run(workers=workers), count))
        one = out["compiled_1_worker"]
        out["compiled_over_numpy"] = round(one / out["numpy"], 1)
        out["two_workers_over_one"] = round(out["compiled_2_worker"] / one, 2)
    bound = read_bandwidth() / 129  # 128 B in, 1 B out per configuration
    out["memory_bound"] = round(bound)
    best = out.get("compiled_1_worker", out["numpy"])
    out["fraction_of_memory_bound"] = round(best / bound, 3)
    return out


def dask_section(rng: np.random.Generator, quick: bool) -> dict:
    import dask.array as da
    import distributed

    count = 200_000 if quick else 4_000_000
    num, den, normals = configurations(rng, count, 4)
    points, fnormals = num / den, normals.astype(float)
    single = wall_rate(lambda: apo_sym.core.classify_batch_codes(points, fnormals), count, 3)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        p = client.scatter(points, broadcast=True)
        n = client.scatter(fnormals, broadcast=True)
        del p, n
        chunk = count // 8
        lazy_p = da.from_array(points, chunks=(chunk, 4, 2))
        lazy_n = da.from_array(fnormals, chunks=(chunk, 4, 2))
        lazy_p, lazy_n = client.persist([lazy_p, lazy_n])

        def go():
            return apo_sym.core.classify_batch_codes(lazy_p, lazy_n).compute()

        go()
        cluster_rate = wall_rate(go, count, 3)
    return {
        "configurations": count,
        "single_process_kernel": round(single),
        "local_cluster_two_workers": round(cluster_rate),
        "cluster_over_single": round(cluster_rate / single, 2),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    parser.add_argument("--dask", action="store_true", help="also time a local Dask cluster")
    parser.add_argument("--seed", type=int, default=2026)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    out = {
        "cpu": cpu_name(),
        "cores": os.cpu_count(),
        "load": [round(x, 2) for x in os.getloadavg()],
        "numpy": np.__version__,
        "m4": m4_section(rng, args.quick),
    }
    if args.dask:
        out["dask"] = dask_section(rng, args.quick)
    cores = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    if cores:
        os.sched_setaffinity(0, {min(cores)})
    out.update({"pinned_to_one_core": bool(cores), "configs_per_second": {}, "ratios": {}})
    out["agree"] = {}
    for m in M_TABLE:
        count, few = sizes(m, args.quick)
        num, den, normals = configurations(rng, count, m)
        points = num / den
        fnormals = normals.astype(float)
        exact = exact_lists(num, den, normals, few)
        apo_sym.classify_batch(points[:10], fnormals[:10])  # warm up
        numeric_rate = rate(
            lambda p=points, n=fnormals: apo_sym.core.classify_batch_codes(p, n), len(points)
        )
        exact_rate = rate(lambda e=exact: [apo_sym.classify(c) for c in e], len(exact))
        one_dd_rate = rate(lambda e=exact: [cdd_one_dd(c) for c in e], len(exact))
        state_rate = rate(lambda e=exact: [cdd_state(c) for c in e], len(exact), 1)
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
            "numeric_over_cdd_one_dd": round(numeric_rate / one_dd_rate, 1),
            "exact_over_cdd_state": round(exact_rate / state_rate, 2),
            "numeric_over_exact": round(numeric_rate / exact_rate, 1),
        }
    m4, ratios = out["m4"], out["ratios"]
    out["targets"] = {
        "compiled_at_least_10x_numpy_at_m4": m4.get("compiled_over_numpy", 0) >= 10,
        "two_workers_at_least_1_7x": m4.get("two_workers_over_one", 0) >= 1.7,
        "exact_at_least_30x_cdd_one_dd_at_m4": ratios[4]["exact_over_cdd_one_dd"] >= 30,
        "exact_at_least_cdd_one_dd_all_m": all(
            r["exact_over_cdd_one_dd"] >= 1 for r in ratios.values()
        ),
        "numeric_at_least_5x_cdd_one_dd_all_m": all(
            r["numeric_over_cdd_one_dd"] >= 5 for r in ratios.values()
        ),
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
