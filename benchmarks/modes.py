"""Exact contact-mode enumeration: speed against exact baselines, modus, and on huge sets.

Sections (``--sections``, all by default), each timed in one run:

``scenes``
    The standard scenes (unit cube, vertex contacts: on a table, on a table against
    a wall, in a corner; two stacked cubes), cs modes and 1, 2, 4 sliding planes,
    against the naive exact method (:func:`apo_sym.modes.brute_force_modes`: one
    exact LP per sign vector, given ``--budget`` s per case, else extrapolated and
    marked ``~``) and the exact LP refinement
    (:func:`apo_sym.modes.lp_refinement_modes`, cases up to ``--lp-limit`` modes).
``anchors``
    cs modes of every anchor test matrix (``tests/data/anchors`` and, with
    ``--anchors DIR``, a checkout of CMGMP's ``cmgmp/external/modus/data/test``):
    this module from the exact rows (the snapped file, so the same cone), one exact
    cddlib double description (``cdd.gmp``) of that cone, and modus (CMGMP's C++
    enumerator, ``--modus DRIVER``; build one with ``--build-modus``) on the file's
    floats.  Ratios ours / DD and ours / modus (below 1: faster).  The stored mode
    lists are compared with ours.
``kplanes``
    ``K`` = 3, 5, 6, 8 sliding planes (rational directions) on the cube scenes,
    against the LP refinement: mode sets compared.
``huge``
    Time per mode on sets of more than 10⁵ modes — a pyramid of three boxes (two
    on a table, one on both: one coupled component) — for ``enumerate_modes``,
    ``count_modes``, ``iter_modes`` (arrays and Mode objects), each in its own
    process (peak memory from ``getrusage``), against the enumerator of
    ``--baseline-ref`` (the code before the compact mode sets, exported with
    ``git archive`` and run in the same way); and counting and streaming the
    7,529,536 modes of three stacked boxes with ``K = 2`` in bounded memory.

``--build-modus`` compiles CMGMP's modus (``--cmgmp`` a checkout, with Qhull, GLPK
and the Boost headers it needs: ``--qhull``, ``--glpk`` install prefixes and
``--boost`` an include directory) with a small timing driver written here; no
modus code is part of this repository.  The machine is shared: compare the ratios
of one run.

Usage: ``python benchmarks/modes.py [--quick] [--sections S,...] [--rst PATH]``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from fractions import Fraction
from itertools import product
from pathlib import Path

import cdd
import cdd.gmp
import numpy as np

from apo_sym.linalg import integer_row
from apo_sym.modes import (
    contact_modes,
    count_modes,
    enumerate_modes,
    iter_modes,
    modes_from_npz,
    spatial_rows,
    stored_modes,
)
from apo_sym.modes.matrix import as_exact_matrix
from apo_sym.modes.reference import cell_witness, lp_refinement_modes

ROOT = Path(__file__).resolve().parents[1]
#: The enumerator before compact mode sets (the ``huge`` section's baseline).
BASELINE_REF = "6617a33"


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
    parser.add_argument("--quick", action="store_true", help="small cases, one repeat")
    parser.add_argument("--sections", default="scenes,anchors,kplanes,huge")
    parser.add_argument("--budget", type=float, default=None, help="naive seconds per case")
    parser.add_argument("--repeat", type=int, default=None, help="runs of ours per case")
    parser.add_argument("--lp-limit", type=int, default=None, help="LP refinement up to M modes")
    parser.add_argument("--anchors", type=Path, default=None, help="CMGMP's test directory")
    parser.add_argument("--modus", type=Path, default=None, help="a modus timing driver")
    parser.add_argument("--build-modus", type=Path, default=None, help="write the driver here")
    parser.add_argument("--cmgmp", type=Path, default=None, help="a CMGMP checkout")
    parser.add_argument("--qhull", type=Path, default=None, help="Qhull install prefix")
    parser.add_argument("--glpk", type=Path, default=None, help="GLPK install prefix")
    parser.add_argument("--boost", type=Path, default=None, help="Boost include directory")
    parser.add_argument("--baseline-ref", default=BASELINE_REF)
    parser.add_argument("--rst", default=None, help="also write the results as rst here")
    parser.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(worker(json.loads(args.worker))))
        return
    if args.build_modus:
        args.modus = build_modus(args)
    sections = args.sections.split(",")
    results = {"load": os.getloadavg()[0]}
    if "scenes" in sections:
        results["scenes"] = scenes_section(args)
    if "anchors" in sections:
        results["anchors"] = anchors_section(args)
    if "kplanes" in sections:
        results["kplanes"] = kplanes_section(args)
    if "huge" in sections:
        results["huge"] = huge_section(args)
    print(json.dumps(results, indent=1, default=str))
    if args.rst:  # atomically: a partial table never replaces the committed one
        tmp = f"{args.rst}.tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(rst_tables(results, args))
        os.replace(tmp, args.rst)


def scenes_section(args) -> list[dict]:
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
        ours, ms = best_time(
            lambda r=rows, t=tangents: enumerate_modes(r, t or None, feasible="ge"), repeat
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
            f"  naive {mark}{naive_s:9.3g} s  ratio {mark}{naive_s / ours:9.3g}  agree={agree}"
            + ("" if lp_s is None else f"  lp {lp_s:7.2f} s agree={lp_agree}"),
            file=sys.stderr,
            flush=True,
        )
    return results


# --- anchors: one exact double description and modus -----------------------------------


def anchor_files(args) -> list[tuple[str, Path]]:
    out = []
    for label, base in (
        ("generated", ROOT / "tests" / "data" / "anchors"),
        ("CMGMP", args.anchors),
    ):
        if base is None:
            continue
        for kind in ("cs_modes", "ss_modes"):
            for path in sorted((Path(base) / kind).glob("*.npz")):
                if path.stat().st_size:  # CMGMP's box-3..5 ss files are empty
                    out.append((f"{label} {kind}/{path.stem}", path))
    return out


def one_dd(rows) -> int:
    """One exact double description of ``{x : rows · x >= 0}`` (cdd.gmp): its generators."""
    mat = cdd.gmp.matrix_from_array([[0, *r] for r in rows], rep_type=cdd.RepType.INEQUALITY)
    return len(cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat)).array)


def anchors_section(args) -> list[dict]:
    repeat = 3 if args.quick else 20
    results = []
    for label, path in anchor_files(args):
        data = np.load(path)
        A, T = data["A"], data["T"]
        exact = [integer_row(r) for r in as_exact_matrix(A, "A").rows]  # the snapped cone
        ge = [tuple(-v for v in r) for r in exact]
        ours, ms = best_time(lambda e=exact: enumerate_modes(e, feasible="le"), repeat)
        dd, _ = best_time(lambda g=ge: one_dd(g), repeat)
        from_file, _ = best_time(lambda p=path: modes_from_npz(p, friction=False), repeat)
        stored = stored_modes(path)
        agree = None
        if stored is not None and stored.kind == "cs":
            agree = {m.key for m in ms} == set(stored.keys)
        elif stored is not None:
            full = modes_from_npz(path, include_zero=False, include_separating=False)
            agree = {m.key for m in full} == set(stored.keys)
        modus = run_modus(args.modus, A, T, "cs", repeat) if args.modus else None
        row = {
            "file": label,
            "contacts": len(A),
            "cs_modes": len(ms),
            "stored": None if stored is None else len(stored.keys),
            "agree": agree,
            "ours_ms": round(ours * 1e3, 3),
            "from_file_ms": round(from_file * 1e3, 3),
            "dd_ms": round(dd * 1e3, 3),
            "ours_per_dd": round(ours / dd, 2),
            "modus_ms": None if modus is None else modus.get("ms"),
            "modus_modes": None if modus is None else modus.get("modes"),
            "modus_status": "not run" if modus is None else modus.get("status", "ok"),
        }
        if modus and modus.get("ms"):
            row["ours_per_modus"] = round(ours * 1e3 / modus["ms"], 2)
        results.append(row)
        print(json.dumps(row), file=sys.stderr, flush=True)
    return results


DRIVER = r"""// Times modus's cs (and ss) enumeration of matrices read from stdin.
#include <modus/modes/enumerate.hpp>
#include <modus/modes/geometry/incidence_graph.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
int main() {
    std::string what; int n, d, t, repeat;
    std::cin >> what >> n >> d >> t >> repeat;
    Eigen::MatrixXd N(n, d), T(t, d);
    for (int i = 0; i < n; i++) for (int j = 0; j < d; j++) std::cin >> N(i, j);
    for (int i = 0; i < t; i++) for (int j = 0; j < d; j++) std::cin >> T(i, j);
    double best = 1e30; long count = -1;
    for (int r = 0; r < repeat; r++) {
        ModeEnumerationOptions options;
        auto start = std::chrono::high_resolution_clock::now();
        long c = 0;
        IncidenceGraph* g = modus::EnumerateCSModes(N, 1e-8, &options);
        if (!g) c = -1;
        else if (what == "cs") c = g->get_proper_sign_vectors().size();
        else for (auto& cs : g->get_proper_sign_vectors()) {
            if (cs.find_first_not_of('-') == std::string::npos) continue;
            IncidenceGraph* s = modus::EnumerateSSModes(N, T, cs, 1e-8, &options);
            if (!s) { c = -1; break; }
            for (int m = 0; m < s->rank(); m++)
                for (Node* u : s->rank(m))
                    if (u->sign_vector.compare(0, cs.size(), cs) == 0) c++;
            delete s;
        }
        auto end = std::chrono::high_resolution_clock::now();
        delete g;
        best = std::min(best, std::chrono::duration<double>(end - start).count());
        count = c;
    }
    std::cout << "RESULT " << count << " " << best << std::endl;
}
"""
MODUS_SOURCES = [
    "src/modus_common/assert.cpp",
    "src/modus_common/convex_hull.cpp",
    "src/modus_common/linear_algebra.cpp",
    "src/modus_modes/enumerate_modes.cpp",
    "src/modus_modes/preprocess/matroid_preprocessor.cpp",
    "src/modus_modes/geometry/arrangements.cpp",
    "src/modus_modes/geometry/incidence_graph.cpp",
    "src/modus_modes/geometry/interior_point.cpp",
    "src/modus_modes/geometry/convex_hull.cpp",
    "src/modus_modes/geometry/halfspace_intersection.cpp",
]


def build_modus(args) -> Path:
    """Compile modus (the sources its CMake lists for modus_common and modus_modes) and the
    driver above into ``--build-modus`` (a directory)."""
    out = Path(args.build_modus)
    out.mkdir(parents=True, exist_ok=True)
    modus = Path(args.cmgmp) / "cmgmp" / "external" / "modus"
    eigen = Path(args.cmgmp) / "cmgmp" / "external" / "eigen3"
    (out / "driver.cpp").write_text(DRIVER)
    lib = lambda prefix, name: str(Path(prefix) / "lib" / name)  # noqa: E731
    command = [
        "g++", "-O2", "-std=c++17", "-DNDEBUG",
        f"-I{modus / 'include'}", f"-I{eigen}", f"-I{Path(args.qhull) / 'include'}",
        f"-I{Path(args.glpk) / 'include'}", f"-I{args.boost}",
        str(out / "driver.cpp"), *(str(modus / s) for s in MODUS_SOURCES),
        "-o", str(out / "modus_driver"),
        lib(args.qhull, "libqhullcpp.a"), lib(args.qhull, "libqhullstatic_r.a"),
        lib(args.glpk, "libGLPK.a"), "-lm",
    ]  # fmt: skip
    subprocess.run(command, check=True)
    return out / "modus_driver"


def run_modus(driver: Path, A, T, what: str, repeat: int) -> dict:
    text = f"{what} {A.shape[0]} {A.shape[1]} {T.shape[0]} {repeat}\n"
    text += "\n".join(" ".join(repr(float(v)) for v in r) for r in [*A, *T]) + "\n"
    try:
        run = subprocess.run([str(driver)], input=text, capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        return {"status": "over 60 s"}
    lines = [ln for ln in run.stdout.splitlines() if ln.startswith("RESULT")]
    if run.returncode or not lines:
        return {"status": f"crashed (exit {run.returncode})"}
    _, count, seconds = lines[-1].split()
    if int(count) < 0:
        return {"status": "returned nothing"}
    return {"modes": int(count), "ms": round(float(seconds) * 1e3, 3)}


# --- any number of sliding planes --------------------------------------------------------


def kplanes_section(args) -> list[dict]:
    scenes = {"edge": floor()[:2], "table": floor()}
    if args.quick:
        scenes = {"edge": floor()[:2]}
    results = []
    for name, contacts in scenes.items():
        for k in (3, 5, 6, 8):
            t = time.perf_counter()
            ms = contact_modes(contacts, planes=k)
            ours = time.perf_counter() - t
            t = time.perf_counter()
            reference = lp_refinement_modes(ms.rows, ms.tangent_rows, k)
            lp = time.perf_counter() - t
            row = {
                "scene": name,
                "planes": k,
                "modes": len(ms),
                "agree": {m.key for m in ms} == set(reference),
                "ours_s": round(ours, 4),
                "lp_refinement_s": round(lp, 2),
            }
            results.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    return results


# --- huge sets ---------------------------------------------------------------------------


def pyramid_rows(contacts: int) -> tuple[list, list]:
    """Boxes A, B on a table and C on both (one coupled component, 18-D twists, K = 1)."""
    rows, tangents = [], []

    def add(p, n, below, above):
        r, ts = spatial_rows(p, n, 1)
        row, tan = [0] * 18, [0] * 18
        for j in range(6):
            if below is not None:
                row[6 * below + j] -= r[j]
                tan[6 * below + j] -= ts[0][j]
            row[6 * above + j] += r[j]
            tan[6 * above + j] += ts[0][j]
        rows.append(row)
        tangents.append(tan)

    half = Fraction(1, 2)
    for xs, body in (((0, 1), 0), ((2, 3), 1)):
        for x in xs:
            for y in (0, 1):
                add((x, y, 0), (0, 0, 1), None, body)
    for xs, body in (((half, 1), 0), ((2, 2 + half), 1)):
        for x in xs:
            for y in (0, 1):
                add((x, y, 1), (0, 0, 1), body, 2)
    return rows[:contacts], tangents[:contacts]


def three_stacked_rows() -> tuple[list, list]:
    """Three unit cubes stacked on a table, K = 2: decoupled, 196³ modes."""
    rows, tangents = [], []
    for level in range(3):
        for x in (0, 1):
            for y in (0, 1):
                r, ts = spatial_rows((x, y, level), (0, 0, 1), 2)
                row, tan = [0] * 18, [[0] * 18, [0] * 18]
                for j in range(6):
                    if level:
                        row[6 * (level - 1) + j] -= r[j]
                    row[6 * level + j] += r[j]
                    for a in range(2):
                        if level:
                            tan[a][6 * (level - 1) + j] -= ts[a][j]
                        tan[a][6 * level + j] += ts[a][j]
                rows.append(row)
                tangents += tan
    return rows, tangents


def worker(job: dict) -> dict:
    """One measurement in this process: time and peak memory."""
    if job.get("path"):
        sys.path.insert(0, job["path"])
        for name in [m for m in sys.modules if m.startswith("apo_sym")]:
            del sys.modules[name]
    from apo_sym.modes import enumerate_modes as enumerate_

    rows, tangents = (
        pyramid_rows(job["contacts"]) if job["set"] == "pyramid" else three_stacked_rows()
    )
    start_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.perf_counter()
    op, limit = job["op"], job.get("limit")
    if op == "enumerate":
        count = len(enumerate_(rows, tangents, feasible="ge"))
    elif op == "count":
        count = count_modes(rows, tangents, feasible="ge")
    elif op == "stream arrays":
        count = sum(len(c) for c in iter_modes(rows, tangents, feasible="ge", chunks=True))
    elif op == "stream modes":
        count = 0
        for _ in iter_modes(rows, tangents, feasible="ge"):
            count += 1
            if limit and count >= limit:
                break
    elif op == "iterate a mode set":
        ms = enumerate_(rows, tangents, feasible="ge")
        t = time.perf_counter()
        count = sum(1 for _ in ms)
    seconds = time.perf_counter() - t
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {
        "modes": count,
        "s": seconds,
        "rss_mib": round(rss / 1024),
        "start_mib": round(start_rss / 1024),
    }


def run_worker(job: dict) -> dict:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run(
        [sys.executable, __file__, "--worker", json.dumps(job)],
        capture_output=True, text=True, env=env, check=False,
    )  # fmt: skip
    if run.returncode:
        return {"status": f"failed: {run.stderr.strip().splitlines()[-1:]}"}
    return json.loads(run.stdout)


def baseline_tree(ref: str) -> str:
    """The package at *ref* (``git archive``), in a temporary directory."""
    out = tempfile.mkdtemp(prefix="apo_sym_baseline_")
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", ref, "apo_sym"], capture_output=True, check=True
    )
    subprocess.run(["tar", "-x", "-C", out], input=archive.stdout, check=True)
    return out


def huge_section(args) -> dict:
    contacts = 13 if args.quick else 16  # 13: a coupled pyramid (C on A, one vertex on B)
    out: dict = {"pyramid": [], "three stacked": []}
    baseline = run_worker(
        {
            "set": "pyramid",
            "contacts": contacts,
            "op": "enumerate",
            "path": baseline_tree(args.baseline_ref),
        }
    )
    baseline["op"] = f"enumerate_modes at {args.baseline_ref} (baseline)"
    out["pyramid"].append(baseline)
    per_mode_base = baseline["s"] / baseline["modes"]
    for op in ("enumerate", "count", "stream arrays", "stream modes", "iterate a mode set"):
        row = run_worker({"set": "pyramid", "contacts": contacts, "op": op})
        row["op"] = op
        row["us_per_mode"] = round(row["s"] / row["modes"] * 1e6, 2)
        row["baseline_per_ours"] = round(per_mode_base / (row["s"] / row["modes"]), 1)
        out["pyramid"].append(row)
        print(json.dumps(row), file=sys.stderr, flush=True)
    baseline["us_per_mode"] = round(per_mode_base * 1e6, 2)
    limit = 200_000 if args.quick else None
    for op in ("count", "stream arrays", "stream modes"):
        row = run_worker(
            {"set": "three stacked", "op": op, "limit": limit if op == "stream modes" else None}
        )
        row["op"] = op
        row["us_per_mode"] = round(row["s"] / row["modes"] * 1e6, 3)
        out["three stacked"].append(row)
        print(json.dumps(row), file=sys.stderr, flush=True)
    return out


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


def rst_tables(results: dict, args) -> str:
    """The results as rst list-tables (the docs include them)."""
    parts = []
    if "scenes" in results:
        budget = args.budget if args.budget is not None else (0.5 if args.quick else 3.0)
        parts.append("**Standard scenes** (ours against the naive and the LP-refinement methods)")
        parts.append(rst_table(results["scenes"], budget))
    if "anchors" in results:
        parts.append(
            "**Anchor test matrices**, cs modes: ours from the exact rows, one exact double "
            "description (DD) of the same cone, modus (C++, floats); ratios below 1 are faster"
        )
        parts.append(
            _list_table(
                ["file", "contacts", "cs modes", "stored, agree", "ours", "one DD", "ours / DD",
                 "modus", "ours / modus"],
                [
                    [r["file"], r["contacts"], r["cs_modes"], _stored(r),
                     f"{r['ours_ms']:.2f} ms", f"{r['dd_ms']:.2f} ms", f"{r['ours_per_dd']:.1f}",
                     f"{r['modus_ms']:.2f} ms" if r["modus_ms"] else r["modus_status"],
                     f"{r['ours_per_modus']:.1f}" if r.get("ours_per_modus") else "—"]
                    for r in results["anchors"]
                ],
            )
        )  # fmt: skip
    if "kplanes" in results:
        parts.append("**Any number of sliding planes**, against the exact LP refinement")
        parts.append(
            _list_table(
                ["scene", "planes", "modes", "sets agree", "ours", "LP refinement"],
                [
                    [r["scene"], r["planes"], r["modes"], "yes" if r["agree"] else "no",
                     f"{r['ours_s'] * 1e3:.1f} ms", f"{r['lp_refinement_s']:.1f} s"]
                    for r in results["kplanes"]
                ],
            )
        )  # fmt: skip
    if "huge" in results:
        parts.append("**Huge sets**: time per mode and peak memory (each in its own process)")
        rows = []
        for name, entries in results["huge"].items():
            for r in entries:
                if "s" not in r:
                    rows.append([name, r.get("op", ""), "", r.get("status", ""), "", "", ""])
                    continue
                rows.append(
                    [name, r["op"], f"{r['modes']:,}", f"{r['s']:.2f} s",
                     f"{r['us_per_mode']} µs", f"{r['rss_mib']} MiB",
                     str(r.get("baseline_per_ours", ""))]
                )  # fmt: skip
        parts.append(
            _list_table(
                ["set", "operation", "modes", "time", "per mode", "peak RSS", "baseline / ours"],
                rows,
            )
        )
    return "\n\n".join(parts)


def _stored(r: dict) -> str:
    if r["stored"] is None:
        return "—"
    return f"{r['stored']}, {'yes' if r['agree'] else 'no'}"


def _list_table(header: list[str], rows: list[list]) -> str:
    lines = [".. list-table::", "   :header-rows: 1", ""]
    for row in [header, *rows]:
        lines.append(f"   * - {row[0]}")
        lines += [f"     - {v}" for v in row[1:]]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
