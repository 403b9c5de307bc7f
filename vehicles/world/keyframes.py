"""Keyframe control (paper 3): an object follows stored poses instead of its network.

"Behaviorally generated animation can be stored as keyframes for replay": a keyframe is a
world-frame position and a heading (degrees) at a time of the world's *present time* (the
simulated clock, shifted when the player sets the present time). Between keyframes the pose is
interpolated linearly, the heading the short way round; before the first and after the last,
the object holds that keyframe's pose.

The world drives such an object as a kinematic pymunk body: each step its velocity is set so
that the step ends exactly on the interpolated pose, so it pushes what it meets, is never
pushed back, and sensors see it like any body.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence

from vehicles.level.schema import KeyframeSpec

Pose = tuple[float, float, float]  # x, y (world units), heading (degrees)


def turn_degrees(start: float, end: float) -> float:
    """The signed turn from heading ``start`` to ``end`` the short way, degrees in [-180, 180)."""
    return (end - start + 180.0) % 360.0 - 180.0


def pose_at(keyframes: Sequence[KeyframeSpec], time: float) -> Pose:
    """The interpolated pose at ``time`` (seconds of present time).

    Args:
        keyframes: at least one, in increasing time.
        time: present time, seconds.
    """
    times = [k.time for k in keyframes]
    after = bisect.bisect_right(times, time)
    if after == 0:
        first = keyframes[0]
        return (*first.position, first.heading)
    if after == len(keyframes):
        last = keyframes[-1]
        return (*last.position, last.heading)
    a, b = keyframes[after - 1], keyframes[after]
    u = (time - a.time) / (b.time - a.time)
    x = a.position[0] + (b.position[0] - a.position[0]) * u
    y = a.position[1] + (b.position[1] - a.position[1]) * u
    return x, y, a.heading + turn_degrees(a.heading, b.heading) * u


def drive(
    now: tuple[float, float], angle: float, target: Pose, dt: float
) -> tuple[tuple[float, float], float]:
    """Velocity (world units/s) and angular velocity (radians/s) that take a body from its pose
    now (``angle`` in radians) to ``target`` in ``dt`` seconds."""
    x, y, heading = target
    turn = math.radians(turn_degrees(math.degrees(angle), heading))
    return ((x - now[0]) / dt, (y - now[1]) / dt), turn / dt


def keyframed_times(keyframes: Sequence[KeyframeSpec]) -> list[float]:
    """The times an object has keyframes at (where the present time can be set)."""
    return [k.time for k in keyframes]
