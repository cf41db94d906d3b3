"""Agreement of the numeric classifier with the exact one on a million configurations and more.

Three samples, each configuration with m = 0 … 6 contacts (``m`` uniform):

``rational``
    Exact configurations with small rational coordinates (degenerate states are
    common), moved by an exact rational rotation and shift, then converted to
    floats.  Reference: the exact state of the rational configuration.  This is
    (a): degenerate configurations perturbed only by rounding must keep their
    state.
``grid``
    Floats on coarse binary grids (exactly representable, so exactly degenerate
    as floats).  Reference: the exact state of the floats.
``generic``
    Gaussian floats.  Reference: the exact state of the floats (``Fraction(x)``
    is exact).  This is (b).

Prints one JSON object with, per sample, the number of configurations, the
number that agree, the states seen, the first disagreements and how many
configurations the numeric classifier handed to its exact fallback.

Usage: ``python benchmarks/agreement.py [--size N] [--seed S]`` (``--size`` is
the number of configurations per sample; the default, 400 000, makes 1 200 000).
"""

from __future__ import annotations

import argparse
import json
import time
from collections import Counter
from fractions import Fraction

import numpy as np

import apo_sym
from apo_sym.core.numeric import STATE_CODES, decide_batch, decide_exactly


def padded(rng: np.random.Generator, count: int) -> np.ndarray:
    """Mask of absent contact slots: configuration k has m_k ~ U{0..6} contacts."""
    m = rng.integers(0, 7, size=count)
    return np.arange(6)[None, :] >= m[:, None]


def rational_sample(rng: np.random.Generator, count: int):
    absent = padded(rng, count)
    num = rng.integers(-6, 7, size=(count, 6, 2))
    den = rng.integers(1, 4, size=(count, 6, 2))
    normals = rng.integers(-2, 3, size=(count, 6, 2))
    normals[(normals == 0).all(axis=2)] = (0, 1)
    tangent = rng.integers(-5, 6, size=count) / Fraction(4)
    shift = rng.integers(-20, 21, size=(count, 2))
    exact_states, points, fnormals = (
        [],
        np.full((count, 6, 2), np.nan),
        np.full((count, 6, 2), np.nan),
    )
    for k in range(count):
        t = Fraction(tangent[k])
        c, s = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
        contacts = []
        for j in np.flatnonzero(~absent[k]):
            px, py = (Fraction(int(a), int(b)) for a, b in zip(num[k, j], den[k, j], strict=True))
            nx, ny = (int(v) for v in normals[k, j])
            p = (
                c * px - s * py + int(shift[k, 0]) / Fraction(3),
                s * px + c * py + int(shift[k, 1]),
            )
            n = (c * nx - s * ny, s * nx + c * ny)
            contacts.append((p, n))
            points[k, j], fnormals[k, j] = [float(v) for v in p], [float(v) for v in n]
        exact_states.append(apo_sym.classify(contacts).name)
    return points, fnormals, exact_states


def grid_sample(rng: np.random.Generator, count: int):
    absent = padded(rng, count)
    points = (
        rng.integers(-8, 9, size=(count, 6, 2))
        / 4.0
        * rng.choice([1.0, 64.0, 1 / 64], size=(count, 1, 1))
    )
    normals = rng.integers(-2, 3, size=(count, 6, 2)) / 2.0
    normals[(normals == 0).all(axis=2)] = (0.0, 0.5)
    points[absent], normals[absent] = np.nan, np.nan
    return points, normals, exact_of_floats(points, normals)


def generic_sample(rng: np.random.Generator, count: int):
    absent = padded(rng, count)
    points = rng.normal(scale=3.0, size=(count, 6, 2))
    normals = rng.normal(size=(count, 6, 2))
    points[absent], normals[absent] = np.nan, np.nan
    return points, normals, exact_of_floats(points, normals)


def exact_of_floats(points: np.ndarray, normals: np.ndarray) -> list[str]:
    out = []
    for p, n in zip(points, normals, strict=True):
        here = ~np.isnan(p[:, 0])
        out.append(decide_exactly(p[here], n[here]).state.value)
    return out


def compare(points, normals, reference):
    start = time.perf_counter()
    decision = decide_batch(points, normals, with_maintained=False)
    seconds = time.perf_counter() - start
    names = np.array([s.value for s in STATE_CODES])[decision.codes]
    reference = np.array(reference)
    wrong = np.flatnonzero(names != reference)
    return {
        "configurations": len(reference),
        "agree": int(len(reference) - wrong.size),
        "agreement": float(1 - wrong.size / len(reference)),
        "exactly_decided": int(decision.exactly_decided.size),
        "states": dict(sorted(Counter(reference.tolist()).items())),
        "numeric_seconds": round(seconds, 3),
        "first_disagreements": [
            {
                "points": points[k].tolist(),
                "normals": normals[k].tolist(),
                "numeric": str(names[k]),
                "exact": str(reference[k]),
            }
            for k in wrong[:5]
        ],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=400_000, help="configurations per sample")
    parser.add_argument("--seed", type=int, default=6)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    out = {"tolerance": apo_sym.core.DEFAULT_TOLERANCE, "samples": {}}
    for name, sample in (
        ("rational", rational_sample),
        ("grid", grid_sample),
        ("generic", generic_sample),
    ):
        start = time.perf_counter()
        points, normals, reference = sample(rng, args.size)
        out["samples"][name] = compare(points, normals, reference)
        out["samples"][name]["total_seconds"] = round(time.perf_counter() - start, 1)
    samples = out["samples"].values()
    out["total"] = {
        "configurations": sum(s["configurations"] for s in samples),
        "agree": sum(s["agree"] for s in samples),
        "states_seen": len(set().union(*(s["states"] for s in samples))),
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
