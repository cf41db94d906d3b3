"""``apo-sym plan`` for a spatial scene file (``space: 3d``): the 3-D planner.

The stages of the planar command (load, recognition, program, check, output) with
:func:`apo_sym.apo3d.plan_spatial_scene`'s pieces: the text report in the scene's
units, ``--json`` following :data:`apo_sym.apo3d.spatial_report.SPATIAL_PLAN_SCHEMA`
(``space: 3d``; on a failure the error object and what was done before, exit 2),
``--strict``, ``--no-check``, ``-o FILE`` with ``--dialect`` one of the six-axis
dialects (``apo6``, ``json``), ``--plot DIR`` each part's storyboard with its planned
path and a picture of its assembly motions
(:func:`apo_sym.viz.spatial_plan.write_spatial_plan_figures`), drawn once the check has
passed.  Every file is staged and renamed into place only when every stage has passed:
a refused plan writes nothing.  ``--physics`` is not available for spatial scenes yet
and is refused before any work.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from apo_sym._io import AtomicOutputs

__all__ = ["is_spatial_file", "run_spatial"]


def is_spatial_file(path: Path) -> bool:
    """True when *path* reads as scene data that says ``space: 3d`` (a file that cannot
    be read or parsed is left to the planar loader, which reports why)."""
    from apo_sym._io import read_text_limited
    from apo_sym.apo.scene_reading import SCENE_SIZE_LIMIT, read_scene_data
    from apo_sym.apo3d import is_spatial_scene
    from apo_sym.errors import ApoSymError

    try:
        text = read_text_limited(path, SCENE_SIZE_LIMIT, "scene file")
        fmt = "json" if path.suffix.lower() == ".json" else "yaml"
        return is_spatial_scene(read_scene_data(text, fmt, source=str(path)))
    except (ApoSymError, OSError):
        return False


def _dialect(args: argparse.Namespace) -> str:
    from apo_sym.errors import InvalidInputError
    from apo_sym.robot.sixaxis import SIX_AXIS_DIALECTS

    dialect = args.dialect or "apo6"
    if dialect not in SIX_AXIS_DIALECTS:
        known = ", ".join(SIX_AXIS_DIALECTS)
        raise InvalidInputError(
            f"unknown six-axis dialect {dialect!r} for a spatial scene (known: {known})"
        )
    return dialect


def run_spatial(args: argparse.Namespace) -> int:
    """Plan the spatial scene ``args.file`` (module text)."""
    from apo_sym.errors import ApoSymError, InvalidInputError

    if args.physics:
        raise InvalidInputError("--physics is not available for spatial scenes yet")
    dialect = _dialect(args)
    done: dict[str, Any] = {}
    stage = "output"
    with AtomicOutputs() as outputs:
        try:
            program_file = None if args.output is None else outputs.path(args.output)
            plot_dir = None if args.plot is None else outputs.directory(args.plot)
            from apo_sym.apo3d import check_spatial_plan, load_spatial_scene_file
            from apo_sym.apo3d.spatial_planning import SpatialPlan, plan_spatial_scene

            stage = "load"
            done["scene"] = load_spatial_scene_file(args.file)
            stage = "recognition"
            plan = plan_spatial_scene(done["scene"], strict=args.strict, check=False)
            done["plan"] = plan
            stage = "check"
            if not args.no_check:
                report = check_spatial_plan(plan.model, plan.program)
                done["plan"] = SpatialPlan(plan.model, plan.program, report)
            if plot_dir is not None:
                stage = "plot"
                from apo_sym.viz.spatial_plan import write_spatial_plan_figures

                write_spatial_plan_figures(plan.model, plot_dir)
            stage = "output"
            if program_file is not None:
                from apo_sym.robot.sixaxis import emit6

                with outputs.writing(args.output):
                    program_file.write_text(emit6(plan.program, dialect) + "\n", encoding="utf-8")
            outputs.commit()
        except (ApoSymError, OSError) as exc:
            _report(args, done, dialect, stage, exc)
            raise
    _report(args, done, dialect, None, None)
    return 0


def _report(args, done: dict[str, Any], dialect: str, stage: str | None, exc) -> None:
    from apo_sym.apo3d.spatial_report import _check_line, spatial_plan_lines, spatial_plan_report

    plan = done.get("plan")
    if args.json:
        from apo_sym.apo.report import error_object

        data = spatial_plan_report(
            done.get("scene"),
            plan=plan,
            dialect=dialect,
            checked=not args.no_check and stage not in ("check", "output"),
            error=None if exc is None else error_object(stage, exc),
            file=str(args.file),
        )
        print(json.dumps(data, indent=2))
        return
    if plan is not None:
        print("\n".join(spatial_plan_lines(plan, str(args.file), dialect)))
    if exc is not None:
        return
    if args.no_check:
        print("Execution check: skipped (--no-check)")
    else:
        print(_check_line(plan))
