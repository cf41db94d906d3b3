"""Theorem B: the cone/plane pairs of arbitrary rows, the 4 at infinity, and the 18 states.

Writes ``theorem_b.json`` into ``--out`` (default: this directory), re-reads it and
verifies every lemma label, row witness and contact witness.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from apo_sym.proofs.certificates import (
    read_json,
    theorem_b_certificate,
    verify_theorem_b,
    write_json,
)
from apo_sym.proofs.enumeration import pair_witnesses


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args(argv)
    path = args.out / "theorem_b.json"
    write_json(path, theorem_b_certificate(*pair_witnesses()))
    cert = read_json(path)
    verify_theorem_b(cert)
    print(", ".join(f"{k}: {v}" for k, v in cert["counts"].items()))
    print(f"{path}: verified")
    return 0


if __name__ == "__main__":
    sys.exit(main())
