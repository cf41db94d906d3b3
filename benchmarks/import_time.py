"""Cost of ``import apo_sym`` and of the first calls, against a bare interpreter.

Each measurement is a fresh interpreter (``python -c ...``), timed from outside,
best of ``--repeat`` runs; the baseline ``python -c pass`` runs in the same loop,
so the figures are comparable on a loaded machine.  Prints one JSON object:
seconds per case, the excess over the baseline, and which heavy dependencies each
case loaded.

Usage: ``python benchmarks/import_time.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

HEAVY = ("sympy", "shapely", "networkx", "matplotlib", "jsonschema", "yaml", "numpy", "cdd")

CASES = {
    "baseline: python -c pass": "pass",
    "import apo_sym": "import apo_sym",
    "import apo_sym.core": "import apo_sym.core",
    "first exact classify": "import apo_sym; apo_sym.classify([((0, 0), (0, 1))])",
    "first classify_batch": (
        "import numpy as np, apo_sym; "
        "apo_sym.classify_batch(np.zeros((1, 1, 2)), np.array([[[0.0, 1.0]]]))"
    ),
}


def _run(code: str) -> tuple[float, list[str]]:
    probe = f"{code}\nimport sys; print(' '.join(m for m in {HEAVY!r} if m in sys.modules))"
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return time.perf_counter() - start, out.stdout.split()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    best = {name: float("inf") for name in CASES}
    loaded: dict[str, list[str]] = {}
    for _ in range(args.repeat):  # interleaved, so load changes hit every case alike
        for name, code in CASES.items():
            took, loaded[name] = _run(code)
            best[name] = min(best[name], took)
    base = best["baseline: python -c pass"]
    report = {
        name: {
            "seconds": round(best[name], 4),
            "over_baseline_s": round(best[name] - base, 4),
            "heavy_modules_loaded": loaded[name],
        }
        for name in CASES
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
