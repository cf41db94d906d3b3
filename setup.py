"""Build of the compiled kernel of the numeric classifier (apo_sym/core/_kernel.c).

All metadata is in pyproject.toml.  The extension is optional: if it cannot be
built, the install still succeeds and the NumPy implementation is used
(``apo_sym.core.numeric.active_backend()`` says which is active).  No -march flag:
one build runs on every CPU of the architecture; -ffp-contract=off keeps every
multiply and add separately rounded, as in the NumPy implementation.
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
        )
    ]
)
