"""The tolerance model of the spatial float classifier, and its reference implementation.

A float configuration is decided by numerical linear algebra with one tolerance
``tol``, which means what the planar ``tol`` means (:mod:`apo_sym.core.numeric`,
section *The tolerance*): **the sine of an angle, and a distance relative to**
``ℓ``, the largest distance of a contact point from the origin.  Exact input never
comes here (:func:`apo_sym.spatial.classify` stays exact for it), and ``tol = 0``
means the exact decision at the floats' binary values.

Normalisation
-------------
As in the plane, and exactly (powers of two, ``math.frexp``, ``math.ldexp``):
each normal is scaled so that its largest entry lies in ``[1/2, 1)`` and made unit,
giving ``u``; the points of a configuration are scaled by one power of two and
divided by ``ℓ``, giving ``q`` with ``|q| ≤ 1``.  The contact's row is the Plücker
line ``r = (u, q × u)``, of length between 1 and √2.  A rotation of the configuration
maps every ``u`` and ``q × u`` by the same rotation (an orthogonal map of R⁶), so
every quantity below is invariant under rotations, permutations and scalings of the
whole configuration, up to rounding.  As in the plane it is not invariant under
translations: ``ℓ`` is measured from the origin, the scale the rounding errors of the
coordinates have.

The decision
------------
*Ranks* are greedy: pivoted Gram–Schmidt takes, at each step, the vector farthest
from the span of those taken so far and stops when every vector is within ``tol``
of that span.  So ``R = k`` says that every row lies within ``tol`` of the span of
``k`` of the rows.  For two normals the distance is the sine of their angle (the
planar test); for two rows with one normal it is the distance of their lines over
``ℓ``, up to a factor between 1 and √2.  This one test covers every rank drop of the
Plücker rows: parallel or coplanar normals (``P``); lines of action meeting,
parallel, coplanar, concurrent, or in a common linear line complex (``R``).

*Closed contacts* need a dependence, so when the rows are independent within the
tolerance (``R`` is the number of contacts) none is closed.  Otherwise they are found
in rounds, with ``C`` the contacts found so far (none at first) and ``y_i`` row ``i``
less its component in the span of ``C``'s rows:

1. a row with ``|y_i| ≤ tol`` is closed: it lies within ``tol`` of the lineality
   space found so far;
2. otherwise Wolfe's algorithm looks for the point of the convex hull of the other
   ``y_i`` nearest the origin, stopping at the first point within ``tol``.  Such a
   point is a near positive dependence: a convex combination ``Σ λ_i y_i`` within
   ``tol`` of zero, which moving each of its rows by at most ``tol`` makes exact.  Its
   rows whose share ``λ_i |y_i|`` exceeds ``tol`` are kept (a smaller share is a row
   the combination does not need).  If dropping one of them leaves a dependent set
   (in ranks, as above), the near positive dependence inside that set is taken
   instead, until none does: the kept rows are then a circuit within the tolerance,
   as a configuration within ``tol`` of one with more equalities is read as that one.
   They are closed, and the next round follows.  If the hull stays farther than
   ``tol`` from the origin, no further row is closed.

This is the exact procedure of :func:`~apo_sym.spatial.lineality_support` (a
non-negative dependence modulo the rows already proved closed) with its LP replaced
by a distance.  ``L`` is the rank of the closed rows.  The normals are treated in the
same way in R³, their closed set starting from the normals of the closed rows (a
positive dependence of rows is one of their normals); that gives ``Λ``.

Undecided configurations
------------------------
Where the floats cannot decide within the tolerance the configuration is
*undecided*: a tested quantity (a pivot distance, the hull's distance from the
origin, a share) lies in ``(tol, SPATIAL_BAND · tol]``, ``SPATIAL_BAND = 4``; a
dependent set has no near positive dependence inside; Wolfe's iteration stalls (it
stops at ``x`` when no ``y_i`` has ``x · y_i < (7/8) |x|²``, which puts the true
distance between ``(7/8) |x|`` and ``|x|``); or ``(R, L, P, Λ)`` is not the signature of one of the
95 states.  An undecided configuration is decided exactly at the floats' binary
values, never guessed (:attr:`apo_sym.spatial.SpatialBatchDecision.exactly_decided`
lists them).

The default tolerance
---------------------
:data:`DEFAULT_SPATIAL_TOLERANCE` is ``1e-6``, not the planar ``1e-9``.  Measured
data with a relative error ``ε`` moves the distances above by a few ``ε``, and by the
conditioning of the pivots where three or more rows are nearly dependent: on the 95
certificate witnesses and their contact lines, each rotated, rescaled and moved by
``1e-9`` relative noise (5,640 configurations), every tolerance from ``5e-8`` to
``3e-3`` gives every witness its exact state and closed contacts, while at ``1e-8``
and below some are undecided, or read as the noisy configurations they then are.  So
``1e-9`` noise needs a tolerance 50 times larger; ``1e-6`` leaves a factor 20 more
and stays 3,000 times below the witnesses' smallest features.  Single-precision data
(``ε ≈ 6e-8``) needs about ``1e-5``.

Implementation
--------------
:func:`decide_configuration` is the reference: plain Python floats, each operation
an IEEE-754 double operation in a fixed order.  The compiled kernel
(``apo_sym/spatial/_kernel.c``) performs the same operations in the same order,
built with ``-ffp-contract=off``, so the two give bit-identical results.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = [
    "DEFAULT_SPATIAL_TOLERANCE",
    "SPATIAL_BAND",
    "FloatDecision",
    "decide_configuration",
    "unit_plucker_rows",
]

#: Default tolerance of the spatial float classifier: the sine of an angle and a distance
#: relative to ``ℓ``, as in the plane (module text: why not 1e-9) (unit: dimensionless).
DEFAULT_SPATIAL_TOLERANCE: float = 1e-6

#: A tested quantity in ``(tol, SPATIAL_BAND · tol]`` leaves the configuration undecided
#: (unit: a factor of ``tol``).
SPATIAL_BAND: float = 4.0

#: Wolfe's iteration stops at ``x`` when no point ``y`` has ``x · y < (1 - η) |x|²``.
_WOLFE_ETA: float = 0.125

#: Major steps of Wolfe's iteration before the configuration counts as undecided.
_WOLFE_MAX_STEPS: int = 64

Vec = list[float]

_NEAR, _FAR, _STUCK = 0, 1, 2


@dataclass(frozen=True)
class FloatDecision:
    """The tolerant decision of one configuration.

    Attributes
    ----------
    signature
        ``(R, L, P, Λ)``.
    maintained, maintained_by_translations
        Per contact: kept closed by every feasible motion / translation.
    undecided
        True when floats could not decide within the tolerance (module text).
    """

    signature: tuple[int, int, int, int]
    maintained: tuple[bool, ...]
    maintained_by_translations: tuple[bool, ...]
    undecided: bool


def _dot(u: Vec, v: Vec) -> float:
    s = u[0] * v[0]
    for k in range(1, len(u)):
        s = s + u[k] * v[k]
    return s


def unit_plucker_rows(
    points: Sequence[Sequence[float]], normals: Sequence[Sequence[float]]
) -> tuple[list[Vec], list[Vec]]:
    """Unit normals and Plücker rows ``(u, q × u)`` of one configuration (module text).

    >>> rows, units = unit_plucker_rows([(0.0, 0.0, 4.0)], [(0.0, 3.0, 0.0)])
    >>> rows[0], units[0]
    ([0.0, 1.0, 0.0, -1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    """
    units = []
    for n in normals:
        e = math.frexp(max(abs(n[0]), abs(n[1]), abs(n[2])))[1]
        a, b, c = math.ldexp(n[0], -e), math.ldexp(n[1], -e), math.ldexp(n[2], -e)
        inv = 1.0 / math.sqrt(a * a + b * b + c * c)
        units.append([a * inv, b * inv, c * inv])
    big = 0.0
    for p in points:
        big = max(big, abs(p[0]), abs(p[1]), abs(p[2]))
    e = math.frexp(big)[1]
    scaled = [[math.ldexp(p[0], -e), math.ldexp(p[1], -e), math.ldexp(p[2], -e)] for p in points]
    ell2 = 0.0
    for x, y, z in scaled:
        ell2 = max(ell2, x * x + y * y + z * z)
    inv = 1.0 / math.sqrt(ell2) if ell2 > 0.0 else 1.0
    rows = []
    for (x, y, z), (ux, uy, uz) in zip(scaled, units, strict=True):
        qx, qy, qz = x * inv, y * inv, z * inv
        rows.append([ux, uy, uz, qy * uz - qz * uy, qz * ux - qx * uz, qx * uy - qy * ux])
    return rows, units


def _project(v: Vec, basis: list[Vec]) -> Vec:
    """``v`` minus its components along the orthonormal ``basis`` (modified Gram–Schmidt)."""
    y = list(v)
    for b in basis:
        c = _dot(y, b)
        y = [y[k] - c * b[k] for k in range(len(y))]
    return y


def _extend(basis: list[Vec], vectors: list[Vec], dim: int, tol2: float, band2: float) -> bool:
    """Pivoted Gram–Schmidt of *vectors* onto *basis* (extended in place); True if a pivot
    distance fell in the band.  A vector within ``tol`` of the span stays there, so it
    is no longer updated."""
    res = [_project(v, basis) for v in vectors]
    n2 = [_dot(y, y) for y in res]
    active = [i for i in range(len(res)) if n2[i] > tol2]
    unsure = False
    while len(basis) < dim and active:
        p = active[0]
        for i in active[1:]:
            if n2[i] > n2[p]:
                p = i
        unsure = unsure or n2[p] <= band2
        inv = 1.0 / math.sqrt(n2[p])
        q = [x * inv for x in res[p]]
        basis.append(q)
        if len(basis) == dim:
            break
        kept = []
        for i in active:
            if i != p:
                c = _dot(res[i], q)
                res[i] = [res[i][k] - c * q[k] for k in range(len(q))]
                n2[i] = _dot(res[i], res[i])
                if n2[i] > tol2:
                    kept.append(i)
        active = kept
    return unsure


def _affine(ys: list[Vec], corral: list[int]) -> list[float] | None:
    """Barycentric coefficients of the point of the affine hull of the corral nearest the
    origin (QR of the differences by Gram–Schmidt); None if the corral is degenerate."""
    k = len(corral)
    if k == 1:
        return [1.0]
    y0 = ys[corral[0]]
    qs: list[Vec] = []
    r = [[0.0] * (k - 1) for _ in range(k - 1)]
    for c in range(1, k):
        v = [a - b for a, b in zip(ys[corral[c]], y0, strict=True)]
        for j, q in enumerate(qs):
            r[j][c - 1] = _dot(q, v)
            v = [v[t] - r[j][c - 1] * q[t] for t in range(len(v))]
        rr = _dot(v, v)
        if not rr > 2.0**-100:
            return None
        d = math.sqrt(rr)
        r[c - 1][c - 1] = d
        inv = 1.0 / d
        qs.append([x * inv for x in v])
    t = [0.0] * (k - 1)
    for j in range(k - 2, -1, -1):
        s = -_dot(qs[j], y0)
        for i in range(j + 1, k - 1):
            s = s - r[j][i] * t[i]
        t[j] = s / r[j][j]
    first = 1.0
    for x in t:
        first = first - x
    mu = [first, *t]
    return mu if all(math.isfinite(x) for x in mu) else None


def _wolfe(
    ys: list[Vec], n2: list[float], tol2: float, band2: float
) -> tuple[int, list[int], list[float], bool]:
    """Wolfe's nearest point of ``conv(ys)``, stopped at a point within ``tol``.

    Returns ``(status, corral, weights, band)``: ``_NEAR`` (a convex combination within
    ``tol``: corral and weights), ``_FAR`` (none within ``tol``; *band* if the nearest
    point may lie within ``BAND · tol``) or ``_STUCK``.
    """
    i0 = 0
    for i in range(1, len(ys)):
        if n2[i] < n2[i0]:
            i0 = i
    corral, lam = [i0], [1.0]
    x, xx = list(ys[i0]), n2[i0]
    for _ in range(_WOLFE_MAX_STEPS):
        if xx <= tol2:
            return _NEAR, corral, lam, False
        j, g = 0, _dot(x, ys[0])
        for i in range(1, len(ys)):
            gi = _dot(x, ys[i])
            if gi < g:
                j, g = i, gi
        if xx - g <= _WOLFE_ETA * xx:  # no point lowers the distance much: x is near optimal
            return _FAR, corral, lam, xx <= band2
        if j in corral or len(corral) == len(x) + 1:  # not for an affinely independent corral
            return _STUCK, corral, lam, False
        corral, lam = [*corral, j], [*lam, 0.0]
        for _ in range(len(corral) + 1):
            mu = _affine(ys, corral)
            if mu is None:
                return _STUCK, corral, lam, False
            if all(v > 0.0 for v in mu):
                lam = mu
                break
            theta, drop = 1.0, -1
            for k, (a, b) in enumerate(zip(lam, mu, strict=True)):
                if b <= 0.0:
                    t = a / (a - b) if a - b > 0.0 else 0.0
                    if t < theta:
                        theta, drop = t, k
            lam = [a + theta * (b - a) for a, b in zip(lam, mu, strict=True)]
            keep = [k for k in range(len(corral)) if k != drop and lam[k] > 0.0]
            corral, lam = [corral[k] for k in keep], [lam[k] for k in keep]
        else:
            return _STUCK, corral, lam, False
        x = [0.0] * len(x)
        for a, i in zip(lam, corral, strict=True):
            x = [x[t] + a * ys[i][t] for t in range(len(x))]
        xx = _dot(x, x)
    return _STUCK, corral, lam, False


def _shares(
    corral: list[int], lam: list[float], n2: list[float], tol2: float, band2: float
) -> tuple[list[int], bool]:
    """The corral members whose share ``λ_i |y_i|`` exceeds ``tol`` (in corral order), and
    whether a share fell in the band."""
    kept, unsure = [], False
    for k, a in zip(corral, lam, strict=True):
        share = a * a * n2[k]
        if share > tol2:
            kept.append(k)
            unsure = unsure or share <= band2
    return kept, unsure


def _circuit(
    ys: list[Vec], n2: list[float], members: list[int], dim: int, tol2: float, band2: float
) -> tuple[list[int], bool]:
    """A circuit inside the nearly positively dependent *members*: while dropping one
    member leaves a dependent set, the near positive dependence inside that set.
    Returns ``(members, unsure)``; unsure if a dependent remainder has none."""
    unsure = False
    while True:
        dependent = False
        for i in members:
            rest = [k for k in members if k != i]
            basis: list[Vec] = []
            unsure = _extend(basis, [ys[k] for k in rest], dim, tol2, band2) or unsure
            if len(basis) == len(rest):
                continue
            dependent = True
            sub = [n2[k] for k in rest]
            status, corral, lam, _ = _wolfe([ys[k] for k in rest], sub, tol2, band2)
            if status != _NEAR:
                unsure = unsure or status == _STUCK
                continue
            kept, u = _shares(corral, lam, sub, tol2, band2)
            unsure = unsure or u or not kept
            if kept:
                members = [rest[k] for k in kept]
                break
        else:
            return members, unsure or dependent


def _closed(
    vectors: list[Vec], dim: int, seed: list[bool], tol2: float, band2: float
) -> tuple[list[bool], int, bool]:
    """Closed vectors by rounds (module text); returns ``(closed, rank of closed, unsure)``."""
    closed = list(seed)
    basis: list[Vec] = []
    seeds = [v for v, c in zip(vectors, closed, strict=True) if c]
    unsure = _extend(basis, seeds, dim, tol2, band2)
    while True:
        idx = [i for i, c in enumerate(closed) if not c]
        ys = [_project(vectors[i], basis) for i in idx]
        n2 = [_dot(y, y) for y in ys]
        rest = []
        for i, y, d in zip(idx, ys, n2, strict=True):
            if d <= tol2:
                closed[i] = True
            else:
                rest.append((i, y, d))
        if not rest:
            return closed, len(basis), unsure
        ys, n2 = [y for _, y, _ in rest], [d for _, _, d in rest]
        status, corral, lam, band = _wolfe(ys, n2, tol2, band2)
        if status == _FAR:
            return closed, len(basis), unsure or band
        if status == _STUCK:
            return closed, len(basis), True
        new, u = _shares(corral, lam, n2, tol2, band2)
        if not new:
            return closed, len(basis), True
        new, u2 = _circuit(ys, n2, new, dim, tol2, band2)
        unsure = unsure or u or u2
        for k in new:
            closed[rest[k][0]] = True
        unsure = _extend(basis, [ys[k] for k in new], dim, tol2, band2) or unsure


def decide_configuration(
    points: Sequence[Sequence[float]], normals: Sequence[Sequence[float]], tol: float
) -> FloatDecision:
    """The tolerant decision of one configuration of present contacts (module text).

    ``tol`` must be positive (``tol = 0`` is decided exactly elsewhere).

    >>> d = decide_configuration([(0.0, 0.0, 0.0), (3.0, 0.0, 0.0)],
    ...                          [(0.0, 0.0, 1.0), (1e-12, 0.0, 1.0)], 1e-7)
    >>> d.signature, d.undecided
    ((2, 0, 1, 0), False)
    """
    rows, units = unit_plucker_rows(points, normals)
    tol2, band2 = tol * tol, (SPATIAL_BAND * tol) ** 2
    rank_rows: list[Vec] = []
    rank_units: list[Vec] = []
    unsure = _extend(rank_rows, rows, 6, tol2, band2)
    unsure = _extend(rank_units, units, 3, tol2, band2) or unsure
    none = [False] * len(rows)
    closed, lin, u1 = none, 0, False
    if len(rank_rows) < len(rows):  # independent rows have no dependence: none is closed
        closed, lin, u1 = _closed(rows, 6, none, tol2, band2)
    closed_t, lin_t, u2 = none, 0, False
    if len(rank_units) < len(units) or any(closed):
        closed_t, lin_t, u2 = _closed(units, 3, closed, tol2, band2)
    sig = (len(rank_rows), lin, len(rank_units), lin_t)
    return FloatDecision(sig, tuple(closed), tuple(closed_t), unsure or u1 or u2)
