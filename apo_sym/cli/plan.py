"""``apo-sym plan FILE``: task model and robot program of an observed assembly.

Stages: load the scene file, recognise and instantiate the task model, build the
program, check it in the simulator (``--no-check`` skips that).  ``--json``
prints the self-describing report of :mod:`apo_sym.apo.report` (its JSON Schema
with ``--schema``); on a failure it still prints it, with an ``error`` object
saying at which stage and where planning stopped and everything done before,
and exits 2.  ``-o FILE`` writes the program (atomically; only when it passed
the check or the check was skipped), ``--plot DIR`` the pictures of
:mod:`apo_sym.viz.plan`.  ``--example`` prints a starter scene.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import re
import sys
from typing import Any

from apo_sym._io import atomic_write
from apo_sym.cli._common import command, flag

HELP = "recognise an observed assembly, print its task model and robot program"
DESCRIPTION = (
    "Read a scene file (YAML or JSON), recognise each part's contact states and "
    "transitions, instantiate them, emit the robot program and run it in the simulator."
)


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "plan", run, HELP, description=DESCRIPTION)
    p.add_argument("file", nargs="?", help="scene file (.yaml/.yml or .json)")
    flag(p, "--json", "print the plan as self-describing JSON (see --schema)")
    from apo_sym.robot.program import EMITTERS

    p.add_argument(
        "--dialect",
        default="robotworld",
        metavar="NAME",
        help=f"robot dialect of the program: {', '.join(EMITTERS)} (default robotworld)",
    )
    p.add_argument(
        "-o", "--output", metavar="FILE", help="write the program (in --dialect) to FILE"
    )
    flag(p, "--no-check", "do not run the program in the simulator")
    flag(
        p,
        "--strict",
        "refuse a key frame that another reading nearly fits (within 3 times the "
        "declared observation noise) instead of planning it with a warning",
    )
    p.add_argument(
        "--plot",
        metavar="DIR",
        help="draw key frames, motions and a storyboard into DIR (PNG, SVG)",
    )
    flag(p, "--schema", "print the JSON Schema of --json and exit")
    flag(p, "--example", "print a starter scene file and exit")


def _motion_text(step) -> str:
    from apo_sym.apo.taskmodel import GlobalMove
    from apo_sym.geometry.simulate import Rotation

    m = step.motion
    if isinstance(m, GlobalMove):
        return f"{len(m.waypoints)} waypoints at the safe height"
    if isinstance(m, Rotation):
        cx, cy = (float(v) for v in m.centre)
        return (
            f"{m.sense.name} {abs(math.degrees(m.angle)):.2f} deg about ({cx:.3f}, "
            f"{cy:.3f}) [{step.centre_source}]"
        )
    return f"direction ({m.direction[0]:.3f}, {m.direction[1]:.3f}), {m.distance:.3f} inch"


def _contacts(n: int) -> str:
    return f"{n} contact{'' if n == 1 else 's'}"


def _near_lines(task) -> list[str]:
    """The warnings of a part's key frames that another reading nearly fits."""
    named = [("storage", task.storage)] + [(f"frame {j}", f) for j, f in enumerate(task.frames)]
    return [
        f"  warning: {name} read as {frame.state.value} ({_contacts(len(frame.contacts))}), "
        f"but {near.describe()}"
        for name, frame in named
        for near in frame.near
    ]


def _print_model(model, file: str) -> None:
    print(f"Task model of {file}")
    for task in model.tasks:
        states = " -> ".join(f.state.value for f in task.frames)
        print(
            f"{task.part.name}: stored in {task.storage.state.value}, observed {states}; "
            f"grasp ({float(task.grasp.x):g}, {float(task.grasp.y):g})"
        )
        for line in _near_lines(task):
            print(line)
        for s in task.steps:
            print(
                f"  {s.stage:<12}{s.source.value:>3} -> {s.target.value:<3} {s.label:<5} "
                f"{s.macro:<20} {_motion_text(s)}"
            )


def _partial_model(spec, exc: Exception):
    """The task model of the parts before the observation that failed, if any."""
    from apo_sym.apo.plan import plan_scene
    from apo_sym.errors import ApoSymError

    match = re.search(r"(?:^|: )observations\[(\d+)\]", str(exc))
    if spec is None or match is None or int(match.group(1)) == 0:
        return None
    try:
        return plan_scene(
            dataclasses.replace(spec, observations=spec.observations[: int(match.group(1))])
        )
    except ApoSymError:  # the partial result is a courtesy; the error itself is reported
        return None


def run(args: argparse.Namespace) -> int:
    from apo_sym.errors import ApoSymError, InvalidInputError
    from apo_sym.robot.program import EMITTERS

    if args.schema:
        from apo_sym.apo.report import PLAN_SCHEMA

        print(json.dumps(PLAN_SCHEMA, indent=2))
        return 0
    if args.example:
        from apo_sym.apo.scenefile import EXAMPLE_STARTER_SCENE

        sys.stdout.write(EXAMPLE_STARTER_SCENE)
        return 0
    if args.file is None:
        raise InvalidInputError("a scene FILE is needed (or --schema, or --example)")
    if args.dialect not in EMITTERS:
        raise InvalidInputError(
            f"unknown robot dialect {args.dialect!r} (known: {', '.join(EMITTERS)})"
        )
    done: dict[str, Any] = {}
    stage = "load"
    try:
        from apo_sym.apo.execution import check_plan
        from apo_sym.apo.plan import plan_scene
        from apo_sym.apo.program import build_program
        from apo_sym.apo.scenefile import load_scene_file

        done["scene"] = load_scene_file(args.file)
        stage = "recognition"
        try:
            done["model"] = plan_scene(done["scene"], strict=args.strict)
        except ApoSymError as exc:
            partial = _partial_model(done["scene"], exc)
            if partial is not None:
                done["model"] = partial
            raise
        stage = "program"
        done["program"] = build_program(done["model"])
        if args.plot:
            stage = "plot"
            _plot(args, done)
        stage = "check"
        if not args.no_check:
            done["execution"] = check_plan(done["model"], done["program"])
        if args.output:
            stage = "output"
            from apo_sym.robot.program import emit

            atomic_write(args.output, emit(done["program"], args.dialect) + "\n")
    except (ApoSymError, OSError) as exc:
        _report(args, done, stage, exc)
        raise
    _report(args, done, None, None)
    return 0


def _plot(args: argparse.Namespace, done: dict[str, Any]) -> None:
    from apo_sym.viz.plan import write_plan_figures

    write_plan_figures(done["model"], args.plot, program=done.get("program"))


def _report(args: argparse.Namespace, done: dict[str, Any], stage: str | None, exc) -> None:
    """Print what was done: the JSON report, or the text blocks up to the failure."""
    from apo_sym.robot.program import emit

    if args.json:
        from apo_sym.apo.report import error_object, plan_report

        error = None if exc is None else error_object(stage, exc)
        data = plan_report(
            done.get("scene"),
            model=done.get("model"),
            program=done.get("program"),
            execution=done.get("execution"),
            dialect=args.dialect,
            checked=not args.no_check and stage not in ("check", "output"),
            error=error,
            file=args.file,
        )
        print(json.dumps(data, indent=2))
        return
    if "model" in done:
        _print_model(done["model"], args.file)
    if "program" in done:
        print()
        print(f"Program ({args.dialect})")
        print(emit(done["program"], args.dialect))
        print()
    if exc is not None:
        return
    if args.no_check:
        print("Execution check: skipped (--no-check)")
        return
    report = done["execution"]
    finals = ", ".join(f"{k} {v.value}" for k, v in report.final_states.items())
    print(
        f"Execution check: {report.motions} part motions simulated; worst penetration "
        f"{report.worst_penetration:.4f} inch (allowed {report.allowed_penetration:g}); "
        f"final poses and states match ({finals})"
    )
