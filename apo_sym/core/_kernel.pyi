"""Types of the compiled kernel, apo_sym/core/_kernel.c (its header comment says more)."""

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

MAX_M: int
LANES: int
EXACT_MAX_M: int

def decide(
    p: NDArray[np.float64],
    n: NDArray[np.float64],
    present: NDArray[np.bool_] | None,
    tol: float,
    table: NDArray[np.int8],
    want_masks: bool,
    want_unsure: bool,
    workers: int,
    lanes: int = ...,
    /,
) -> tuple[NDArray[np.int8], Any, Any, Any] | None:
    # (codes, z, zn, unsure): the three masks are None unless asked for
    ...

def decide_exact(
    coordinates: Sequence[Sequence[Any]], /
) -> tuple[int, int, int, int, int, int] | None: ...
