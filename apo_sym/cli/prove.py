"""``apo-sym prove --out DIR [--quick] [--workers N]``: regenerate and re-verify the certificates.

The work is an ordered list of :class:`Step` in :data:`STEPS`; each step gets the
shared :class:`ProveContext` and returns a one-line summary.  Another step is
added with one line, e.g. ``Step("transitions", lambda ctx: write(ctx.out_dir))``
inserted before the ``REPORT.md`` step.  Verification re-reads the files from
disk; a failed check raises :class:`~apo_sym.errors.VerificationError` and the
command exits with status 2.  The last step runs the standalone checker
``proofs/check_certificates.py`` (no apo_sym code) on the output in a subprocess.

The steps write into a staging directory inside ``--out``; only when every step,
verification included, has succeeded are the files renamed into ``--out``, all
together.  A failed or interrupted run leaves the previous outputs untouched.  So
does ``--spatial``, whose ``--quick`` run starts from copies of the certificates
in ``--out``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from apo_sym._io import atomic_write
from apo_sym.cli._common import command, flag, output_path, workers


@dataclass
class ProveContext:
    """What the steps share: the output directory, the mode, and computed results."""

    out_dir: Path
    quick: bool
    workers: int = 1
    #: Run the proof objects in z3 (``--quick`` and ``--no-smt`` turn it off).
    smt: bool = True
    results: dict[str, Any] = field(default_factory=dict)

    def progress(self, label: str) -> Callable[[int, int], None]:
        """A ``progress(done, total)`` callback printing to stderr."""

        def report(done: int, total: int) -> None:
            end = "\n" if done == total else ""
            print(f"\r  {label}: {done}/{total}", end=end, file=sys.stderr, flush=True)

        return report


@dataclass(frozen=True)
class Step:
    """One named step of ``apo-sym prove``."""

    title: str
    run: Callable[[ProveContext], str | None]


def _witnesses(ctx: ProveContext) -> Any:
    from apo_sym.proofs.enumeration import pair_witnesses

    if "witnesses" not in ctx.results:
        ctx.results["witnesses"] = pair_witnesses()
    return ctx.results["witnesses"]


def _theorem_a(ctx: ProveContext) -> str:
    from apo_sym.proofs.certificates import theorem_a_certificate, write_json

    cert = theorem_a_certificate()
    write_json(ctx.out_dir / "theorem_a.json", cert)
    return f"{cert['counts']['2']} in R^2, {cert['counts']['3']} in R^3"


def _theorem_b(ctx: ProveContext) -> str:
    from apo_sym.proofs.certificates import theorem_b_certificate, write_json

    cert = theorem_b_certificate(*_witnesses(ctx))
    write_json(ctx.out_dir / "theorem_b.json", cert)
    c = cert["counts"]
    return (
        f"{c['candidates']} candidates, {c['impossible']} impossible, "
        f"{c['realisable']} realisable, "
        f"{c['contact at infinity']} at infinity, {c['contact states']} contact states"
    )


def _theorem_c(ctx: ProveContext) -> str:
    from apo_sym.proofs.certificates import theorem_c_certificate, write_json

    cert = theorem_c_certificate(_witnesses(ctx)[1])
    write_json(ctx.out_dir / "theorem_c.json", cert)
    return " ".join(f"{e['name']}:{e['lower_bound']}" for e in cert["states"])


def _states(ctx: ProveContext) -> str:
    from apo_sym.proofs.certificates import states_certificate, write_json

    cert = states_certificate(_witnesses(ctx)[1])
    write_json(ctx.out_dir / "states.json", cert)
    return f"{len(cert)} states with minimum-contact witnesses"


#: Size of the row sets the full run's census examines (83,682 row sets).
CENSUS_MAX_ROWS = 5


def _census(ctx: ProveContext) -> str:
    from apo_sym.proofs.certificates import corroboration_certificate, write_json
    from apo_sym.proofs.enumeration import census

    path = ctx.out_dir / "corroboration.json"
    if ctx.quick:
        path.unlink(missing_ok=True)  # a stale census must not pass for this run's
        return "skipped (quick mode)"
    result = census(CENSUS_MAX_ROWS, ctx.progress("census"), workers=ctx.workers)
    write_json(path, corroboration_certificate(result))
    return f"{result.configurations} row sets of at most {CENSUS_MAX_ROWS} rows classified"


def _report(ctx: ProveContext) -> str:
    from apo_sym.proofs.certificates import read_json
    from apo_sym.proofs.report import render_report

    d = ctx.out_dir
    census = read_json(d / "corroboration.json") if (d / "corroboration.json").exists() else None
    text = render_report(
        read_json(d / "theorem_a.json"),
        read_json(d / "theorem_b.json"),
        read_json(d / "theorem_c.json"),
        census,
    )
    atomic_write(d / "REPORT.md", text)
    return f"REPORT.md ({len(text.splitlines())} lines)"


def _verify(ctx: ProveContext) -> str:
    from apo_sym.proofs.certificates import verify_certificates

    lines = verify_certificates(
        ctx.out_dir,
        run_proofs=ctx.smt,
        workers=ctx.workers,
        progress=ctx.progress("proof objects"),
    )
    if not ctx.smt:
        lines.append("proof objects not run in z3 (--quick or --no-smt)")
    return "; ".join(lines)


#: The standalone checker, shipped beside the certificates in the source tree.
CHECKER = Path(__file__).resolve().parents[2] / "proofs" / "check_certificates.py"


def _standalone_check(ctx: ProveContext) -> str:
    from apo_sym.errors import VerificationError

    if not CHECKER.is_file():
        raise VerificationError(
            f"the standalone checker {CHECKER} is missing (it ships in the source tree's proofs/)"
        )
    cmd = [sys.executable, str(CHECKER), str(ctx.out_dir), "--workers", str(ctx.workers)]
    if not ctx.smt:
        cmd.append("--no-smt")
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        why = (done.stderr.strip() or done.stdout.strip()).splitlines()
        raise VerificationError(f"the standalone checker failed: {why[-1] if why else '?'}")
    return done.stdout.strip().splitlines()[-1]


def _transitions(ctx: ProveContext) -> str:
    from apo_sym.transitions.formats import write_transitions_json
    from apo_sym.transitions.graph import transition_graph
    from apo_sym.transitions.page import comparison_page

    graph = transition_graph()
    write_transitions_json(ctx.out_dir, graph)  # validates every edge by execution first
    atomic_write(ctx.out_dir / "TRANSITIONS.md", comparison_page(graph))
    return f"{graph.number_of_edges()} edges executed on their witnesses; TRANSITIONS.md"


#: The steps of ``apo-sym prove``, in order.
STEPS: list[Step] = [
    Step("theorem A: cone types", _theorem_a),
    Step("theorem B: cone/plane pairs", _theorem_b),
    Step("theorem C: minimum contacts", _theorem_c),
    Step("states.json", _states),
    Step("corroboration census", _census),
    Step("transitions.json", _transitions),
    Step("report", _report),
    Step("verify", _verify),
    Step("standalone checker", _standalone_check),
]


#: The certificates of ``apo-sym prove --spatial``.
#: The spatial outputs a quick run may reuse (witnesses, and a transition
#: certificate that still verifies), copied into its staging directory first.
SPATIAL_CERTIFICATES = (
    "spatial_lemmas.json",
    "spatial_partition.json",
    "spatial_states.json",
    "spatial_transitions.json",
    "TRANSITIONS.md",
)


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "prove", run, "regenerate and verify the proof certificates and report")
    p.add_argument(
        "--out", required=True, type=output_path, help="directory for certificates and report"
    )
    flag(p, "--quick", "skip the corroboration census and running the proof objects in z3")
    flag(
        p, "--no-smt", "write the proof objects and check their digests, but do not run them in z3"
    )
    p.add_argument(
        "--workers",
        type=workers,
        default=min(2, os.cpu_count() or 1),
        help="processes for the census and the proof objects (default: up to 2)",
    )
    flag(
        p,
        "--spatial",
        "the spatial contact states and transitions instead (with --quick: reuse the "
        "witnesses and the verified transitions in --out)",
    )


def _refuse_unwritable(out_dir: Path, names: tuple[str, ...]) -> None:
    """Refuse before any work when an output's place holds something that is not a
    file (a directory, say): the run would fail only at its end, minutes later."""
    from apo_sym.errors import OutputError

    for name in names:
        path = out_dir / name
        if path.exists() and not path.is_file():
            raise OutputError(f"cannot write {path}: it is not a regular file; nothing was run")


def run(args: argparse.Namespace) -> int:
    from apo_sym._io import staged_directory
    from apo_sym.proofs.certificates import CERTIFICATE_FILES

    out_dir: Path = args.out
    smt = not (args.quick or args.no_smt)
    spatial = getattr(args, "spatial", False)
    _refuse_unwritable(
        out_dir,
        (*SPATIAL_CERTIFICATES, "REPORT.md")
        if spatial
        else (*CERTIFICATE_FILES, "corroboration.json", "REPORT.md"),
    )
    if spatial:
        from apo_sym.spatial.proofs import run_spatial_proofs
        from apo_sym.transitions.spatial_certificate import run_spatial_transitions

        with staged_directory(out_dir) as d:
            if args.quick:  # the certificates the run rewrites, whose witnesses it reuses
                found = [n for n in SPATIAL_CERTIFICATES if (out_dir / n).is_file()]
                for name in found:
                    shutil.copyfile(out_dir / name, d / name)
                if "spatial_states.json" not in found:
                    print(
                        f"note: no spatial_states.json in {out_dir} to reuse: --quick derives "
                        "the witnesses and transitions in full (several minutes)",
                        file=sys.stderr,
                    )
            ctx = ProveContext(d, args.quick, args.workers, smt=smt)
            for line in run_spatial_proofs(d, args.quick, print, ctx.progress("states")):
                print(line)
            for line in run_spatial_transitions(d, print, quick=args.quick):
                print(line)
        print(f"all spatial certificates in {out_dir} verified")
        return 0
    with staged_directory(out_dir, remove=() if not args.quick else ("corroboration.json",)) as d:
        ctx = ProveContext(d, args.quick, args.workers, smt=smt)
        for step in STEPS:
            start = time.perf_counter()
            summary = step.run(ctx)
            took = time.perf_counter() - start
            print(f"{step.title}: {summary or 'done'} ({took:.1f} s)")
    print(f"all certificates in {out_dir} verified")
    return 0
