"""Exact vector helpers for building test configurations (independent of apo_sym.core.cone)."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

Vec = tuple[Fraction, ...]


def vec(*xs) -> Vec:
    return tuple(Fraction(x) for x in xs)


def dot(a: Sequence, b: Sequence) -> Fraction:
    return sum((Fraction(x) * y for x, y in zip(a, b, strict=True)), Fraction(0))


def cross(a: Sequence, b: Sequence) -> Vec:
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def add(*vs: Sequence) -> Vec:
    return tuple(sum(xs, Fraction(0)) for xs in zip(*vs, strict=True))


def scale(k, v: Sequence) -> Vec:
    return tuple(Fraction(k) * x for x in v)


def neg(v: Sequence) -> Vec:
    return scale(-1, v)


def det3(a: Sequence, b: Sequence, c: Sequence) -> Fraction:
    return dot(a, cross(b, c))


def cross2(a: Sequence, b: Sequence) -> Fraction:
    return a[0] * b[1] - a[1] * b[0]


def contact_from_row(row: Sequence, offset=0) -> tuple[Vec, Vec]:
    """A contact ``(point, normal)`` whose row is *row*; *offset* slides the point along n.

    The point ``c (b, −a) / |n|²`` has moment ``p × n = c``; moving along ``n``
    keeps the moment.
    """
    a, b, c = (Fraction(x) for x in row)
    norm2 = a * a + b * b
    if norm2 == 0:
        raise ValueError("row has a zero normal part: no contact realises it")
    k = Fraction(offset)
    point = (c * b / norm2 + k * a, -c * a / norm2 + k * b)
    return point, (a, b)


def rational_rotation(t) -> tuple[Fraction, Fraction]:
    """(cos, sin) of an exact rational rotation, from the tangent half-angle t."""
    t = Fraction(t)
    return (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)


def move_contact(contact, cos_sin, shift, mirror=False):
    """Apply ``x ↦ R x + shift`` (R a rotation, optionally after the mirror y ↦ −y)."""
    (px, py), (nx, ny) = contact
    if mirror:
        py, ny = -py, -ny
    c, s = cos_sin

    def rot(x, y):
        return (c * x - s * y, s * x + c * y)

    p = rot(px, py)
    return (p[0] + shift[0], p[1] + shift[1]), rot(nx, ny)
