"""``apo-sym validate FILE``: check a scene file and say what was understood.

Parses the file, checks it against the schema and for consistency, then checks
its geometry (:func:`apo_sym.apo.scenefile.scene_problems`: simple polygons,
parts on their tables, grasps on their parts, nothing overlapping at storage).
A valid file gets a summary -- units, tables and fixtures, the friction
coefficients, each part with its shape, grasps and storage pose, each
observation's key frames (with the rule that placed a snapped pose) -- and exit
status 0.  Otherwise every problem is
printed, one line each on stderr, and the exit status is 2.

A file that says ``space: 3d`` is a spatial scene (:doc:`/scenefile3d`), checked by
:func:`apo_sym.apo3d.check_spatial_scene_data` (mesh paths relative to the file) and
summarised with its solids and exact poses.  ``--plot DIR`` then recognises every key
frame (:func:`apo_sym.apo3d.recognise_spatial`), prints each frame's state and number
of contacts, and writes one storyboard per part into DIR
(:func:`apo_sym.viz.spatial_scene.plot_spatial_storyboard`); a frame that cannot be
recognised is one error line and exit status 2, and nothing is written.
"""

from __future__ import annotations

import argparse
import sys
from fractions import Fraction

from apo_sym.cli._common import command, input_path, output_path

HELP = "check a scene file, list every problem or summarise what was understood"
DESCRIPTION = (
    "Parse a scene file (YAML or JSON), check it against the schema, for consistency "
    "and for geometry (simple polygons, parts on their tables, grasps on their parts, "
    "nothing overlapping at storage).  Prints a summary and exits 0, or prints every "
    "problem, one line each, and exits 2."
)


def register(sub: argparse._SubParsersAction) -> None:
    p = command(sub, "validate", run, HELP, description=DESCRIPTION)
    p.add_argument("file", type=input_path, help="scene file (.yaml/.yml or .json)")
    p.add_argument(
        "--plot",
        type=output_path,
        metavar="DIR",
        help="spatial scenes: recognise every key frame and write a storyboard per part",
    )


def _n(v) -> str:
    if isinstance(v, Fraction):
        return str(v.numerator) if v.denominator == 1 else f"{float(v):.6g}"
    return f"≈{v:.6g}"


def _pose(p, k=1) -> str:
    """A pose, its position ``k`` scene units per inch."""
    unit = "°" if p.unit == "deg" else " rad"
    rule = f" [{p.rule}]" if p.rule else ""
    return f"({_n(p.x * k)}, {_n(p.y * k)}, {_n(p.theta)}{unit}){rule}"


def _friction(spec) -> str:
    """The friction line: the scene's coefficients and the bodies with their own."""
    given = "given" if spec.friction is not None else "default"
    line = (
        f"friction ({given}): {_n(spec.body_friction)} between bodies, "
        f"{_n(spec.table_friction)} on the tables"
    )
    bodies = [*spec.parts, *spec.obstacles]
    bodies += [f for t in (spec.parts_table, spec.work_table) for f in t.fixtures]
    own = [f"{b.name} {_n(b.friction)}" for b in bodies if b.friction is not None]
    return line + ("; own: " + ", ".join(own) if own else "")


def summary(spec) -> list[str]:
    """The lines of the summary of a valid scene (lengths in the file's unit)."""
    from apo_sym.apo.scene_schema import LENGTH_UNITS

    length, angle = spec.units
    k = 1 / LENGTH_UNITS[length]  # exact: file units per inch
    robot = spec.robot
    lines = [
        f"{spec.source}: valid scene; written and shown in {length} and {angle} (≈ marks a "
        "value computed in floating point, which fine localisation makes exact when the "
        "scene is planned)",
        f"robot: arm {robot.arm}, safe height {_n(robot.safe_height * k)}, grasp height "
        f"{_n(robot.grasp_height * k)}, gripper radius {_n(robot.gripper_radius * k)}",
    ]
    for t in (spec.parts_table, spec.work_table):
        fixtures = ", ".join(f.name for f in t.fixtures) or "none"
        frames = "; frames " + ", ".join(n for n, _ in t.frames) if t.frames else ""
        lines.append(
            f"{t.name}: origin ({_n(t.origin[0] * k)}, {_n(t.origin[1] * k)}), "
            f"{len(t.outline)}-gon outline; fixtures {fixtures}{frames}"
        )
    if spec.obstacles:
        lines.append("workspace obstacles: " + ", ".join(o.name for o in spec.obstacles))
    lines.append(_friction(spec))
    for p in spec.parts:
        grasps = ", ".join(f"({_n(g.x * k)}, {_n(g.y * k)})" for g in p.grasps)
        lines.append(
            f"part {p.name}: {len(p.polygon)} vertices, grasps {grasps}; stored at "
            f"{_pose(p.storage, k)}"
        )
    for i, obs in enumerate(spec.observations):
        lines.append(f"observation {i}: {obs.part}, {len(obs.frames)} key frames")
        for j, f in enumerate(obs.frames):
            final = " (final)" if j == len(obs.frames) - 1 else ""
            lines.append(f"  frame {j}{final}: {_pose(f, k)}")
    return lines


def spatial_summary(spec) -> list[str]:
    """The lines of the summary of a valid spatial scene (lengths in the file's unit)."""
    from apo_sym.apo.scene_schema import LENGTH_UNITS

    length, angle = spec.units
    k = 1 / LENGTH_UNITS[length]  # exact: file units per inch
    noise = spec.observation_noise
    lines = [
        f"{spec.source}: valid spatial scene (z up, gravity along -z); written in {length} and "
        f"{angle}, shown in {length} and degrees (≈ marks a rotation rounded to an exact one)",
        f"observation noise: position {_n(noise.position * k)} {length}, angle {_n(noise.angle)}°",
        _robot3(spec.robot, k, length),
    ]
    for t in (spec.parts_table, spec.work_table):
        fixtures = ", ".join(f"{f.name} ({_pieces(f)})" for f in t.fixtures) or "none"
        origin = ", ".join(_n(v * k) for v in t.origin)
        lines.append(f"{t.name}: origin ({origin}), table {_pieces(t.solid)}; fixtures {fixtures}")
    for p in spec.parts:
        lines.append(f"part {p.name}: {_pieces(p.solid)}; stored at {_pose3(p.storage, k)}")
    for i, obs in enumerate(spec.observations):
        lines.append(f"observation {i}: {obs.part}, {len(obs.frames)} key frames")
        for j, f in enumerate(obs.frames):
            final = " (final)" if j == len(obs.frames) - 1 else ""
            lines.append(f"  frame {j}{final}: {_pose3(f, k)}")
    return lines


def _robot3(robot, k, length: str) -> str:
    """The spatial robot line: its step, the check's allowance and the safe height."""
    safe = "the planner's" if robot.safe_height is None else f"{_n(robot.safe_height * k)}"
    return (
        f"robot ({length}): resolution {_n(robot.resolution * k)}, max penetration "
        f"{_n(robot.max_penetration * k)}, safe height {safe}"
    )


def _pieces(solid) -> str:
    n = len(solid.pieces)
    faces = sum(len(p.faces) for p in solid.pieces)
    return f"{n} convex piece{'s' * (n != 1)}, {faces} faces"


def _pose3(p, k=1) -> str:
    """A spatial pose, its position ``k`` scene units per inch."""
    xyz = ", ".join(_n(v * k) for v in p.pose.translation)
    mark = "" if p.exact else "≈"
    rpy = ", ".join(f"{mark}{v:.6g}" for v in p.rpy_degrees())
    rule = f" [{p.rule}]" if p.rule else ""
    return f"({xyz}), rpy ({rpy})°{rule}"


def _run_spatial(data, path, plot) -> int:
    from apo_sym.apo3d import check_spatial_scene_data

    spec, problems = check_spatial_scene_data(data, source=str(path), base=path.parent)
    if problems:
        for line in problems:
            print(f"apo-sym validate: error: {line}", file=sys.stderr)
        print(
            f"apo-sym validate: {len(problems)} problem{'s' * (len(problems) != 1)} in {path}",
            file=sys.stderr,
        )
        return 2
    # with --plot, recognition and the files come first: nothing is printed before an error
    lines = spatial_summary(spec) if plot is None else spatial_summary(spec) + _plot(spec, plot)
    print("\n".join(lines))
    return 0


def _plot(spec, directory) -> list[str]:
    """Recognise the scene and write its storyboards (a failure raises, nothing written);
    the lines that say what was recognised and written."""
    from apo_sym.apo3d import recognise_spatial
    from apo_sym.viz.spatial_scene import plot_spatial_storyboard

    frames = recognise_spatial(spec)
    written = plot_spatial_storyboard(spec, frames, directory)
    lines = []
    for f in frames:
        n = len(f.contacts)
        lines.append(f"recognised {f.part} {f.label}: {f.state_name}, {n} contact{'s' * (n != 1)}")
    return lines + [f"wrote {p}" for p in written]


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from apo_sym._io import one_line, read_text_limited
    from apo_sym.apo.scenefile import SCENE_SIZE_LIMIT, check_scene_data, read_scene_data
    from apo_sym.errors import SceneFileError

    path = Path(args.file)
    text = read_text_limited(path, SCENE_SIZE_LIMIT, "scene file")  # as plan reads it
    fmt = "json" if path.suffix.lower() == ".json" else "yaml"
    try:
        data = read_scene_data(text, fmt, source=str(path))
    except SceneFileError as exc:
        print(f"apo-sym validate: error: {one_line(str(exc))}", file=sys.stderr)
        return 2
    from apo_sym.apo3d import is_spatial_scene

    if is_spatial_scene(data):
        return _run_spatial(data, path, args.plot)
    if args.plot is not None:
        print(
            "apo-sym validate: error: --plot draws spatial scenes (space: 3d); the pictures of "
            f"a planar scene come from `apo-sym plan {path} --plot DIR`",
            file=sys.stderr,
        )
        return 2
    spec, problems = check_scene_data(data, source=str(path))
    if problems:
        for line in problems:
            print(f"apo-sym validate: error: {one_line(line)}", file=sys.stderr)
        print(
            one_line(
                f"apo-sym validate: {len(problems)} problem{'s' * (len(problems) != 1)} in {path}"
            ),
            file=sys.stderr,
        )
        return 2
    print("\n".join(summary(spec)))
    return 0
