"""``apo-sym plan FILE``: task model and robot program of an observed assembly.

Stages: load the scene file, recognise and instantiate the task model, build the
program, check it in the simulator (``--no-check`` skips that).  ``--json``
prints the self-describing report of :mod:`apo_sym.apo.report` (its JSON Schema
with ``--schema``); on a failure it still prints it, with an ``error`` object
saying at which stage and where planning stopped and everything done before,
and exits 2.  ``-o FILE`` writes the program, ``--plot DIR`` the pictures of
:mod:`apo_sym.viz.plan`: both are renamed into place together, and only when
every stage has passed (the check included, unless skipped); a failed run
leaves the previous files.  ``--physics`` also runs the program in MuJoCo
(:mod:`apo_sym.physics`) as part of the check.  ``--example`` prints a starter scene.
A spatial scene file (``space: 3d``) is planned by the 3-D planner
(:mod:`apo_sym.cli._plan3d`); ``--schema --spatial`` and ``--example --spatial`` print
its schema and a spatial starter scene.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import re
import sys
from typing import Any

from apo_sym._io import AtomicOutputs
from apo_sym.cli._common import command, flag, input_path, output_path

HELP = "recognise an observed assembly, print its task model and robot program"
DESCRIPTION = (
    "Read a scene file (YAML or JSON), recognise each part's contact states and "
    "transitions, instantiate them, emit the robot program and run it in the simulator."
)


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "plan", run, HELP, description=DESCRIPTION)
    p.add_argument("file", nargs="?", type=input_path, help="scene file (.yaml/.yml or .json)")
    flag(p, "--json", "print the plan as self-describing JSON (see --schema)")
    from apo_sym.robot.program import EMITTERS
    from apo_sym.robot.sixaxis import SIX_AXIS_DIALECTS

    p.add_argument(
        "--dialect",
        default=None,
        metavar="NAME",
        help=f"robot dialect of the program: {', '.join(EMITTERS)} (default robotworld); "
        f"for a spatial scene {', '.join(SIX_AXIS_DIALECTS)} (default apo6)",
    )
    p.add_argument(
        "-o",
        "--output",
        type=output_path,
        metavar="FILE",
        help="write the program (in --dialect) to FILE",
    )
    flag(p, "--no-check", "do not run the program in the simulator")
    flag(p, "--physics", "also run it closed loop in the MuJoCo physics engine (after the check)")
    flag(
        p,
        "--strict",
        "refuse a key frame that another reading nearly fits (within 3 times the "
        "declared observation noise) instead of planning it with a warning",
    )
    p.add_argument(
        "--plot",
        type=output_path,
        metavar="DIR",
        help="draw key frames, motions and a storyboard into DIR (PNG, SVG)",
    )
    flag(p, "--schema", "print the JSON Schema of --json and exit")
    flag(p, "--example", "print a starter scene file and exit")
    flag(p, "--spatial", "with --schema or --example: the spatial (3-D) one")


#: Decimals of a printed length per unit: positions and distances, then penetrations
#: (a thousandth of an inch, a hundredth of a millimetre: finer than the 0.01 inch steps).
_DECIMALS = {"inch": (3, 4), "mm": (2, 3)}


def _in_scene_units(unit: str, inches: float, fine: bool = False) -> str:
    """``inches`` as a number in the scene file's length ``unit`` (no unit name)."""
    from apo_sym.apo.scene_schema import LENGTH_UNITS

    digits = _DECIMALS.get(unit, (4, 5))[fine]
    return f"{inches / float(LENGTH_UNITS[unit]):.{digits}f}"


def _motion_text(step, unit: str = "inch") -> str:
    from apo_sym.apo.taskmodel import GlobalMove
    from apo_sym.geometry.simulate import Rotation

    m = step.motion
    if isinstance(m, GlobalMove):
        return f"{len(m.waypoints)} waypoints at the safe height"
    if isinstance(m, Rotation):
        cx, cy = (_in_scene_units(unit, float(v)) for v in m.centre)
        return (
            f"{m.sense.name} {abs(math.degrees(m.angle)):.2f} deg about ({cx}, {cy}) {unit} "
            f"[{step.centre_source}]"
        )
    distance = _in_scene_units(unit, m.distance)
    return f"direction ({m.direction[0]:.3f}, {m.direction[1]:.3f}), {distance} {unit}"


def _contacts(n: int) -> str:
    return f"{n} contact{'' if n == 1 else 's'}"


def _near_lines(task, unit: str = "inch") -> list[str]:
    """The warnings of a part's key frames that another reading nearly fits, and of its
    motion decisions that a larger observation error could flip."""
    named = [("storage", task.storage)] + [(f"frame {j}", f) for j, f in enumerate(task.frames)]
    return [
        f"  warning: {name} read as {frame.state.value} ({_contacts(len(frame.contacts))}), "
        f"but {near.describe()}"
        for name, frame in named
        for near in frame.near
    ] + [
        f"  warning: {task.part.name} frames {n.frames[0]} -> {n.frames[1]} {n.describe(unit)}"
        for n in task.near_motions
    ]


def _print_model(model, file: str) -> None:
    from apo_sym.apo.scene_schema import LENGTH_UNITS

    unit = model.scene.units[0]
    print(f"Task model of {file}")
    for task in model.tasks:
        states = " -> ".join(f.state.value for f in task.frames)
        gx, gy = (float(v) / float(LENGTH_UNITS[unit]) for v in (task.grasp.x, task.grasp.y))
        print(
            f"{task.part.name}: stored in {task.storage.state.value}, observed {states}; "
            f"grasp ({gx:.6g}, {gy:.6g}) {unit}"
        )
        for line in _near_lines(task, unit):
            print(line)
        for s in task.steps:
            print(
                f"  {s.stage:<12}{s.source.value:>3} -> {s.target.value:<3} {s.label:<5} "
                f"{s.macro:<20} {_motion_text(s, unit)}"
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

    if args.spatial:
        if not (args.schema or args.example):
            raise InvalidInputError(
                "--spatial goes with --schema or --example (a spatial FILE is recognised by "
                "its space: 3d)"
            )
        return _spatial_starter(args)
    if args.schema:
        from apo_sym.apo.report import PLAN_SCHEMA

        if args.physics:
            from apo_sym.physics import PLAN_PHYSICS_SCHEMA as PLAN_SCHEMA
        print(json.dumps(PLAN_SCHEMA, indent=2))
        return 0
    if args.example:
        from apo_sym.apo.scenefile import EXAMPLE_STARTER_SCENE

        sys.stdout.write(EXAMPLE_STARTER_SCENE)
        return 0
    if args.file is not None:
        from apo_sym.cli._plan3d import is_spatial_file, run_spatial

        if is_spatial_file(args.file):
            return run_spatial(args)
    args.dialect = args.dialect or "robotworld"
    done: dict[str, Any] = {}
    stage = "load"
    # The outputs are staged first (an unwritable place fails before the work) and
    # renamed into place together at the end, only when every stage has passed.
    with AtomicOutputs() as outputs:
        try:
            if args.file is None:
                raise InvalidInputError("a scene FILE is needed (or --schema, or --example)")
            if args.dialect not in EMITTERS:
                raise InvalidInputError(
                    f"unknown robot dialect {args.dialect!r} (known: {', '.join(EMITTERS)})"
                )
            stage = "output"
            program_file = None if args.output is None else outputs.path(args.output)
            plot_dir = None if args.plot is None else outputs.directory(args.plot)
            from apo_sym.apo.execution import check_plan
            from apo_sym.apo.program import build_program
            from apo_sym.apo.scenefile import load_scene_file

            stage = "load"
            done["scene"] = load_scene_file(args.file)
            stage = "recognition"
            _recognise(done, strict=args.strict)
            stage = "program"
            done["program"] = build_program(done["model"])
            if plot_dir is not None:
                stage = "plot"
                from apo_sym.viz.plan import write_plan_figures

                write_plan_figures(done["model"], plot_dir, program=done["program"])
            stage = "check"
            if not args.no_check:
                done["execution"] = check_plan(done["model"], done["program"])
            if args.physics:
                stage = "physics"
                _physics(done, plot_dir)
            stage = "output"
            if program_file is not None:
                from apo_sym.robot.program import emit

                with outputs.writing(args.output):
                    text = emit(done["program"], args.dialect) + "\n"
                    program_file.write_text(text, encoding="utf-8")
            outputs.commit()
        except (ApoSymError, OSError) as exc:
            _report(args, done, stage, exc)
            raise
    _report(args, done, None, None)
    return 0


def _spatial_starter(args: argparse.Namespace) -> int:
    """``--schema --spatial`` / ``--example --spatial``: the 3-D plan's schema, or the
    commented spatial starter scene (in mm)."""
    if args.schema:
        from apo_sym.apo3d.spatial_report import SPATIAL_PLAN_SCHEMA

        print(json.dumps(SPATIAL_PLAN_SCHEMA, indent=2))
        return 0
    from apo_sym.apo3d import EXAMPLE_SPATIAL_STARTER

    sys.stdout.write(EXAMPLE_SPATIAL_STARTER)
    return 0


def _recognise(done: dict[str, Any], *, strict: bool = False) -> None:
    """``done["model"]``: the task model of ``done["scene"]``, or on a failure that of the
    parts before the one that failed (if any), for the report."""
    from apo_sym.apo.plan import plan_scene
    from apo_sym.errors import ApoSymError

    try:
        done["model"] = plan_scene(done["scene"], strict=strict)
    except ApoSymError as exc:
        partial = _partial_model(done["scene"], exc)
        if partial is not None:
            done["model"] = partial
        raise


def _physics(done: dict[str, Any], plot_dir) -> None:
    """Run the program in MuJoCo (its picture into *plot_dir*, the staged ``--plot``
    directory, if any); a failed run is a failed check."""
    from apo_sym.errors import VerificationError
    from apo_sym.physics import run_physics

    done["physics"] = report = run_physics(done["model"], done["program"])
    if plot_dir is not None:
        from apo_sym.viz.physics import write_physics_figures

        write_physics_figures(report, done["model"], plot_dir)
    if not report.ok:
        raise VerificationError(f"physics: {report.failure}")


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
            file=None if args.file is None else str(args.file),
        )
        if args.physics:
            data["physics"] = done["physics"].as_dict() if "physics" in done else None
        print(json.dumps(data, indent=2))
        return
    if "model" in done:
        _print_model(done["model"], args.file)
    if "program" in done:
        print()
        print(f"Program ({args.dialect})")
        print(emit(done["program"], args.dialect))
        print()
    if exc is not None and "physics" not in done:
        return
    if args.no_check:
        print("Execution check: skipped (--no-check)")
    else:
        report = done["execution"]
        finals = ", ".join(f"{k} {v.value}" for k, v in report.final_states.items())
        unit = done["scene"].units[0]
        worst, allowed = (
            _in_scene_units(unit, v, fine=True)
            for v in (report.worst_penetration, report.allowed_penetration)
        )
        print(
            f"Execution check: {report.motions} part motions simulated; worst penetration "
            f"{worst} {unit} (allowed {allowed.rstrip('0').rstrip('.')}); "
            f"final poses and states match ({finals})"
        )
    if "physics" in done:
        print("\n".join(done["physics"].lines(done["scene"].units[0])))
