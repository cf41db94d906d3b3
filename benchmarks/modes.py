"""Exact contact-mode enumeration against the naive exact method, on the standard scenes.

Scenes (unit cube, vertex contacts, normals into the cube):

* ``table``: the cube on a table (4 contacts);
* ``table+wall``: on a table against one wall (8 contacts);
* ``corner``: in a corner of a table and two walls (12 contacts);
* ``stacked``: two cubes stacked on a table (8 contacts, 12-D twists).

For each scene: cs modes, and cs+ss modes with 1, 2 and 4 sliding planes per
contact (``stacked``: 1 and 2).  ``apo_sym.modes`` is timed (best of
``--repeat`` runs) in the same run as the naive exact method
(:func:`apo_sym.modes.brute_force_modes`: every sign vector decided by
one exact LP), and the ratio naive / ours printed.  A second, fairer baseline is
:func:`apo_sym.modes.lp_refinement_modes` (sign vectors grown one row at
a time, one exact LP per candidate, infeasible prefixes pruned), run on the cases
with at most ``--lp-limit`` modes; both baselines' mode sets are compared with
ours.  The naive method is given a
time budget per case (``--budget`` seconds); when it does not finish, its time is
extrapolated from the rate of LPs it managed and marked ``~`` — the count of
sign vectors, ``(1 + 3^k)^n`` (``2^n`` for cs modes), is exact.  When it does
finish, the two mode sets are compared.

Targets: cs modes of any scene within a few milliseconds; cs+ss of each
single-body scene under 1 s; the two stacked cubes under 30 s.

Usage: ``python benchmarks/modes.py [--quick] [--budget S] [--repeat R]``.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from fractions import Fraction
from itertools import product

from apo_sym.modes import contact_modes, enumerate_modes, spatial_rows
from apo_sym.modes.reference import cell_witness, lp_refinement_modes


def floor(z=0, top=False):
    return [((x, y, z), (0, 0, 1)) for x in (0, 1) for y in (0, 1)]


def wall_x():
    return [((0, y, z), (1, 0, 0)) for y in (0, 1) for z in (0, 1)]


def wall_y():
    return [((x, 0, z), (0, 1, 0)) for x in (0, 1) for z in (0, 1)]


def scene_rows(contacts, planes):
    rows, tangents = [], []
    for p, n in contacts:
        r, ts = spatial_rows(p, n, planes)
        rows.append(list(r))
        tangents += [list(t) for t in ts]
    return rows, tangents


def stacked_rows(planes):
    rows, tangents = [], []
    for p, n in floor():
        r, ts = spatial_rows(p, n, planes)
        rows.append([*r, *[0] * 6])
        tangents += [[*t, *[0] * 6] for t in ts]
    for p, n in floor(1):
        r, ts = spatial_rows(p, n, planes)
        rows.append([*(-v for v in r), *r])
        tangents += [[*(-v for v in t), *t] for t in ts]
    return rows, tangents


def naive(rows, tangents, k, budget):
    """Every sign vector by one exact LP, until *budget* seconds: (modes, seconds, done)."""
    n, d = len(rows), len(rows[0])
    rows = [tuple(Fraction(v) for v in r) for r in rows]
    tangents = [tuple(Fraction(v) for v in t) for t in tangents]
    total = (1 + 3**k) ** n
    found, tried, start = set(), 0, time.perf_counter()
    for cs in product("0-", repeat=n):
        kept = [i for i, c in enumerate(cs) if c == "0"]
        for signs in product((1, 0, -1), repeat=k * len(kept)):
            zero = [rows[i] for i in kept]
            pos = [rows[i] for i, c in enumerate(cs) if c == "-"]
            tan = [() for _ in range(n)]
            for a, i in enumerate(kept):
                s_i = signs[a * k : (a + 1) * k]
                tan[i] = tuple(s_i)
                for j, s in enumerate(s_i):
                    t = tangents[i * k + j]
                    (zero.append(t) if s == 0 else pos.append(tuple(s * v for v in t)))
            if cell_witness(zero, pos, d) is not None:
                found.add(("".join(cs), tuple(tan)))
            tried += 1
            elapsed = time.perf_counter() - start
            if elapsed > budget:
                return found, elapsed * total / tried, False
    return found, time.perf_counter() - start, True


def best_time(fn, repeat):
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small budget, one repeat")
    parser.add_argument("--budget", type=float, default=None, help="naive seconds per case")
    parser.add_argument("--repeat", type=int, default=None, help="runs of ours per case")
    parser.add_argument("--rst", default=None, help="also write the results as an rst table here")
    parser.add_argument(
        "--lp-limit",
        type=int,
        default=None,
        help="run the LP-refinement baseline on cases with at most this many modes",
    )
    args = parser.parse_args()
    budget = args.budget if args.budget is not None else (0.5 if args.quick else 3.0)
    repeat = args.repeat if args.repeat is not None else (1 if args.quick else 3)
    lp_limit = args.lp_limit if args.lp_limit is not None else (250 if args.quick else 1000)
    cases = []
    scenes = {
        "table": floor(),
        "table+wall": floor() + wall_x(),
        "corner": floor() + wall_x() + wall_y(),
    }
    for name, contacts in scenes.items():
        for planes in (0, 1, 2, 4):
            rows, tangents = scene_rows(contacts, planes)
            cases.append((name, len(contacts), planes, rows, tangents, 6))
    for planes in (0, 1, 2):
        rows, tangents = stacked_rows(planes)
        cases.append(("stacked", 8, planes, rows, tangents, 12))
    results = []
    for name, n, planes, rows, tangents, d in cases:
        reps = 1 if name == "stacked" and planes == 2 else repeat
        ours, ms = best_time(
            lambda r=rows, t=tangents: enumerate_modes(r, t or None, feasible="ge"), reps
        )
        found, naive_s, done = naive(rows, tangents, planes, budget)
        agree = {m.key for m in ms} == found if done else None
        lp_s = lp_agree = None
        if len(ms) <= lp_limit:
            t = time.perf_counter()
            lp_modes = lp_refinement_modes(rows, tangents, planes)
            lp_s = time.perf_counter() - t
            lp_agree = {m.key for m in ms} == set(lp_modes)
        results.append(
            {
                "scene": name,
                "contacts": n,
                "twist_dim": d,
                "planes": planes,
                "modes": len(ms),
                "ours_s": round(ours, 5),
                "naive_s": float(f"{naive_s:.4g}"),
                "naive_extrapolated": not done,
                "ratio": float(f"{naive_s / ours:.4g}"),
                "agree": agree,
                "lp_refinement_s": None if lp_s is None else round(lp_s, 3),
                "lp_ratio": None if lp_s is None else float(f"{lp_s / ours:.4g}"),
                "lp_agree": lp_agree,
            }
        )
        mark = "~" if not done else " "
        print(
            f"{name:11s} n={n:2d} planes={planes} modes={len(ms):6d}  ours {ours * 1e3:9.2f} ms"
            f"  naive {mark}{naive_s:9.3g} s  ratio {mark}{naive_s / ours:9.3g}"
            f"  agree={agree}"
            + (
                ""
                if lp_s is None
                else f"  lp {lp_s:7.2f} s ratio {lp_s / ours:7.1f} agree={lp_agree}"
            ),
            flush=True,
        )
    # contact_modes (from points and normals) on the corner, the user's entry point
    corner = scenes["corner"]
    t_cs, _ = best_time(lambda: contact_modes(corner), repeat)
    t_ss, _ = best_time(lambda: contact_modes(corner, planes=4), repeat)
    summary = {
        "cs_max_ms": max(r["ours_s"] for r in results if r["planes"] == 0) * 1e3,
        "single_body_ss_max_s": max(
            r["ours_s"] for r in results if r["planes"] and r["scene"] != "stacked"
        ),
        "stacked_planes2_s": next(
            r["ours_s"] for r in results if r["scene"] == "stacked" and r["planes"] == 2
        ),
        "corner_contact_modes_cs_ms": round(t_cs * 1e3, 2),
        "corner_contact_modes_planes4_s": round(t_ss, 4),
    }
    print(json.dumps({"cases": results, "summary": summary}, indent=1))
    if args.rst:  # atomically: a partial table never replaces the committed one
        tmp = f"{args.rst}.tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(rst_table(results, budget))
        os.replace(tmp, args.rst)


def rst_table(results, budget) -> str:
    """The results as an rst list-table (the docs include it)."""
    lines = [
        ".. list-table::",
        "   :header-rows: 1",
        "",
        "   * - scene",
        "     - contacts",
        "     - planes",
        "     - modes",
        "     - apo_sym.modes",
        f"     - naive (budget {budget:g} s)",
        "     - ratio",
        "     - sets agree",
        "     - LP refinement",
        "     - ratio",
        "     - sets agree",
    ]
    for r in results:
        mark = "~" if r["naive_extrapolated"] else ""
        lines += [
            f"   * - {r['scene']}",
            f"     - {r['contacts']}",
            f"     - {r['planes'] or 'cs only'}",
            f"     - {r['modes']}",
            f"     - {r['ours_s'] * 1e3:.1f} ms",
            f"     - {mark}{r['naive_s']:.3g} s",
            f"     - {mark}{r['ratio']:.3g}",
            f"     - {'yes' if r['agree'] else ('no' if r['agree'] is False else 'not run')}",
        ]
        if r["lp_refinement_s"] is None:
            lines += ["     - not run", "     -", "     -"]
        else:
            lines += [
                f"     - {r['lp_refinement_s']:.3g} s",
                f"     - {r['lp_ratio']:.3g}",
                f"     - {'yes' if r['lp_agree'] else 'no'}",
            ]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
