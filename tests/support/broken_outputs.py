"""Every output option of the command line, and the places it may be pointed at.

An :class:`OutputCommand` is a command line writing a file or a directory of files
(``{loc}`` is the output, ``{npy}`` and ``{scene}`` small valid inputs); a location
(:data:`FILE_LOCATIONS`, :data:`DIRECTORY_LOCATIONS`) is set up under a scratch
directory by :func:`place`, which says whether the command must succeed there.
``tests/support/fuzzing.py`` (``check_output_case``) runs each pair: a success
writes every output complete, with the permissions of any new file; a failure is
one error line and leaves the scratch directory exactly as it was; neither leaves
a temporary file behind.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from .broken_files import STATES, TRANSITIONS
from .paths import ROOT

#: What every pre-existing output holds before a run.
OLD = b"OLD\n"
#: A file beside the outputs that no run may touch.
BYSTANDER = "keep.txt"


@dataclass(frozen=True)
class OutputCommand:
    """A command line that writes a ``file`` or a ``directory`` of files at ``{loc}``."""

    name: str
    argv: tuple[str, ...]
    kind: str
    #: The files a directory output holds after a successful run.
    names: tuple[str, ...] = ()
    #: Work of seconds to minutes (only the long run, or the suite with blank figures).
    heavy: bool = False
    #: Certificates copied into an existing output directory first (``prove --spatial
    #: --quick`` reuses their witnesses instead of searching for minutes).
    reuses: tuple[str, ...] = ()

    @property
    def collision(self) -> str:
        """The output made a directory in the ``collision`` location: the commit must fail."""
        return self.names[len(self.names) // 2]


def _both(*stems: str) -> tuple[str, ...]:
    return tuple(f"{stem}.{suffix}" for stem in stems for suffix in ("png", "svg"))


_TABLES = ("table1.md", "table1.csv", "table1.tex")
_SPATIAL = ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json")

COMMANDS: tuple[OutputCommand, ...] = (
    OutputCommand("classify --out", ("classify", "{npy}", "--out", "{loc}"), "file"),
    OutputCommand("plan -o", ("plan", "--no-check", "{scene}", "-o", "{loc}"), "file"),
    OutputCommand(
        "transitions --out",
        ("transitions", "--samples", "0", "--out", "{loc}"),
        "directory",
        ("transitions.json", "transitions.graphml", "transitions.dot"),
    ),
    OutputCommand(
        "figures --out",
        ("figures", "--out", "{loc}", "--states", str(STATES), "--transitions", str(TRANSITIONS)),
        "directory",
        (*_TABLES, *_both("fig20", "fig21", "fig22", "fig23")),
        heavy=True,
    ),
    OutputCommand(
        "figures --modes --out",
        ("figures", "--modes", "--out", "{loc}"),
        "directory",
        _both("modes_table_cs", "modes_table_friction", "modes_corner_cs", "modes_corner_friction"),
        heavy=True,
    ),
    OutputCommand(
        "figures --spatial --out",
        ("figures", "--spatial", "--out", "{loc}"),
        "directory",
        (*_TABLES, "states.png"),
        heavy=True,
    ),
    OutputCommand(
        "prove --out",
        ("prove", "--quick", "--out", "{loc}"),
        "directory",
        (
            "REPORT.md",
            "TRANSITIONS.md",
            "states.json",
            "theorem_a.json",
            "theorem_b.json",
            "theorem_c.json",
            "transitions.json",
        ),
        heavy=True,
    ),
    OutputCommand(
        "prove --spatial --out",
        ("prove", "--spatial", "--quick", "--out", "{loc}"),
        "directory",
        (*_SPATIAL, "REPORT.md"),
        heavy=True,
        reuses=_SPATIAL,
    ),
    OutputCommand(
        "plan --plot",
        ("plan", "--no-check", "{scene}", "--plot", "{loc}"),
        "directory",
        _both("storyboard", "motions", "block-key-frames", "block-localisation"),
        heavy=True,
    ),
)

#: Places for a file output: name -> whether the run must succeed.
FILE_LOCATIONS = {
    "new": True,
    "in a new nested directory": True,
    "replacing a file": True,
    "replacing a read-only file": True,
    "replacing a dangling symlink": True,
    "a directory": False,
    "below a regular file": False,
    "a name too long": False,
    "a symlink loop": True,  # the link is replaced, as by any rename
    "an empty path": False,
    "the input file": False,
}
#: Places for a directory output: name -> whether the run must succeed.
DIRECTORY_LOCATIONS = {
    "new": True,
    "in a new nested directory": True,
    "replacing every output": True,
    "an output name is a directory": False,
    "a regular file": False,
    "below a regular file": False,
    "a dangling symlink": False,
    "a symlink loop": False,
    "a name too long": False,
    "an empty path": False,
}


def locations(command: OutputCommand) -> dict[str, bool]:
    """The places *command* is tried at (a reusing command only where it can reuse)."""
    places = FILE_LOCATIONS if command.kind == "file" else DIRECTORY_LOCATIONS
    if command.name != "classify --out":
        places = {k: v for k, v in places.items() if k != "the input file"}
    if command.reuses:  # elsewhere it would search its witnesses for minutes
        places = {k: v for k, v in places.items() if k not in ("new", "in a new nested directory")}
    return places


def place(root: Path, command: OutputCommand, location: str, inputs: dict[str, Path]) -> str:
    """Set up *location* under *root* for *command*; returns the output argument."""
    if location == "an empty path":
        return ""
    if location == "the input file":
        return str(inputs["npy"])
    if location == "new":
        return str(root / "out")
    if location == "in a new nested directory":
        return str(root / "a" / "b" / "out")
    if location == "a name too long":
        return str(root / ("x" * 300))
    if location == "a symlink loop":
        os.symlink("loop", root / "loop")
        return str(root / "loop")
    if location in ("replacing a dangling symlink", "a dangling symlink"):
        os.symlink(root / "missing" / "target", root / "dangling")
        return str(root / "dangling")
    if location in ("a regular file", "below a regular file"):
        (root / "file").write_bytes(OLD)
        return str(root / "file" / ("x" if location.startswith("below") else ""))
    if location == "a directory":
        (root / "out").mkdir()
        (root / "out" / BYSTANDER).write_bytes(OLD)
        return str(root / "out")
    if location.startswith("replacing a"):  # a file output over an old file
        (root / "out").write_bytes(OLD)
        if "read-only" in location:
            (root / "out").chmod(0o444)
        return str(root / "out")
    out = root / "out"  # an existing output directory, with an unrelated file
    out.mkdir()
    (out / BYSTANDER).write_bytes(OLD)
    for name in command.names:
        (out / name).write_bytes(OLD)
    for name in command.reuses:
        shutil.copyfile(ROOT / "proofs" / "spatial" / name, out / name)
    if location == "an output name is a directory":
        (out / command.collision).unlink()
        (out / command.collision).mkdir()
    return str(out)
