"""What the active object panel says of an object, line by line, live, and which part an
entry of its menus names.

Shared by the play screen and the replay player (the same words for the same world).
"""

from __future__ import annotations

import math

import numpy as np

from vehicles.level.schema import EffectorSpec, SensorSpec
from vehicles.world.world import World

CONTROL_WORDS = {"behaviour": "behavioural", "free": "off (a free body)"}


def describe(world: World, name: str) -> list[str]:
    """An object's blueprint and network, control, pose (world frame; heading in degrees,
    -180 to 180), velocities, qualities and every sensor and effector value; empty for a name
    the world does not have."""
    if name not in world.by_name:
        return []
    obj = world.by_name[name]
    (x, y), heading = world.pose(name)
    heading = (heading + 180.0) % 360.0 - 180.0
    lines = []
    if obj.blueprint:
        lines.append(f"blueprint: {obj.blueprint}, network: {obj.network_key}")
    if obj.moves:
        control = CONTROL_WORDS.get(obj.control, f"keyframes ({len(obj.keyframes)})")
        lines.append(f"mass: {obj.mass:g}; control: {control}")
    lines.append(f"position: {x:.1f}, {y:.1f}")
    lines.append(f"heading: {heading:.1f} deg")
    if obj.moves:
        now = world.readout()
        v = now.velocity[obj.body_index]
        spin = math.degrees(now.angular_velocity[obj.body_index])
        lines.append(f"velocity: {v[0]:.1f}, {v[1]:.1f} ({np.hypot(*v):.1f}/s)")
        lines.append(f"angular velocity: {spin:.1f} deg/s")
    tags = ", ".join(f"{k}={v:g}" for k, v in obj.tags.items())
    lines.append(f"qualities: {obj.colour}" + (f", {tags}" if tags else ""))
    if obj.sensors:
        lines.append("sensors:")
        lines += [f"    {k}: {v:.3f}" for k, v in world.sensor_values(name).items()]
    if obj.effectors:
        lines.append("effectors:")
        lines += [f"    {k}: {v:.3f}" for k, v in world.effector_values(name).items()]
    return lines


def part_spec(world: World, name: str | None, part: str) -> SensorSpec | EffectorSpec | None:
    """The sensor or effector a ``sensor:NAME`` / ``effector:NAME`` entry names, of the object
    ``name``; None when there is none."""
    if name is None or ":" not in part or name not in world.by_name:
        return None
    obj = world.by_name[name]
    kind, _, part_name = part.partition(":")
    specs = obj.sensors if kind == "sensor" else obj.effectors
    return next((s for s in specs if s.name == part_name), None)
