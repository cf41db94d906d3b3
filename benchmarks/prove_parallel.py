"""Wall time of the two parallel parts of ``apo-sym prove`` on 1 and on N workers.

The census (an independent corroboration: every subset of at most ``--rows``
vectors of ``{−1, 0, 1}^3``) and the z3 proof objects, each run once on one worker
and once on ``--workers`` workers in the same process; prints one JSON object with
the times and the ratios (the results are checked equal).

Usage: ``python benchmarks/prove_parallel.py [--rows R] [--workers N]``
(defaults: 4 rows, i.e. 17,902 row sets, and 2 workers).
"""

from __future__ import annotations

import argparse
import json
import time

from apo_sym.proofs.enumeration import census
from apo_sym.proofs.lemmas import STATEMENTS, run_queries, statement_queries


def _timed(fn):
    start = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=4)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    one, t_one = _timed(lambda: census(args.rows))
    many, t_many = _timed(lambda: census(args.rows, workers=args.workers))
    assert one == many
    texts = [q.text for k in STATEMENTS for q in statement_queries(k)]
    a_one, s_one = _timed(lambda: run_queries(texts))
    a_many, s_many = _timed(lambda: run_queries(texts, workers=args.workers))
    assert a_one == a_many == ["unsat"] * len(texts)
    result = {
        "workers": args.workers,
        "census": {
            "row_sets": one.configurations,
            "seconds_1": round(t_one, 2),
            "seconds_n": round(t_many, 2),
            "speedup": round(t_one / t_many, 2),
        },
        "proof_objects": {
            "queries": len(texts),
            "seconds_1": round(s_one, 2),
            "seconds_n": round(s_many, 2),
            "speedup": round(s_one / s_many, 2),
        },
    }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
