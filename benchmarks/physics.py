"""How often each example's program works in MuJoCo when its parts start off their
observed storage poses: closed loop (the guarded and compliant controllers) against
open loop (every command position-controlled).

For every example scene the plan's program is run once from the observed start
(closed loop), then from ``--seeds`` starts perturbed within the scene's declared
observation noise (``apo_sym.physics.perturbed_starts``, seeds ``0 .. N-1``), closed
loop and open loop, and the passing runs are counted.  The wall-clock time of each
scene's runs is given beside them, and their ratio to the time of the nominal run
(the baseline of this run), so the cost of the perturbed runs reads without a
machine's speed.

Usage: ``python benchmarks/physics.py [--seeds N] [--scenes NAME ...] [--rst]``
(``--rst`` prints the table as reStructuredText, as on the docs page; ``--quick``
runs one small scene with two seeds, as the test suite does).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import load_scene_file
from apo_sym.physics import run_physics, success_rate

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
QUICK = ("peg_in_slot",)


def scene_row(name: str, seeds: int) -> dict[str, Any]:
    """The nominal verdict and the perturbed success rates of one example."""
    plan = plan_scene(load_scene_file(EXAMPLES / f"{name}.yaml"))
    start = time.perf_counter()
    nominal = run_physics(plan)
    baseline = time.perf_counter() - start
    row: dict[str, Any] = {"scene": name, "nominal": "passed" if nominal.ok else "failed"}
    for feedback, key in ((True, "closed"), (False, "open")):
        start = time.perf_counter()
        rate = success_rate(plan, range(seeds), feedback=feedback)
        seconds = time.perf_counter() - start
        row[key] = {"passed": rate.passed, "runs": rate.runs, "rate": rate.rate,
                    "seconds": round(seconds, 2), "per_run_vs_nominal":
                    round(seconds / rate.runs / baseline, 2)}  # fmt: skip
        row[f"{key}_failures"] = sorted({(f or "").split(": ", 1)[-1][:80]
                                         for f in rate.failures if f})  # fmt: skip
    row["nominal_seconds"] = round(baseline, 2)
    return row


def rst(rows: Sequence[dict[str, Any]], seeds: int) -> str:
    """The rows as a reStructuredText list table."""
    head = ["scene", "observed start", f"closed loop ({seeds} starts)",
            f"open loop ({seeds} starts)", "run time (s)"]  # fmt: skip
    out = [".. list-table::", "   :header-rows: 1", ""]
    out.append("   * - " + "\n     - ".join(head))
    for r in rows:
        c, o = r["closed"], r["open"]
        cells = [f"``{r['scene']}``", r["nominal"], f"{c['passed']}/{c['runs']}",
                 f"{o['passed']}/{o['runs']}", f"{r['nominal_seconds']:.2f}"]  # fmt: skip
        out.append("   * - " + "\n     - ".join(str(x) for x in cells))
    return "\n".join(out)


def main(argv: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Run the benchmark; prints JSON (or ``--rst``) and returns the rows."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=5, help="perturbed starts per scene")
    parser.add_argument("--scenes", nargs="*", default=None, help="example names (no .yaml)")
    parser.add_argument("--rst", action="store_true", help="print an rst table")
    parser.add_argument("--quick", action="store_true", help="one small scene, two seeds")
    args = parser.parse_args(argv)
    scenes = args.scenes or sorted(p.stem for p in EXAMPLES.glob("*.yaml"))
    seeds = args.seeds
    if args.quick:
        scenes, seeds = list(QUICK), 2
    rows = [scene_row(name, seeds) for name in scenes]
    if args.rst:
        print(rst(rows, seeds))
    else:
        print(json.dumps({"seeds": seeds, "rows": rows}, indent=1))
    return rows


if __name__ == "__main__":
    main()
