"""How the planner copes with observation noise: right plans, refusals, flags, wrong plans.

For every scene (the shipped example and the scenes made for this: a snug peg
pushed into a slot, a tile turned into a pocket about its corner, two parts with
a push into a corner and a re-grasp) and every noise level, N noisy copies are
made: every stored and observed pose gets an error drawn uniformly from
``[-p, p]`` on x and y and ``[-a, a]`` on the angle.  Two regimes:

``declared``
    the scene file declares its noise as ``observation_noise: {position: p + 0.004,
    angle: a + 0.1}`` (the example files already carry observation errors up to
    0.004 inch and 0.1°);
``undeclared``
    the scene keeps the default noise (0.005 inch, 0.1°) and the real error is 1, 2
    and 3 times it (the added error makes up the difference to the files' own).

Each copy is planned and its program run through the execution check, and counted as

``right``
    planned, checked, every stored and observed key frame recognised in the state of
    the noise-free plan, the same kinds of motion planned, and nothing flagged;
``refused``
    the planner refused it (a :class:`~apo_sym.errors.PlanningError`, e.g. an
    ambiguous observation);
``flagged``
    planned, with a key frame that another reading nearly fits (its ``near``
    readings) or a motion decision that a larger error could flip (the part's
    ``near_motions``), which ``apo-sym plan`` prints as warnings and ``--strict``
    refuses;
``caught``
    planned and not flagged, but the execution check failed;
``wrong``
    planned with other states or other motions (a rotation for a translation, a
    slide more or less), not flagged, and the check passed -- the failure the planner
    must never have.

Usage: ``python benchmarks/plan_noise.py [--copies N] [--seed S] [--rst] [--quick]``
(``--rst`` prints the table as reStructuredText, as in the docs; ``--quick`` one
copy of the first scene per level).
"""

from __future__ import annotations

import argparse
import copy
import json
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from apo_sym.apo.execution import check_plan
from apo_sym.apo.plan import plan_scene
from apo_sym.apo.scenefile import scene_from_data
from apo_sym.errors import PlanningError, VerificationError

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SCENES = ("three_part_assembly", "snug_peg_in_slot", "tile_into_pocket", "two_parts")
#: (position inch, angle degrees) bounds of the added noise
LEVELS = ((0.002, 0.1), (0.005, 0.25), (0.01, 0.5), (0.02, 1.0))
#: the largest observation error already in the example files
BASELINE = (0.004, 0.1)
#: the default observation noise (inch, degrees) and the multiples of it the real error
#: reaches in the undeclared regime
DEFAULT_NOISE = (0.005, 0.1)
MULTIPLES = (1, 2, 3)
OUTCOMES = ("right", "refused", "flagged", "caught", "wrong")


def states(model) -> list:
    """Per part the recognised states and the kind of every planned motion."""
    return [
        (
            t.storage.state,
            tuple(f.state for f in t.frames),
            tuple((s.source, s.target, type(s.motion).__name__) for s in t.steps),
        )
        for t in model.tasks
    ]


def noisy(
    data: dict, level: tuple[float, float], rng: np.random.Generator, declared: bool = True
) -> dict:
    out = copy.deepcopy(data)
    p, a = level
    if declared:
        out["observation_noise"] = {"position": p + BASELINE[0], "angle": a + BASELINE[1]}
    poses = [part["storage"] for part in out["parts"]]
    poses += [f for o in out["observations"] for f in o["frames"]]
    for pose in poses:
        pose["x"] = float(pose["x"]) + float(rng.uniform(-p, p))
        pose["y"] = float(pose["y"]) + float(rng.uniform(-p, p))
        pose["theta"] = float(pose["theta"]) + float(rng.uniform(-a, a))
    return out


def outcome(data: dict, reference: list) -> str:
    try:
        model = plan_scene(scene_from_data(data))
    except PlanningError:
        return "refused"
    if any(f.near for t in model.tasks for f in (t.storage, *t.frames)) or any(
        t.near_motions for t in model.tasks
    ):
        return "flagged"
    try:
        check_plan(model)
    except VerificationError:
        return "caught"
    return "right" if states(model) == reference else "wrong"


def regimes() -> list[tuple[str, tuple[float, float], bool]]:
    """``(regime label, added error, declared)`` of every level."""
    out = [("declared", level, True) for level in LEVELS]
    for k in MULTIPLES:
        added = tuple(max(0.0, k * n - b) for n, b in zip(DEFAULT_NOISE, BASELINE, strict=True))
        out.append((f"undeclared {k}x", (round(added[0], 6), round(added[1], 6)), False))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--copies", type=int, default=20, help="noisy copies per level")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rst", action="store_true", help="print an rst table")
    parser.add_argument("--scenes", nargs="*", default=list(SCENES))
    parser.add_argument("--quick", action="store_true", help="one copy of the first scene")
    args = parser.parse_args()
    if args.quick:
        args.copies, args.scenes = 1, args.scenes[:1]
    rng = np.random.default_rng(args.seed)
    rows = []
    start = time.perf_counter()
    for name in args.scenes:
        data = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text())
        reference = states(plan_scene(scene_from_data(data)))
        for regime, level, declared in regimes():
            counts = dict.fromkeys(OUTCOMES, 0)
            for _ in range(args.copies):
                counts[outcome(noisy(data, level, rng, declared), reference)] += 1
            rows.append(
                {"scene": name, "regime": regime, "position": level[0], "angle": level[1]} | counts
            )
            print(json.dumps(rows[-1]), file=sys.stderr, flush=True)  # progress
    seconds = time.perf_counter() - start
    if args.rst:
        print(".. list-table::\n   :header-rows: 1\n")
        head = ["scene", "regime", "added position (inch)", "added angle (°)", *OUTCOMES]
        print("   * - " + "\n     - ".join(head))
        for r in rows:
            cells = [r["scene"], r["regime"], r["position"], r["angle"]]
            cells += [r[k] for k in OUTCOMES]
            print("   * - " + "\n     - ".join(str(c) for c in cells))
    else:
        print(json.dumps({"copies": args.copies, "seed": args.seed, "seconds": round(seconds, 1),
                          "rows": rows}, indent=1))  # fmt: skip


if __name__ == "__main__":
    main()
