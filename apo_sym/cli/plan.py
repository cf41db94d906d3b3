"""``apo-sym plan FILE [--json]``: task model and robot program of an observed assembly."""

from __future__ import annotations

import argparse
import json
import math


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plan",
        help="recognise an observed assembly, print its task model and robot program",
        description=(
            "Read a scene file (YAML or JSON), recognise each part's contact states and "
            "transitions, instantiate them, emit the robot program and run it in the simulator."
        ),
    )
    p.add_argument("file", help="scene file (.yaml/.yml or .json)")
    p.add_argument("--json", action="store_true", help="print task model and program as JSON")
    p.add_argument("--dialect", default="robotworld", help="robot dialect of the printed program")
    p.set_defaults(func=run)


def _motion_text(step) -> str:
    from apo_sym.apo.plan import GlobalMove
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


def run(args: argparse.Namespace) -> int:
    from apo_sym.apo.execution import check_plan
    from apo_sym.apo.plan import build_program, plan_scene, task_model_to_json
    from apo_sym.apo.scenefile import load_scene_file
    from apo_sym.robot.program import emit, program_to_json

    spec = load_scene_file(args.file)
    model = plan_scene(spec)
    program = build_program(model)
    text = emit(program, args.dialect)
    report = check_plan(model, program)
    if args.json:
        out = {
            "scene": args.file,
            "task_model": task_model_to_json(model),
            "program": program_to_json(program),
            "execution": {
                "motions_checked": report.motions,
                "worst_penetration": report.worst_penetration,
                "final_states": {k: v.value for k, v in report.final_states.items()},
            },
        }
        print(json.dumps(out, indent=2))
        return 0
    print(f"Task model of {args.file}")
    for task in model.tasks:
        states = " -> ".join(f.state.value for f in task.frames)
        print(
            f"{task.part.name}: stored in {task.storage.state.value}, observed {states}; "
            f"grasp ({float(task.grasp.x):g}, {float(task.grasp.y):g})"
        )
        for s in task.steps:
            print(
                f"  {s.stage:<12}{s.source.value:>3} -> {s.target.value:<3} {s.label:<5} "
                f"{s.macro:<20} {_motion_text(s)}"
            )
    print()
    print(f"Program ({args.dialect})")
    print(text)
    print()
    finals = ", ".join(f"{k} {v.value}" for k, v in report.final_states.items())
    print(
        f"Execution check: {report.motions} part motions simulated without penetration "
        f"(worst {report.worst_penetration:.4f} inch); final poses and states match ({finals})"
    )
    return 0
