"""What a sensor saw: every object in its sector, with its distance, bearing and reading.

The sensor read (:mod:`vehicles.sensing.kernels`) keeps only each sensor's reading and
direction, so a step costs nothing for this; :func:`sightings` answers on request, for a few
sensors. It calls the same compiled read on *probe* sensors: for every pair of a sensor and a
shape it could sense, two copies of the sensor in a channel of their own that matches that shape
alone (with the match the sensor's own channel gives it), one reading as the sensor does and one
reading the plain distance (a distance sensor of scale 1). Each probe therefore computes exactly
the arithmetic the sensor's own read did for that shape, and an object is seen when its probe
reads anything (the probes read NaN when nothing is seen). The object a nearest-mode sensor
reports is the nearest seen (ties to the lower shape row), as in the read; an average-mode
sensor's reading is the mean of every object's, in shape-row order.

Cost: one compiled call over ``2 x sensors x shapes`` probes (a few hundred for a vehicle in a
campaign level, well under a millisecond), made only when asked.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vehicles.sensing import kernels
from vehicles.sensing.bank import SensorBank, plain
from vehicles.sensing.kernels import DISTANCE

PROBES_PER_PAIR = 2  # a probe reading as the sensor does, and one reading the distance
UNSEEN = math.nan  # what a probe reads when its shape is not seen


@dataclass(frozen=True)
class Sighting:
    """One object a sensor saw at its last read.

    Attributes:
        shape: the object's row in the world's shape table.
        name: the object's name.
        distance: from the sensor to the nearest point of the object in its sector, world
            units (at least the sensor's minimum range; 0 when the sensor is inside it).
        reading: what the sensor reads of this object alone.
        direction: unit vector from the sensor toward that point, body frame (0, 0 when the
            sensor sits at the object's centre).
        bearing: the direction's angle from the sensor's axis, degrees, counter-clockwise.
        point: the point seen, world frame, world units.
    """

    shape: int
    name: str
    distance: float
    reading: float
    direction: tuple[float, float]
    bearing: float
    point: tuple[float, float]


@dataclass(frozen=True)
class SensorSight:
    """What one sensor saw at its last read.

    Attributes:
        row: the sensor's row in the bank.
        seen: every object in its sector, nearest first (ties: lower shape row first).
        reported: the object whose reading a nearest-mode sensor gave (the first seen); None
            for an average-mode sensor (its reading is the mean over ``seen``) or when it saw
            nothing.
    """

    row: int
    seen: tuple[Sighting, ...]
    reported: Sighting | None


def sightings(
    bank: SensorBank,
    rows: Sequence[int],
    body_position: np.ndarray,
    body_angle: np.ndarray,
    names: Sequence[str],
) -> list[SensorSight]:
    """What the sensors ``rows`` of ``bank`` see from the bodies' poses given (the poses of
    their last read, for what that read saw: a world between steps).

    Args:
        bank: the world's sensor bank.
        rows: the sensors asked about (a vehicle's, say).
        body_position: ``(B, 2)`` world-frame body centres.
        body_angle: ``(B,)`` body headings, radians.
        names: the object name of every row of the bank's shape table.
    """
    shapes = bank.shapes
    match = bank.matches()
    pairs = [
        (i, j)
        for i in rows
        for j in range(len(shapes.kind))
        if match[bank.channel[i], j] > 0 and shapes.body[j] != bank.body[i]
    ]
    if not pairs:
        return [SensorSight(i, (), None) for i in rows]
    sensor = np.array([i for i, _ in pairs], dtype=np.intp)
    shape = np.array([j for _, j in pairs], dtype=np.intp)
    count = len(pairs) * PROBES_PER_PAIR
    params = np.repeat(bank.params[sensor], PROBES_PER_PAIR, axis=0)
    ints = np.repeat(bank.ints[sensor], PROBES_PER_PAIR, axis=0)
    measuring = slice(1, None, PROBES_PER_PAIR)  # the distance probes
    params[measuring, kernels.SCALE_MIN] = params[measuring, kernels.SCALE_MAX] = 1.0
    ints[measuring, kernels.KIND] = DISTANCE
    ints[:, kernels.AVERAGE] = 0
    params[:, kernels.EMPTY_VALUE] = UNSEEN
    probe_match = np.zeros((len(pairs), len(shapes.kind)))
    probe_match[np.arange(len(pairs)), shape] = match[bank.channel[sensor], shape]
    values = np.empty(count)
    directions = np.empty((count, 2))
    position = np.empty((count, 2))  # the sensors' positions, world frame
    width, height = bank.world_size
    kernels.read_sensors(
        np.ascontiguousarray(params),
        np.ascontiguousarray(ints),
        np.arange(count, dtype=np.int64),
        np.arange(0, count + 1, PROBES_PER_PAIR, dtype=np.int64),
        plain(body_position),
        plain(body_angle),
        plain(shapes.centre),
        plain(shapes.radius),
        plain(shapes.vertices),
        bank.shape_ints,
        probe_match,
        float(width),
        float(height),
        1,
        values,
        directions,
        position,
        np.empty(count),
    )
    found: dict[int, list[Sighting]] = {i: [] for i in rows}
    for k, (i, j) in enumerate(pairs):
        reading, distance = values[2 * k], values[2 * k + 1]
        if math.isnan(distance):
            continue
        dx, dy = float(directions[2 * k, 0]), float(directions[2 * k, 1])
        heading = float(body_angle[bank.body[i]])
        c, s = math.cos(heading), math.sin(heading)
        wx, wy = c * dx - s * dy, s * dx + c * dy  # the direction, world frame
        bearing = 0.0
        if dx or dy:
            bearing = _wrapped(math.degrees(math.atan2(dy, dx) - float(bank.orientation[i])))
        found[i].append(
            Sighting(
                shape=j,
                name=names[j],
                distance=float(distance),
                reading=float(reading),
                direction=(dx, dy),
                bearing=bearing,
                point=(
                    float(position[2 * k, 0]) + distance * wx,
                    float(position[2 * k, 1]) + distance * wy,
                ),
            )
        )
    out = []
    for i in rows:
        seen = tuple(sorted(found[i], key=lambda s: (s.distance, s.shape)))
        nearest = seen[0] if seen and not bank.average[i] else None
        out.append(SensorSight(i, seen, nearest))
    return out


def _wrapped(degrees: float) -> float:
    """An angle in (-180, 180] degrees."""
    turned = math.fmod(degrees, 360.0)
    if turned > 180.0:
        turned -= 360.0
    elif turned <= -180.0:
        turned += 360.0
    return turned
