"""Long fuzzing run of every entry point: prints the inputs tried and every failure found.

The same strategies and properties as the suite's ``tests/test_fuzz.py`` (defined in
``tests/support/fuzzing.py`` and ``tests/support/fuzz_surfaces.py``), run with many
more examples per target and without stopping at the first failure: each target
answers or raises one ApoSymError; the command line exits 0 with an empty stderr
or 2 with one error line, leaves its input unchanged and leaves no partial
output; a case slower than ``SLOW_SECONDS`` counts as a failure too.

``--long`` adds the exhaustive corpora of ``tests/support/broken_files.py`` and
``tests/support/broken_outputs.py``: every truncation and every replaced byte
(``REPLACEMENTS``) of every small valid input file with each command line that
reads it, every format-specific hostile file, and every output option of every
command at every kind of place, with the real work (figures drawn, proofs run),
and onto a really full disk (a small tmpfs in a user namespace).  ``--quick`` runs
a sample of the corpora (for a check of this script).
``--corpus DIR`` runs every file under DIR, a corpus made by someone else (a
parser's test suite, files that crashed other readers), given to every command as
every input format (with ``--target``, besides those targets).

Each target runs in a child process with a time limit; a child that hangs inside C
code (where no alarm can interrupt it) or dies is reported with the case it was
running, read from a journal file the child rewrites before every case.

Usage: ``python benchmarks/fuzz.py [--examples N] [--seed S] [--target NAME ...]
[--timeout SECONDS] [--long | --quick] [--corpus DIR ...]``.  Prints one JSON
object: per target the inputs tried and their outcomes (``ok``, ``error`` = a clean
ApoSymError, ``FAILED``), then the failures with their inputs.  Exit status 1 if
anything failed.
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

from tests.support import broken_files, broken_outputs, fuzz_surfaces, fuzzing  # noqa: E402

#: Corpus targets of ``--long``: name -> the cases (exhaustive, or a sample).
CORPORA = {
    "corpus: damaged files": lambda full: broken_files.damaged_cases(full, step=1 if full else 97),
    "corpus: hostile files": lambda full: broken_files.hostile_cases(),
    "corpus: outputs": lambda full: (
        (command, location)
        for command in broken_outputs.COMMANDS
        if full or not command.heavy
        for location in broken_outputs.locations(command)
    ),
    "corpus: full disks": lambda full: fuzzing.full_disk_cases(heavy=full),
}


def child_target(name: str, examples: int, seed_value: int) -> None:
    """Run one hypothesis target in this process."""
    from hypothesis import HealthCheck, given, seed, settings

    strategy, check = fuzz_surfaces.ALL_TARGETS[name]
    run = seed(seed_value)(
        settings(
            max_examples=examples,
            deadline=None,
            database=None,
            suppress_health_check=list(HealthCheck),
        )(given(strategy)(check))
    )
    run()


def child_corpus(name: str, full: bool) -> None:
    """Run every case of one corpus in this process (an outside one: ``corpus: DIR``)."""
    if name in CORPORA:
        cases = CORPORA[name](full)
    else:
        cases = broken_files.corpus_cases(Path(name.removeprefix("corpus: ")))
    check = {
        "corpus: outputs": fuzzing.check_output_case,
        "corpus: full disks": fuzzing.check_full_disk_case,
    }.get(name, fuzzing.check_file_case)
    for case in cases:
        check(case)


def child(args: argparse.Namespace) -> None:
    """Run one target; print its tally as JSON."""
    fuzzing.TALLY.collect = True
    fuzzing.TALLY.journal = args.journal
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fuzzing.warm_up()
        if args.child.startswith("corpus: "):
            child_corpus(args.child, args.long)
        else:
            child_target(args.child, args.examples, args.seed)
    t = fuzzing.TALLY
    print(json.dumps({"tried": t.tried, "outcomes": t.outcomes, "failures": t.failures}))


def run_child(name: str, args: argparse.Namespace) -> tuple[dict, list[dict], int]:
    """The report entry, the failures and the number of inputs of one target's child."""
    with tempfile.NamedTemporaryFile(suffix=".txt", delete=False) as handle:
        journal = Path(handle.name)
    cmd = [sys.executable, __file__, "--child", name, "--examples", str(args.examples)]
    cmd += ["--seed", str(args.seed), "--journal", str(journal)]
    cmd += ["--long"] if args.long else []
    start = time.perf_counter()
    try:
        done = subprocess.run(
            cmd, capture_output=True, text=True, timeout=args.timeout, check=False
        )
        output, died = done.stdout, done.returncode != 0
    except subprocess.TimeoutExpired:
        output, died = "", True
    entry: dict = {"seconds": round(time.perf_counter() - start, 1)}
    failures: list[dict] = []
    tried = 0
    if died or not output.strip():
        last = journal.read_text(encoding="utf-8") if journal.exists() else ""
        _, _, case = last.partition("\n")
        failures.append(
            {"target": name, "problem": "hang or crash of the process", "input": case.strip()}
        )
        entry["tried"] = "unknown (process did not finish)"
    else:
        tally = json.loads(output.strip().splitlines()[-1])
        tried = entry["tried"] = sum(tally["tried"].values())
        for sub, outcomes in tally["outcomes"].items():
            entry[sub] = outcomes
        failures += [{"target": t, "problem": p, "input": i} for t, p, i in tally["failures"]]
    journal.unlink(missing_ok=True)
    return entry, failures, tried


def parent(args: argparse.Namespace) -> int:
    report: dict = {"examples_per_target": args.examples, "seed": args.seed, "targets": {}}
    everything = [*sorted(fuzz_surfaces.ALL_TARGETS), *(CORPORA if args.long or args.quick else ())]
    names = args.target or ([] if args.corpus else everything)
    names += [f"corpus: {Path(d).resolve()}" for d in args.corpus or ()]
    failures = []
    total = 0
    for name in names:
        entry, found, tried = run_child(name, args)
        report["targets"][name] = entry
        failures += found
        total += tried
        print(f"{name}: {entry['tried']} inputs, {entry['seconds']} s", file=sys.stderr, flush=True)
    report["inputs_tried"] = total
    report["failures"] = len(failures)
    report["failure_list"] = failures[:200]
    print(json.dumps(report, indent=1))
    return 1 if failures else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--examples", type=int, default=2000, help="examples per target")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--target", action="append", choices=[*sorted(fuzz_surfaces.ALL_TARGETS), *CORPORA]
    )
    parser.add_argument("--timeout", type=float, default=7200, help="seconds per target")
    parser.add_argument(
        "--corpus",
        action="append",
        metavar="DIR",
        help="every file under DIR (a corpus made by others) as every input format",
    )
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--long", action="store_true", help="also every corpus case, real work")
    mode.add_argument("--quick", action="store_true", help="also a sample of the corpora")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--journal", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        os.environ.setdefault("PYTHONHASHSEED", "0")
        child(args)
        return 0
    return parent(args)


if __name__ == "__main__":
    sys.exit(main())
