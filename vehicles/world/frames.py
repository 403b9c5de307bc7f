"""Body frame to world frame, for many points on many bodies at once.

A body-frame point ``(x, y)`` (world units; x forward along the body's heading, y to its left)
on a body at world position ``p`` with heading ``a`` (radians, counter-clockwise from the world
x axis) lies at ``p + R(a) (x, y)`` in the world frame, and a body-frame direction ``d``
(radians) points along ``a + d``.
"""

from __future__ import annotations

import numpy as np


def body_to_world(
    position: np.ndarray, angle: np.ndarray, body: np.ndarray, local: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """World positions of body-frame points, and the headings of the bodies they are on.

    Args:
        position: ``(B, 2)`` world-frame body centres.
        angle: ``(B,)`` body headings, radians.
        body: ``(P,)`` the body each point is on.
        local: ``(P, 2)`` the points in their body's frame.

    Returns:
        ``(P, 2)`` world-frame points and ``(P,)`` their bodies' headings, radians.
    """
    a = angle[body]
    c, s = np.cos(a), np.sin(a)
    lx, ly = local[:, 0], local[:, 1]
    origin = position[body] + np.stack((c * lx - s * ly, s * lx + c * ly), axis=1)
    return origin, a
