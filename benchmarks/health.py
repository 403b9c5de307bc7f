"""Is a world's state sane? Shared by the soak and fuzz scripts and the robustness tests."""

from __future__ import annotations

import numpy as np

from vehicles.world import World


def non_finite(world: World) -> list[str]:
    """Names of the state arrays holding NaN or an infinity (empty when all is finite)."""
    arrays = {
        "position": world.bodies.position,
        "angle": world.bodies.angle,
        "velocity": world.bodies.velocity,
        "angular_velocity": world.bodies.angular_velocity,
        "sensor values": world.sensors.values,
        "sensor directions": world.sensors.directions,
        "effector values": world.effectors.values,
        "colours": world.shapes.rgb,
    }
    for k, group in enumerate(world.evaluator.groups):
        arrays[f"group {k} outputs"] = group.outputs
        arrays[f"group {k} inputs"] = group.inputs
        for n, state in enumerate(group.states):
            if state is not None:
                arrays[f"group {k} node {n} state"] = state
    return [name for name, a in arrays.items() if not np.all(np.isfinite(np.asarray(a, float)))]


def outside(world: World) -> int:
    """How many moving bodies have their centre outside the world's rectangle."""
    width, height = world.spec.size
    p = world.bodies.position
    if not len(p):
        return 0
    out = (p[:, 0] < 0) | (p[:, 0] > width) | (p[:, 1] < 0) | (p[:, 1] > height)
    return int(np.count_nonzero(out))
