"""Writing figures: the one path by which :mod:`apo_sym.viz` puts a figure on disk.

Every figure file is rendered with fixed settings (:data:`RC_DETERMINISTIC`, a fixed
SVG hash salt, metadata without dates), so it is byte-identical from run to run, and
written through the atomic writer of ``apo_sym._io.outputs`` (``AtomicOutputs``): to a
temporary file in its directory, checked (a PNG has its closing chunk, an SVG parses
as XML, nothing is empty) and renamed into place only when every file of its group
is complete, so a failed run leaves the previous files untouched (the guarantee of
the *Outputs* section of the reliability page).  A file that cannot be written (a
full disk) is named in the error.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

import matplotlib
from matplotlib.figure import Figure

from apo_sym._io import AtomicOutputs, naming_errors

__all__ = ["PNG_DPI", "RC_DETERMINISTIC", "StagedOutputs", "figure_metadata", "save_figure"]

#: Resolution of the PNGs; the figures are sized for a printed page (7.5 inches wide).
PNG_DPI = 150
#: Fixed output settings that make the files reproducible byte for byte.
RC_DETERMINISTIC = {"svg.hashsalt": "apo-sym", "svg.fonttype": "path", "font.family": "DejaVu Sans"}

_RASTER = frozenset({"png"})


class StagedOutputs(Protocol):
    """A group of files renamed into place together (``apo_sym._io.outputs.AtomicOutputs``)."""

    def path(self, path: str | Path) -> Path:
        """A temporary path to write the final *path* to; checked and renamed later."""
        ...

    def write(self, path: str | Path, content: str | bytes) -> Path:
        """Stage *content* for the final *path*."""
        ...


def figure_metadata(fmt: str, creator: str) -> dict[str, Any]:
    """The fixed metadata of a *fmt* file made by *creator* (no date, so runs agree).

    >>> figure_metadata("png", "apo-sym figures"), figure_metadata("svg", "apo-sym plan")
    ({'Software': 'apo-sym figures'}, {'Date': None, 'Creator': 'apo-sym plan'})
    """
    if fmt == "png":
        return {"Software": creator}
    return {"Date": None, "Creator": creator}


def save_figure(
    fig: Figure,
    stem: Path | str,
    formats: Sequence[str] = ("png", "svg"),
    *,
    dpi: float = PNG_DPI,
    creator: str = "apo-sym figures",
    outputs: StagedOutputs | None = None,
) -> list[Path]:
    """Write *fig* as ``stem.<format>`` for each of *formats*; returns the paths.

    Parameters
    ----------
    fig
        The figure.
    stem
        The path without its suffix.
    formats
        matplotlib format names, written in this order.
    dpi
        Resolution of the raster formats (PNG).
    creator
        The program named in the files' metadata (:func:`figure_metadata`).
    outputs
        A group to stage the files in: they are checked and renamed when the group
        completes.  Without one the files form a group of their own.

    Examples
    --------
    >>> import tempfile
    >>> fig = Figure(figsize=(1, 1))
    >>> [p.name for p in save_figure(fig, Path(tempfile.mkdtemp()) / "empty")]
    ['empty.png', 'empty.svg']
    """
    if outputs is None:
        with AtomicOutputs() as group:
            return save_figure(fig, stem, formats, dpi=dpi, creator=creator, outputs=group)
    stem = Path(stem)
    written = []
    with matplotlib.rc_context(RC_DETERMINISTIC):
        for fmt in formats:
            path = stem.with_suffix(f".{fmt}")
            options: dict[str, Any] = {"metadata": figure_metadata(fmt, creator)}
            if fmt in _RASTER:
                options["dpi"] = dpi
            tmp = outputs.path(path)
            with naming_errors(path):  # a full disk names the figure, not the temporary
                fig.savefig(tmp, format=fmt, **options)
            written.append(path)
    return written
