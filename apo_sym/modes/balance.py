"""Quasi-static force balance of contact modes under Coulomb friction, decided exactly.

A mode is *balanced* for an external wrench ``w`` and a friction coefficient ``μ``
when contact forces consistent with the mode cancel ``w``:
``Σ_i F_i + w = 0`` (wrenches), where

* a separating contact carries no force;
* a sticking contact's force lies in its linearised friction cone
  ``FC_i = cone{n_i + μ g : g a vertex of P_i}``, with ``P_i`` the polygon of the
  ``2K`` tangent directions ``±ρ_j d_ij`` (the contact's sliding planes, scaled to
  the length of the normal: ``ρ_j = |n_i| / |d_ij|``);
* a sliding contact's force is ``λ (n_i + μ g)`` with ``λ ≥ 0`` and ``g`` in the face
  of ``P_i`` that dissipates most for *some* slip direction of the mode: the union,
  over the slip velocities ``v`` whose signs on the tangent lines are the mode's,
  of ``argmin_{g ∈ P_i} g · v`` (one vertex or one edge of ``P_i``; for ``K = 1``,
  planar, it is ``−μ t``: the force opposes the slip).

Contact rows are the wrenches of the contact forces (``(n, p × n)``, planar
``(nx, ny, px ny − py nx)``), tangent rows those of the tangent directions, so
everything is built from the mode set's own rows.  The decision is one exact LP
(``cdd.gmp``) per mode, and each balanced mode comes with contact forces that are
checked to cancel ``w`` exactly.  It is exact for rational data when each ``ρ_j``
is rational (planar contacts; sliding planes ``u1``, ``u2`` of a normal with a zero
coordinate and rational length); otherwise ``ρ_j`` is the simplest rational within
a relative :data:`~apo_sym.modes.tangents.TANGENT_ANGLE_TOLERANCE` (the linearised
cone is an approximation anyway), and the decision is exact for that cone.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from typing import Any

import cdd
import cdd.gmp

from apo_sym.errors import InvalidInputError, VerificationError
from apo_sym.exact import as_rational
from apo_sym.linalg import dot
from apo_sym.modes.matrix import simplest_rational
from apo_sym.modes.modeset import Mode, ModeSet
from apo_sym.modes.tangents import TANGENT_ANGLE_TOLERANCE

__all__ = ["Balance", "balanced_modes", "force_balance"]

Vec = tuple[Fraction, ...]


@dataclass(frozen=True)
class Balance:
    """A balanced mode and contact forces that cancel the external wrench.

    Attributes
    ----------
    mode
        The mode.
    forces
        Per contact, the wrench of its contact force (zeros for a separating one).
    """

    mode: Mode
    forces: tuple[Vec, ...]


def balanced_modes(
    modes: ModeSet, wrench: Sequence[Any], mu: Any, *, limit: int | None = None
) -> list[Balance]:
    """The modes of *modes* in quasi-static balance with the external *wrench*, friction *mu*.

    Parameters
    ----------
    modes
        Modes of :func:`~apo_sym.modes.contact_modes` (planar or spatial point
        contacts of one body; with friction for sliding modes).
    wrench
        The external wrench on the body, ``(fx, fy, τ)`` planar or ``(fx, fy, fz, τx,
        τy, τz)`` spatial (``τ`` about the origin), exact numbers.
    mu
        The friction coefficient, an exact number ``≥ 0``.
    limit
        Stop after this many balanced modes (a positive int; ``None``: all of them).

    Returns
    -------
    list of Balance
        In the order of *modes*.

    Examples
    --------
    A box on two table vertices under gravity at its centre ``(1/2, 1/2)``: only
    sticking balances it.  Pushed sideways at its centre by half its weight, it
    sticks when ``μ > 1/2``, and at ``μ = 1/2`` exactly it may also slide along the
    push (``+t``):

    >>> from fractions import Fraction as F
    >>> from apo_sym.modes import contact_modes
    >>> box = contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True)
    >>> gravity = (0, -1, F(-1, 2))                   # (fx, fy, τ about the origin)
    >>> [b.mode.string for b in balanced_modes(box, gravity, F(1, 2))]
    ['0000']
    >>> pushed = (F(1, 2), -1, F(-3, 4))
    >>> [[b.mode.string for b in balanced_modes(box, pushed, mu)] for mu in (F(1, 3), F(1, 2), 1)]
    [[], ['0000', '00++'], ['0000']]
    """
    w, mu_q = _check(modes, wrench, mu)
    if limit is not None and (
        isinstance(limit, bool) or not isinstance(limit, numbers.Integral) or limit < 1
    ):
        raise InvalidInputError(f"limit must be a positive int or None, got {limit!r}")
    out: list[Balance] = []
    hopeless: dict[str, bool] = {}  # per kept set: not even all-sticking balances
    for mode in modes:
        if mode.contacts not in hopeless:
            sticking = Mode(mode.contacts, _sticking(mode, modes.k), (), 0)
            hopeless[mode.contacts] = _forces(modes, sticking, w, mu_q) is None
        if hopeless[mode.contacts]:
            continue
        forces = _forces(modes, mode, w, mu_q)
        if forces is not None:
            out.append(Balance(mode, forces))
            if limit is not None and len(out) >= limit:
                break
    return out


def force_balance(modes: ModeSet, mode: Mode, wrench: Sequence[Any], mu: Any) -> Balance | None:
    """Contact forces balancing *wrench* in *mode* (friction *mu*), or ``None``.

    >>> from apo_sym.modes import contact_modes
    >>> box = contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True)
    >>> force_balance(box, box.find("00++"), (0, -1, 0), 0) is None   # slides, no push
    False
    """
    w, mu_q = _check(modes, wrench, mu)
    _check_member(modes, mode)
    forces = _forces(modes, mode, w, mu_q)
    return None if forces is None else Balance(mode, forces)


def _check(modes: ModeSet, wrench: Sequence[Any], mu: Any) -> tuple[Vec, Fraction]:
    if not isinstance(modes, ModeSet):
        raise InvalidInputError(f"modes must be a ModeSet, got {type(modes).__name__}")
    d = modes.twist_dim
    if d not in (3, 6):
        raise InvalidInputError(
            f"force balance needs the modes of one planar or spatial body "
            f"(twists of 3 or 6), got {d}"
        )
    if isinstance(wrench, (str, bytes)) or not isinstance(wrench, Sequence) or len(wrench) != d:
        raise InvalidInputError(f"wrench must be {d} exact numbers, got {wrench!r}")
    w = tuple(as_rational(v, "wrench") for v in wrench)
    mu_q = as_rational(mu, "mu")
    if mu_q < 0:
        raise InvalidInputError(f"mu must be >= 0, got {mu}")
    return w, mu_q


def _check_member(modes: ModeSet, mode: Any) -> None:
    """*mode* must be one of *modes* (its forces are indexed by their contacts and rows)."""
    if not isinstance(mode, Mode):
        raise InvalidInputError(f"mode must be a Mode of the set, got {type(mode).__name__}")
    try:
        member = modes.find(mode.string) == mode
    except InvalidInputError:
        member = False
    if not member:
        raise InvalidInputError(f"mode {mode.string!r} is not one of this set's modes")


def _sticking(mode: Mode, k: int) -> tuple[tuple[int, ...], ...]:
    return tuple((0,) * k if c == "0" else () for c in mode.contacts)


def _forces(modes: ModeSet, mode: Mode, w: Vec, mu: Fraction) -> tuple[Vec, ...] | None:
    """Exact contact force wrenches of *mode* cancelling *w*, or None (one exact LP)."""
    sign = -1 if modes.feasible == "le" else 1
    k = modes.k
    generators: list[tuple[int, Vec]] = []  # (contact, wrench of a unit-normal generator)
    for i, (c, signs) in enumerate(zip(mode.contacts, mode.tangents, strict=True)):
        if c != "0":
            continue
        r = tuple(sign * v for v in modes.rows[i])
        tangents = [tuple(modes.tangent_rows[i * k + j]) for j in range(k)]
        for g in _generators(r, tuple(tangents), tuple(signs) if signs else (0,) * k, mu):
            generators.append((i, g))
    d = len(w)
    if not generators:
        return None if any(w) else tuple((Fraction(0),) * d for _ in mode.contacts)
    # variables c_g >= 0 with Σ c_g W_g = −w
    m = len(generators)
    rows = [[0] + [int(j == g) for j in range(m)] for g in range(m)]
    eq = [[w[a]] + [g[a] for _, g in generators] for a in range(d)]
    array = rows + eq
    mat = cdd.gmp.matrix_from_array(
        array,
        lin_set=range(m, m + d),
        rep_type=cdd.RepType.INEQUALITY,
        obj_type=cdd.LPObjType.MAX,
        obj_func=[0] * (m + 1),
    )
    lp = cdd.gmp.linprog_from_matrix(mat)
    cdd.gmp.linprog_solve(lp)
    if lp.status != cdd.LPStatusType.OPTIMAL:
        return None
    weights = [Fraction(v) for v in lp.primal_solution]
    forces = [[Fraction(0)] * d for _ in mode.contacts]
    for (i, g), c in zip(generators, weights, strict=True):
        if c < 0:
            raise VerificationError("the balance LP returned a negative weight")
        forces[i] = [a + c * b for a, b in zip(forces[i], g, strict=True)]
    total = [sum(f[a] for f in forces) + w[a] for a in range(d)]
    if any(total):
        raise VerificationError(f"contact forces do not cancel the wrench: residual {total}")
    return tuple(tuple(f) for f in forces)


@cache
def _generators(
    r: Vec, tangents: tuple[Vec, ...], signs: tuple[int, ...], mu: Fraction
) -> list[Vec]:
    """Wrenches ``r + μ g`` for the vertices ``g`` of the polygon face the signs allow."""
    force_dim = 2 if len(r) == 3 else 3
    n = r[:force_dim]
    if not tangents:  # frictionless: the normal force only
        return [r]
    scaled = [tuple(_ratio(n, t[:force_dim]) * v for v in t) for t in tangents]
    vertices = [*scaled, *(tuple(-v for v in t) for t in scaled)]
    if any(signs):
        face = _face(n, [t[:force_dim] for t in tangents], signs, [v[:force_dim] for v in vertices])
        vertices = [vertices[i] for i in face]
    return [tuple(a + mu * b for a, b in zip(r, g, strict=True)) for g in vertices]


def _ratio(n: Vec, d: Vec) -> Fraction:
    """``|n| / |d|``: exact when rational, else the simplest rational within the tolerance."""
    q = dot(n, n) / dot(d, d)
    a, b = q.numerator, q.denominator
    ra, rb = math.isqrt(a), math.isqrt(b)
    if ra * ra == a and rb * rb == b:
        return Fraction(ra, rb)
    eps = Fraction(TANGENT_ANGLE_TOLERANCE)
    guess = Fraction(math.sqrt(a / b))
    lo, hi = guess * (1 - eps / 2), guess * (1 + eps / 2)
    if not (lo * lo <= q <= hi * hi):  # the float root is far better than this
        raise InvalidInputError(f"cannot bound |n| / |d| for the tangent {d}")
    return simplest_rational(lo, hi)


def _face(n: Vec, lines: list[Vec], signs: tuple[int, ...], vertices: list[Vec]) -> list[int]:
    """Indices of the polygon vertices that dissipate most for some slip of the given signs.

    Vertex ``u`` qualifies when some ``v`` (in the tangent plane, with
    ``sign(d_j · v) = signs_j``) has ``(u' − u) · v ≥ 0`` for every vertex ``u'``:
    one exact LP each.
    """
    out = []
    for a, u in enumerate(vertices):
        others = [tuple(x - y for x, y in zip(o, u, strict=True)) for o in vertices]
        if _slip_exists(n, lines, signs, others):
            out.append(a)
    if not out:
        raise VerificationError("no face of the friction polygon dissipates for this slip")
    return out


def _slip_exists(n: Vec, lines: list[Vec], signs: tuple[int, ...], weak: list[Vec]) -> bool:
    """Is there ``v ⊥ n`` with ``sign(d_j · v) = signs_j`` and ``w · v ≥ 0`` for all *weak*?"""
    dim = len(n)
    # variables (v, s): maximise s with s_j d_j · v >= s (s_j != 0), d_j · v = 0 (s_j = 0)
    rows, lin = [], []
    for d, s in zip(lines, signs, strict=True):
        if s:
            rows.append([0, *(s * x for x in d), -1])
        else:
            lin.append(len(rows))
            rows.append([0, *d, 0])
    lin.append(len(rows))
    rows.append([0, *n, 0])
    rows += [[0, *w, 0] for w in weak]
    rows.append([1, *([0] * dim), -1])  # s <= 1
    mat = cdd.gmp.matrix_from_array(
        rows,
        lin_set=lin,
        rep_type=cdd.RepType.INEQUALITY,
        obj_type=cdd.LPObjType.MAX,
        obj_func=[0, *([0] * dim), 1],
    )
    lp = cdd.gmp.linprog_from_matrix(mat)
    cdd.gmp.linprog_solve(lp)
    return lp.status == cdd.LPStatusType.OPTIMAL and lp.obj_value > 0
