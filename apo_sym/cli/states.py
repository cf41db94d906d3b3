"""``apo-sym states``: print Table 1 with the state names."""

from __future__ import annotations

import argparse

from apo_sym.cli._common import command


def register(sub: argparse._SubParsersAction) -> None:
    command(sub, "states", run, "print the table of the 18 contact states")


def run(args: argparse.Namespace) -> int:
    from apo_sym.core.states import STATE_TABLE

    print(f"{'state':<6}{'rank':<6}{'faces A*':<12}{'faces A*∩T':<12}freedom")
    for state, info in STATE_TABLE.items():
        faces = ",".join(map(str, info.astar_face_dims))
        t_faces = ",".join(map(str, info.t_face_dims))
        print(f"{state.value:<6}{info.rank:<6}{faces:<12}{t_faces:<12}{info.description}")
    return 0
