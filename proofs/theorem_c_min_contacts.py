"""Theorem C: the minimum number of contacts of each state (Figure 21), bound and witness.

Writes ``theorem_c.json`` and ``states.json`` into ``--out`` (default: this
directory), re-reads them and verifies every witness against its bound.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from apo_sym.proofs.certificates import (
    read_json,
    states_certificate,
    theorem_c_certificate,
    verify_states,
    verify_theorem_c,
    write_json,
)
from apo_sym.proofs.enumeration import pair_witnesses


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args(argv)
    witnesses = pair_witnesses()[1]
    write_json(args.out / "theorem_c.json", theorem_c_certificate(witnesses))
    write_json(args.out / "states.json", states_certificate(witnesses))
    verify_theorem_c(read_json(args.out / "theorem_c.json"))
    verify_states(read_json(args.out / "states.json"))
    by_count: dict[int, list[str]] = {}
    for e in read_json(args.out / "states.json"):
        by_count.setdefault(e["min_contacts"], []).append(e["name"])
    for k, names in sorted(by_count.items()):
        print(f"{k} contacts: {' '.join(names)}")
    print(f"{args.out}/theorem_c.json, states.json: verified")
    return 0


if __name__ == "__main__":
    sys.exit(main())
