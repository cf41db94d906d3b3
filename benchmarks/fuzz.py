"""Long fuzzing run of every entry point: prints the inputs tried and every failure found.

The same strategies and properties as the suite's ``tests/test_fuzz.py`` (defined in
``tests/fuzzing.py``), run with many more examples per target and without
stopping at the first failure: each target answers or raises one ApoSymError; the
command line exits 0 with an empty stderr or 2 with one error line; a case slower
than ``SLOW_SECONDS`` counts as a failure too.

Each target runs in a child process with a time limit; a child that hangs inside C
code (where no alarm can interrupt it) or dies is reported with the case it was
running, read from a journal file the child rewrites before every case.

Usage: ``python benchmarks/fuzz.py [--examples N] [--seed S] [--target NAME ...]
[--timeout SECONDS]``.  Prints one JSON object: per target the inputs tried and
their outcomes (``ok``, ``error`` = a clean ApoSymError, ``FAILED``), then the
failures with their inputs.  Exit status 1 if anything failed.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests import fuzzing  # noqa: E402


def child(name: str, examples: int, seed_value: int, journal: Path) -> None:
    """Run one target in this process; print its tally as JSON."""
    from hypothesis import HealthCheck, given, seed, settings

    fuzzing.TALLY.collect = True
    fuzzing.TALLY.journal = journal
    strategy, check = fuzzing.TARGETS[name]
    run = seed(seed_value)(
        settings(
            max_examples=examples,
            deadline=None,
            database=None,
            suppress_health_check=list(HealthCheck),
        )(given(strategy)(check))
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        run()
    t = fuzzing.TALLY
    print(json.dumps({"tried": t.tried, "outcomes": t.outcomes, "failures": t.failures}))


def parent(args: argparse.Namespace) -> int:
    report: dict = {"examples_per_target": args.examples, "seed": args.seed, "targets": {}}
    failures = []
    total = 0
    for name in args.target or sorted(fuzzing.TARGETS):
        with tempfile.NamedTemporaryFile(suffix=".txt", delete=False) as handle:
            journal = Path(handle.name)
        cmd = [sys.executable, __file__, "--child", name, "--examples", str(args.examples)]
        cmd += ["--seed", str(args.seed), "--journal", str(journal)]
        start = time.perf_counter()
        try:
            done = subprocess.run(
                cmd, capture_output=True, text=True, timeout=args.timeout, check=False
            )
            output, died = done.stdout, done.returncode != 0
        except subprocess.TimeoutExpired:
            output, died = "", True
        took = round(time.perf_counter() - start, 1)
        entry: dict = {"seconds": took}
        if died or not output.strip():
            last = journal.read_text(encoding="utf-8") if journal.exists() else ""
            _, _, case = last.partition("\n")
            failures.append(
                {"target": name, "problem": "hang or crash of the process", "input": case.strip()}
            )
            entry["tried"] = "unknown (process did not finish)"
        else:
            tally = json.loads(output.strip().splitlines()[-1])
            entry["tried"] = sum(tally["tried"].values())
            for sub, outcomes in tally["outcomes"].items():
                entry[sub] = outcomes
            total += entry["tried"]
            failures += [{"target": t, "problem": p, "input": i} for t, p, i in tally["failures"]]
        journal.unlink(missing_ok=True)
        report["targets"][name] = entry
        print(f"{name}: {entry['tried']} inputs, {took} s", file=sys.stderr, flush=True)
    report["inputs_tried"] = total
    report["failures"] = len(failures)
    report["failure_list"] = failures[:200]
    print(json.dumps(report, indent=1))
    return 1 if failures else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--examples", type=int, default=2000, help="examples per target")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--target", action="append", choices=sorted(fuzzing.TARGETS))
    parser.add_argument("--timeout", type=float, default=1800, help="seconds per target")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--journal", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        os.environ.setdefault("PYTHONHASHSEED", "0")
        child(args.child, args.examples, args.seed, args.journal)
        return 0
    return parent(args)


if __name__ == "__main__":
    sys.exit(main())
