"""Theorem A: the 6 cone types of R^2 (S, A, B, C, D, E) and the 10 of R^3, with witnesses.

Writes ``theorem_a.json`` into ``--out`` (default: this directory), re-reads it and
verifies every witness.  ``apo-sym prove`` runs this with the other theorems and
regenerates ``REPORT.md``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from apo_sym.proofs.certificates import (
    read_json,
    theorem_a_certificate,
    verify_theorem_a,
    write_json,
)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args(argv)
    path = args.out / "theorem_a.json"
    write_json(path, theorem_a_certificate())
    cert = read_json(path)
    verify_theorem_a(cert)
    for n, types in cert["types"].items():
        print(f"R^{n}: {len(types)} cone types: " + " ".join(t["name"] for t in types))
    print(f"{path}: verified")
    return 0


if __name__ == "__main__":
    sys.exit(main())
