"""The compiled cs-mode kernel (apo_sym/modes/_kernel.c) against cddlib's route."""

from __future__ import annotations

import random

import numpy as np
import pytest

from apo_sym.linalg import int_rank
from apo_sym.modes import _lattice, enumerate_modes
from apo_sym.modes.reference import brute_force_modes

kernel = _lattice._kernel
pytestmark = pytest.mark.skipif(kernel is None, reason="the modes kernel did not build")


def _cddlib_route(monkeypatch, rows, tangents=None):
    with monkeypatch.context() as m:
        m.setattr(_lattice, "_kernel", None)
        return enumerate_modes(rows, tangents, feasible="ge")


def _cases(count, seed):
    rnd = random.Random(seed)
    while count:
        d = rnd.randint(1, 6)
        rows = [
            tuple(rnd.choice((-2, -1, 0, 0, 1, 1, 2, 3)) for _ in range(d))
            for _ in range(d + rnd.randint(0, 9))
        ]
        if rnd.random() < 0.3:  # parallel rows: degenerate faces
            rows.append(tuple(2 * v for v in rows[0]))
        if int_rank(rows) == d:
            count -= 1
            yield rows


def ms_route(rows):
    """The modes by decomposition and cddlib (no kernel)."""
    saved = _lattice._kernel
    _lattice._kernel = None
    try:
        return enumerate_modes(rows, feasible="ge")
    finally:
        _lattice._kernel = saved


def _summary(ms):
    return sorted((m.string, m.dim, m.witness) for m in ms)


def test_faces_agree_with_cddlib(monkeypatch):
    for rows in _cases(60, 7):
        ours = enumerate_modes(rows, feasible="ge")
        assert [(s, d) for s, d, _ in _summary(ours)] == [
            (s, d) for s, d, _ in _summary(_cddlib_route(monkeypatch, rows))
        ]


def test_rays_are_cddlibs(monkeypatch):
    for rows in _cases(40, 11):
        d = len(rows[0])
        out = kernel.rays(np.array(rows, dtype=np.int64).tobytes(), len(rows), d)
        assert out is not None
        assert not out[0]  # of full rank: no lines
        mine = set(map(tuple, np.frombuffer(out[1], dtype=np.int64).reshape(-1, d).tolist()))
        monkeypatch.setattr(_lattice, "_kernel", None)
        assert mine == set(_lattice.double_description(rows, d)[1])
        monkeypatch.setattr(_lattice, "_kernel", kernel)


def test_sliding_modes_with_kernel_rays_agree(monkeypatch):
    rows = [(0, 1, 0), (0, 1, 1), (1, 1, 0), (-1, 2, 1)]
    tangents = [(1, 0, 0), (1, 0, 1), (0, 0, 1), (1, 1, 0)]
    ours = enumerate_modes(rows, tangents, feasible="ge")
    assert _summary(ours) == _summary(_cddlib_route(monkeypatch, rows, tangents))


def test_declines_what_it_cannot_do_exactly():
    big = [(2**61, 1), (1, 2**61), (-(2**61), 3)]
    assert kernel.faces(np.array(big, dtype=np.int64).tobytes(), 3, 2, 100) is None
    many = [(1, 0, 0), (0, 1, 0), (0, 0, 1)]  # 8 faces
    assert kernel.faces(np.array(many, dtype=np.int64).tobytes(), 3, 3, 7) is None
    masks = kernel.faces(np.array(many, dtype=np.int64).tobytes(), 3, 3, 8)[0]
    assert sorted(np.frombuffer(masks, dtype=np.uint64).tolist()) == list(range(8))
    with pytest.raises(ValueError):
        kernel.faces(b"\0" * 8, 2, 2, 100)


def test_lines_of_a_cone_with_lineality(monkeypatch):
    rows = [(1, 0, 0, 1, 0), (0, 1, 0, 1, 0), (-1, -1, 0, 0, 0)]  # lineality: 2-dimensional
    lines, rays = _lattice.double_description(rows, 5)
    assert len(lines) == 2
    assert all(sum(a * b for a, b in zip(r, g, strict=True)) == 0 for r in rows for g in lines)
    monkeypatch.setattr(_lattice, "_kernel", None)
    c_lines, c_rays = _lattice.double_description(rows, 5)
    assert len(c_lines) == 2 and len(c_rays) == len(rays)
    # the cs modes of the whole cone, found at once with its lineality, are the route's
    ours = enumerate_modes(rows, feasible="ge")
    assert [(m.string, m.dim) for m in ours] == [(m.string, m.dim) for m in ms_route(rows)]


def test_huge_entries_take_the_cddlib_route():
    rows = [(10**30, 1, 0), (1, 10**30, 0), (-1, 1, 1), (0, 0, 1)]
    ms = enumerate_modes(rows, feasible="ge")
    assert {m.key for m in ms} == set(brute_force_modes(rows))


def test_faces_come_in_the_order_of_ordered_blocks():
    for rows in _cases(30, 5):
        block, _ = _lattice.compiled_cs_modes(_lattice.kernel_rows(rows, len(rows[0])), 10**6)
        again = block.ordered()
        assert (again.kept == block.kept).all() and (again.dims == block.dims).all()


def test_sliding_modes_of_one_cs_mode_by_both_routes(monkeypatch):
    rows = [(0, 1, 0), (0, 1, 1), (1, 1, 0), (-1, 2, 1)]
    tangents = [(1, 0, 0), (1, 0, 1), (0, 0, 1), (1, 1, 0)]
    every = enumerate_modes(rows, tangents, feasible="ge")
    for cs in sorted({m.contacts for m in every}):
        ours = enumerate_modes(rows, tangents, feasible="ge", cs=cs)
        with monkeypatch.context() as m:
            m.setattr(_lattice, "_kernel", None)
            theirs = enumerate_modes(rows, tangents, feasible="ge", cs=cs)
        assert _summary(ours) == _summary(theirs)
        assert {x.key for x in ours} == {x.key for x in every if x.contacts == cs}


def test_sixty_four_rows_in_the_kernel_sixty_five_by_cddlib(monkeypatch):
    rnd = random.Random(3)
    for m, compiled in ((64, True), (65, False)):
        rows = [(rnd.randint(-9, 9), rnd.randint(-9, 9), 10) for _ in range(m)]
        ours = enumerate_modes(rows, feasible="ge")
        assert ours._product.blocks[0].checked is compiled
        assert [(s, d) for s, d, _ in _summary(ours)] == [
            (s, d) for s, d, _ in _summary(_cddlib_route(monkeypatch, rows))
        ]
