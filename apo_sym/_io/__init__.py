"""Bounded reading and atomic writing of files: where input arrives and output leaves.

Two modules, one per edge, whose names are all re-exported here (so callers write
``from apo_sym._io import atomic_write``):

* :mod:`apo_sym._io.inputs` -- bounded reading: a file's size, its nesting depth
  and number of values are limited before anything walks it, and every error
  names the file on one line;
* :mod:`apo_sym._io.outputs` -- atomic writing: one file or a group of files is
  written to temporaries, checked, and renamed into place all or none.

>>> from apo_sym._io import read_text_limited, atomic_write
>>> read_text_limited.__module__, atomic_write.__module__
('apo_sym._io.inputs', 'apo_sym._io.outputs')
"""

from .inputs import (
    GENERATED_FILE_LIMIT,
    INPUT_DEPTH_LIMIT,
    INPUT_VALUES_LIMIT,
    check_structure,
    error_reason,
    input_file,
    one_line,
    read_json_file,
    read_json_list,
    read_text_limited,
)
from .outputs import (
    AtomicOutputs,
    atomic_path,
    atomic_write,
    check_output_file,
    naming_errors,
    staged_directory,
    write_json,
)

__all__ = [
    "GENERATED_FILE_LIMIT",
    "INPUT_DEPTH_LIMIT",
    "INPUT_VALUES_LIMIT",
    "AtomicOutputs",
    "atomic_path",
    "atomic_write",
    "check_output_file",
    "check_structure",
    "error_reason",
    "input_file",
    "naming_errors",
    "one_line",
    "read_json_file",
    "read_json_list",
    "read_text_limited",
    "staged_directory",
    "write_json",
]
