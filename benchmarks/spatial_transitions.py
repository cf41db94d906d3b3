"""Regenerate the spatial transition certificate and time derivation against execution.

Usage: ``python benchmarks/spatial_transitions.py [--quick]``.

The full run derives the graph from ``proofs/spatial/spatial_states.json`` (rules
M1–M4), executes every outcome on its polyhedral scene (M5), writes the certificate
and page into a temporary directory and compares them byte for byte with the
committed ``proofs/spatial`` files.  It prints the time of the derivation and of the
execution, and their ratio.  ``--quick`` does the same for a few witness states and
compares their outcomes with the committed certificate's edges instead.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COMMITTED = ROOT / "proofs" / "spatial"
QUICK_STATES = ("A", "C", "B", "A1")


def _witnesses(names=None):
    from apo_sym.spatial.proofs import _scene_from_json, load_spatial_states

    states = load_spatial_states(COMMITTED / "spatial_states.json")["states"]
    return [
        (e["name"], _scene_from_json(e["scene"])) for e in states if not names or e["name"] in names
    ]


def quick() -> int:
    """Derive and execute the outcomes of :data:`QUICK_STATES`; compare with the certificate."""
    from apo_sym.transitions.spatial_derivation import spatial_outcomes
    from apo_sym.transitions.spatial_execution import execute_outcome

    cert = json.loads((COMMITTED / "spatial_transitions.json").read_text(encoding="utf-8"))
    t0 = time.perf_counter()
    outcomes = [
        o for name, scene in _witnesses(QUICK_STATES) for o in spatial_outcomes(name, scene)
    ]
    t1 = time.perf_counter()
    runs = [execute_outcome(o) for o in outcomes]
    t2 = time.perf_counter()
    ok = all(
        not r.blocked and not r.note and r.state_after is o.target
        for o, r in zip(outcomes, runs, strict=True)
    )
    derived = {(o.target.name, o.source.name, o.motion.motion) for o in outcomes}
    edges = {
        (t["source"], t["target"], t["motion"])
        for t in cert["transitions"]
        if t["witness_scene"] in QUICK_STATES  # shown on the witness (not an extra scene)
    }
    same = edges <= derived
    print(f"{len(outcomes)} outcomes of {', '.join(QUICK_STATES)}: derive {t1 - t0:.2f} s, "
          f"execute {t2 - t1:.2f} s (ratio {(t2 - t1) / max(t1 - t0, 1e-9):.1f}); "
          f"all executed: {ok}; certificate edges among them: {same}")  # fmt: skip
    return 0 if ok and same else 1


def full() -> int:
    from apo_sym.transitions.spatial_certificate import run_spatial_transitions

    with tempfile.TemporaryDirectory() as d:
        shutil.copy(COMMITTED / "spatial_states.json", Path(d) / "spatial_states.json")
        t0 = time.perf_counter()
        summary = run_spatial_transitions(d)
        t1 = time.perf_counter()
        same = [
            (Path(d) / f).read_bytes() == (COMMITTED / f).read_bytes()
            for f in ("spatial_transitions.json", "TRANSITIONS.md")
        ]
    print(f"{summary[0]}; {t1 - t0:.1f} s; byte-identical to proofs/spatial: {all(same)}")
    return 0 if all(same) else 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a few states only")
    args = parser.parse_args(argv)
    return quick() if args.quick else full()


if __name__ == "__main__":
    sys.exit(main())
