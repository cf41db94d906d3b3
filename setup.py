"""Build of the compiled kernels: the numeric classifier (apo_sym/core/_kernel.c),
the spatial float classifier (apo_sym/spatial/_kernel.c) and the exact cs-mode step
(apo_sym/modes/_kernel.c).

All metadata is in pyproject.toml.  The extensions are optional: if one cannot be
built, the install still succeeds and its reference is used: the NumPy implementation
(``apo_sym.core.numeric.active_backend()`` says which is active), the pure-Python
spatial reference (``apo_sym.spatial.active_spatial_backend()``) and cddlib's exact
double description for the cs modes.  No -march flag:
one build runs on every CPU of the architecture; -ffp-contract=off keeps every
multiply and add separately rounded, as in the references.
"""

import sys

import numpy
from setuptools import Extension, setup

args = [] if sys.platform == "win32" else ["-O3", "-ffp-contract=off", "-fno-math-errno"]
setup(
    ext_modules=[
        Extension(
            "apo_sym.core._kernel",
            ["apo_sym/core/_kernel.c"],
            depends=["apo_sym/core/_kernel_lanes.h", "apo_sym/core/_kernel_group.h"],
            include_dirs=[numpy.get_include()],
            extra_compile_args=args + ([] if sys.platform == "win32" else ["-pthread"]),
            extra_link_args=[] if sys.platform == "win32" else ["-pthread"],
            optional=True,
        ),
        Extension(
            "apo_sym.spatial._kernel",
            ["apo_sym/spatial/_kernel.c"],
            include_dirs=[numpy.get_include()],
            extra_compile_args=args + ([] if sys.platform == "win32" else ["-pthread"]),
            extra_link_args=[] if sys.platform == "win32" else ["-pthread"],
            optional=True,
        ),
        Extension(
            "apo_sym.modes._kernel",
            ["apo_sym/modes/_kernel.c"],
            extra_compile_args=[] if sys.platform == "win32" else ["-O3"],
            optional=True,
        ),
    ]
)
