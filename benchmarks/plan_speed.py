"""Where the time of ``apo-sym plan`` goes, per shipped example.

For each scene under ``examples/`` the stages are timed in one process: loading
the scene file, recognition and instantiation (``plan_scene``), building the
program and the execution check; once per process, the derivation of the
transition graph that ``plan_scene`` caches.  Every stage is printed in seconds
and as a ratio to the recognition of the same example (the decision itself, the
baseline), so that the ratios hold on any machine.

Usage: ``python benchmarks/plan_speed.py [--quick] [--json]`` (``--quick``: the
first two examples only).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _timed(fn, *args):
    start = time.perf_counter()
    out = fn(*args)
    return out, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="the first two examples only")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")
    args = parser.parse_args()
    from apo_sym.apo.execution import check_plan
    from apo_sym.apo.plan import plan_scene
    from apo_sym.apo.program import build_program
    from apo_sym.apo.scenefile import load_scene_file
    from apo_sym.transitions.graph import transition_graph

    _, graph = _timed(transition_graph)
    paths = sorted(EXAMPLES.glob("*.yaml"))[: 2 if args.quick else None]
    rows = []
    for path in paths:
        spec, load = _timed(load_scene_file, path)
        model, plan = _timed(plan_scene, spec)
        program, build = _timed(build_program, model)
        _, check = _timed(check_plan, model, program)
        rows.append(
            {"scene": path.stem, "load": load, "plan": plan, "program": build, "check": check}
        )
    if args.json:
        print(json.dumps({"transition_graph": graph, "rows": rows}, indent=1))
        return
    print(f"transition graph (once per process): {graph:.2f} s")
    print(f"{'scene':<36}{'load':>8}{'plan':>8}{'program':>9}{'check':>8}{'total':>8}  ratio")
    for r in rows:
        total = r["load"] + r["plan"] + r["program"] + r["check"]
        print(
            f"{r['scene']:<36}{r['load']:8.2f}{r['plan']:8.2f}{r['program']:9.2f}"
            f"{r['check']:8.2f}{total:8.2f}  {total / r['plan']:.1f}x plan"
        )


if __name__ == "__main__":
    main()
