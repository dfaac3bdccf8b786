"""Quaternion algebra on arrays (w, x, y, z), for the motion measurements and the video's event search."""

from __future__ import annotations

import numpy as np

CONJ = np.array([1.0, -1.0, -1.0, -1.0])
"""Multiply a quaternion by this to conjugate it (the inverse of a unit quaternion)."""


def quat_rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vectors (axis * angle, rad) of unit quaternions ``(n, 4)`` (w, x, y, z), angles in [0, pi]."""
    q = np.where(q[:, :1] < 0.0, -q, q)
    v = q[:, 1:]
    norm = np.linalg.norm(v, axis=1)
    angle = 2.0 * np.arctan2(norm, q[:, 0])
    scale = np.where(norm > 1e-12, angle / np.maximum(norm, 1e-300), 2.0)
    return v * scale[:, None]


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of quaternion arrays ``(n, 4)``."""
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=1,
    )
