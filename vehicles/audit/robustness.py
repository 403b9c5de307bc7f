"""How robust the reference is: the same network from moved starts, and under other seeds.

- :data:`POSES` starts: every vehicle moved by up to :data:`MAX_SHIFT` world units (uniformly
  over a disc) and turned by up to :data:`MAX_TURN` degrees, each start drawn from
  ``(seed, POSE_STREAM, k)``;
- where the level has chance (a node that draws from the world's generator, in any network
  the level runs once the reference is applied), :data:`SEEDS` world seeds drawn from
  ``(seed, SEED_STREAM)``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from vehicles.level.schema import LevelSpec
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType

POSES = 10  # moved starts
MAX_SHIFT = 5.0  # world units a vehicle's start moves, at most
MAX_TURN = 5.0  # degrees a vehicle's start heading turns, at most
SEEDS = 10  # other world seeds, where the level has chance
POSE_STREAM, SEED_STREAM = 1, 2  # generator streams of the audit's seed
MAX_SEED = 2**31 - 1


def moved_starts(level: LevelSpec, seed: int) -> list[tuple[str, LevelSpec]]:
    """:data:`POSES` copies of the level with every vehicle's start moved and turned."""
    starts = []
    for k in range(POSES):
        rng = np.random.default_rng([seed, POSE_STREAM, k])
        vehicles = []
        for vehicle in level.vehicles:
            distance = MAX_SHIFT * math.sqrt(float(rng.random()))
            bearing = float(rng.uniform(0.0, 2.0 * math.pi))
            turn = float(rng.uniform(-MAX_TURN, MAX_TURN))
            x, y = vehicle.position
            position = (x + distance * math.cos(bearing), y + distance * math.sin(bearing))
            heading = vehicle.heading + turn
            vehicles.append(vehicle.model_copy(update={"position": position, "heading": heading}))
        starts.append((f"start {k + 1}", level.model_copy(update={"vehicles": tuple(vehicles)})))
    return starts


def other_seeds(
    level: LevelSpec, seed: int, registry: Mapping[str, NodeType] = NODE_TYPES
) -> list[int]:
    """:data:`SEEDS` world seeds when the level has chance, else none."""
    if not has_chance(level, registry):
        return []
    rng = np.random.default_rng([seed, SEED_STREAM])
    return [int(s) for s in rng.integers(0, MAX_SEED, SEEDS)]


def has_chance(level: LevelSpec, registry: Mapping[str, NodeType] = NODE_TYPES) -> bool:
    """Whether any network the level runs has a node that draws random numbers."""
    networks: list[Network] = [b.network for b in level.blueprints.values()]
    networks += [f.network for f in level.forks.values()]
    networks += [v.network for v in level.vehicles if v.network is not None]
    networks += [p.network for p in level.props]
    return any(
        registry[n.type].draws for network in networks for n in network.nodes if n.type in registry
    )
