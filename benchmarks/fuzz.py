"""Long fuzzing run of every entry point: prints the inputs tried and every failure found.

The same strategies and properties as the suite's ``tests/test_fuzz.py`` (defined in
``tests/support/fuzzing.py`` and ``tests/support/fuzz_surfaces.py``), run with many
more examples per target and without stopping at the first failure: each target
answers or raises one ApoSymError; the command line exits 0 with an empty stderr
or 2 with one error line, leaves its input unchanged and leaves no partial
output; a case using more than ``SLOW_SECONDS`` of CPU time (``HEAVY_SECONDS`` for
the commands doing real work), of its process and the child processes it waited
for, counts as a failure too, with its CPU and wall-clock times.  Wall-clock time
is only a hang guard (``HANG_SECONDS``, ``HEAVY_HANG_SECONDS``): a loaded machine
makes a case late, not slow.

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

``--budget SECONDS`` bounds the run: a target still running after its budget stops
before its next case and is reported as cut, with the number of inputs it ran (of
how many examples, or of how many cases in its corpus); a budgeted corpus is run in
``STRIDE`` evenly spread passes, in an order drawn from ``--seed``, so a cut one
has been sampled over all its files and commands, and runs of other seeds sample
other cases.  The whole run then takes about the number of targets times the
budget (``--long``: 29 targets; the exhaustive damaged-files corpus alone holds
about 140,000 command lines, hours of work).

Usage: ``python benchmarks/fuzz.py [--examples N] [--seed S] [--target NAME ...]
[--budget SECONDS] [--timeout SECONDS] [--long | --quick] [--corpus DIR ...]``.
Prints one JSON object: per target the inputs tried, the wall-clock and CPU
seconds, whether it was cut, and the outcomes (``ok``, ``error`` = a clean
ApoSymError, ``FAILED``), then the failures with their inputs; a line per target on
stderr as it ends.  Exit status 1 if anything failed.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import signal
import subprocess
import sys
import tempfile
import time
import warnings
from collections.abc import Iterator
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


#: Order of a budgeted corpus: every STRIDE-th case first, then the next offset, so a
#: corpus cut by its budget has been sampled evenly over all its seeds and commands.
STRIDE = 16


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


def corpus(name: str, full: bool) -> Iterator:
    """The cases of one corpus, from scratch (an outside one: ``corpus: DIR``)."""
    if name in CORPORA:
        return iter(CORPORA[name](full))
    return broken_files.corpus_cases(Path(name.removeprefix("corpus: ")))


def strided(name: str, full: bool, seed_value: int) -> Iterator:
    """Every case of a corpus, in :data:`STRIDE` evenly spread passes (their order
    drawn from the seed, so runs cut by their budget sample different cases)."""
    for offset in random.Random(seed_value).sample(range(STRIDE), STRIDE):
        for k, case in enumerate(corpus(name, full)):
            if k % STRIDE == offset:
                yield case


def child_corpus(name: str, full: bool, budgeted: bool, seed_value: int) -> None:
    """Run every case of one corpus in this process (evenly spread if *budgeted*)."""
    check = {
        "corpus: outputs": fuzzing.check_output_case,
        "corpus: full disks": fuzzing.check_full_disk_case,
    }.get(name, fuzzing.check_file_case)
    for case in strided(name, full, seed_value) if budgeted else corpus(name, full):
        check(case)


def child(args: argparse.Namespace) -> None:
    """Run one target until done or out of budget; print its tally as JSON."""
    t = fuzzing.TALLY
    t.collect = True
    t.journal = args.journal
    cut = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fuzzing.warm_up()
        if args.budget is not None:
            t.deadline = time.monotonic() + args.budget
        try:
            if args.child.startswith("corpus: "):
                child_corpus(args.child, args.long, args.budget is not None, args.seed)
            else:
                child_target(args.child, args.examples, args.seed)
        except fuzzing.BudgetSpent:
            cut = f"budget of {args.budget:g} s spent after {sum(t.tried.values())} inputs"
            if args.child.startswith("corpus: "):
                cut += f" of the corpus's {sum(1 for _ in corpus(args.child, args.long))}"
            else:
                cut += f" of {args.examples} examples"
    tally = {"tried": t.tried, "outcomes": t.outcomes, "failures": t.failures, "cut": cut}
    print(json.dumps(tally))


def run_child(name: str, args: argparse.Namespace) -> tuple[dict, list[dict], int]:
    """The report entry, the failures and the number of inputs of one target's child."""
    with tempfile.NamedTemporaryFile(suffix=".txt", delete=False) as handle:
        journal = Path(handle.name)
    cmd = [sys.executable, __file__, "--child", name, "--examples", str(args.examples)]
    cmd += ["--seed", str(args.seed), "--journal", str(journal)]
    cmd += ["--long"] if args.long else []
    cmd += ["--budget", str(args.budget)] if args.budget is not None else []
    start, cpu = time.perf_counter(), _children_cpu()
    try:
        done = subprocess.run(
            cmd, capture_output=True, text=True, timeout=_timeout(args), check=False
        )
        output, died = done.stdout, done.returncode != 0
        why = death(done.returncode, done.stderr)
    except subprocess.TimeoutExpired:
        output, died = "", True
        why = f"hang: the process did not finish in {_timeout(args):g} s"
    entry: dict = {
        "seconds": round(time.perf_counter() - start, 1),
        "cpu_seconds": round(_children_cpu() - cpu, 1),
    }
    failures: list[dict] = []
    tried = 0
    if died or not output.strip():
        last = journal.read_text(encoding="utf-8") if journal.exists() else ""
        _, _, case = last.partition("\n")
        failures.append({"target": name, "problem": why, "input": case.strip()})
        entry["tried"] = "unknown (process did not finish)"
    else:
        tally = json.loads(output.strip().splitlines()[-1])
        tried = entry["tried"] = sum(tally["tried"].values())
        if tally["cut"]:
            entry["cut"] = tally["cut"]
        for sub, outcomes in tally["outcomes"].items():
            entry[sub] = outcomes
        failures += [{"target": t, "problem": p, "input": i} for t, p, i in tally["failures"]]
    journal.unlink(missing_ok=True)
    return entry, failures, tried


def death(status: int, stderr: str) -> str:
    """What ended a child that printed no tally: its signal or status, and the last line
    of its stderr (the exception that escaped, or the C library's message)."""
    lines = [line for line in stderr.splitlines() if line.strip()]
    last = lines[-1][:300] if lines else "nothing on stderr"
    if status < 0:
        return f"the process was killed by {signal.Signals(-status).name}: {last}"
    return f"the process ended with status {status}: {last}"


def _children_cpu() -> float:
    """CPU seconds of the child processes waited for so far."""
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def _timeout(args: argparse.Namespace) -> float:
    """The hang guard of one child: ``--timeout``, or its budget plus a margin for the
    case running when the budget is spent (at most a heavy case's hang guard)."""
    if args.timeout is not None:
        return args.timeout
    if args.budget is not None:
        return args.budget + fuzzing.HEAVY_HANG_SECONDS + 120
    return 7200.0


def parent(args: argparse.Namespace) -> int:
    report: dict = {
        "examples_per_target": args.examples,
        "seed": args.seed,
        "budget_per_target_s": args.budget,
        "targets": {},
    }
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
        cut = f", cut: {entry['cut']}" if "cut" in entry else ""
        print(
            f"{name}: {entry['tried']} inputs, {entry['seconds']} s "
            f"({entry['cpu_seconds']} s CPU){cut}",
            file=sys.stderr,
            flush=True,
        )
    report["inputs_tried"] = total
    report["cut_targets"] = sorted(n for n, e in report["targets"].items() if "cut" in e)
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
    parser.add_argument(
        "--budget",
        type=float,
        help="seconds per target: a target still running then stops before its next case "
        "and is reported as cut (how many inputs it ran); a corpus is then run in evenly "
        "spread passes",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        help="hang guard per target, seconds (default: the budget plus a heavy case's hang "
        "guard, or 7200)",
    )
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
