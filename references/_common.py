"""Helpers shared by the MuJoCo-free references: argument checks, the planar rotation, a convex hull, a cumulative
trapezoid.

One copy of each, so that every reference refuses a bad argument in the same words and the geometry the quasi-static
contact models rest on (the hull the body tips about, the rotation that places it) is the same code in all of them.
Numpy and the standard library only.
"""

from __future__ import annotations

import math

import numpy as np


# ------------------------------------------------------------------------------------------------------- checks
def is_number(value) -> bool:
    """A real scalar (Python or numpy), not a bool: ``True`` passed for a length is a mistake, not 1 m (numpy's bool
    is no ``np.integer``, Python's is an ``int``)."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


def check_positive(name: str, value) -> float:
    """``value`` as a float if it is a finite number > 0, else ``ValueError`` naming ``name``."""
    if not (is_number(value) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name}={value!r} must be a finite positive number")
    return float(value)


def check_nonnegative(name: str, value) -> float:
    """``value`` as a float if it is a finite number >= 0, else ``ValueError`` naming ``name``."""
    if not (is_number(value) and math.isfinite(value) and value >= 0):
        raise ValueError(f"{name}={value!r} must be a finite number >= 0")
    return float(value)


def check_int(name: str, value, lo: int) -> int:
    """``value`` if it is an integer (not a bool) >= ``lo``, else ``ValueError`` naming ``name``."""
    if not (isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= lo):
        raise ValueError(f"{name}={value!r} must be an integer >= {lo}")
    return int(value)


def check_direction(direction) -> int:
    """The wave's direction, +1 (tail -> head) or -1 (head -> tail), else ``ValueError``."""
    # bools compare equal to 1 (``np.True_ in (1, -1)``), so they are refused by type
    if isinstance(direction, (bool, np.bool_)) or direction not in (1, -1):
        raise ValueError(f"direction={direction!r} must be +1 (wave tail -> head) or -1 (head -> tail)")
    return int(direction)


# ----------------------------------------------------------------------------------------------------- geometry
def rotation_2d(angle: float) -> np.ndarray:
    """Counter-clockwise rotation by ``angle`` (rad) in the plane, the (2, 2) matrix."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def convex_hull_ccw(points: np.ndarray, tol: float) -> np.ndarray:
    """Indices of the strict convex hull of ``points`` (n, 2), counter-clockwise from the lowest-x point (Andrew's
    monotone chain).  A point whose cross product with a hull edge is ``<= tol`` (m^2) lies on that edge and is
    dropped, so the hull has no collinear vertices for the tipping models to pivot on; one or two points are their own
    hull."""
    order = np.lexsort((points[:, 1], points[:, 0]))
    if order.size <= 2:
        return order

    def cross(o, a, b):
        return ((points[a, 0] - points[o, 0]) * (points[b, 1] - points[o, 1])
                - (points[a, 1] - points[o, 1]) * (points[b, 0] - points[o, 0]))

    lower: list[int] = []
    for i in order:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], i) <= tol:
            lower.pop()
        lower.append(int(i))
    upper: list[int] = []
    for i in order[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], i) <= tol:
            upper.pop()
        upper.append(int(i))
    return np.array(lower[:-1] + upper[:-1])


# -------------------------------------------------------------------------------------------------- quadrature
def cumtrapz(y: np.ndarray, ds: float) -> np.ndarray:
    """Cumulative trapezoidal integral along the last axis with spacing ``ds``, starting at 0."""
    out = np.zeros_like(y)
    out[..., 1:] = np.cumsum(0.5 * ds * (y[..., 1:] + y[..., :-1]), axis=-1)
    return out
