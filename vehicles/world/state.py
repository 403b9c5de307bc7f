"""What a world holds, declared once for the parts of :class:`~vehicles.world.world.World` that
share it (:mod:`.rows`, :mod:`.changes`); the world itself sets every attribute.

Attributes are world frame and world units, times seconds of simulated time, as everywhere in
the world.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pymunk

if TYPE_CHECKING:
    from vehicles.level.schema import LevelSpec, WorldSpec
    from vehicles.network.evaluator import Evaluator
    from vehicles.network.model import Network
    from vehicles.sensing.bank import SensorBank
    from vehicles.sensing.shapes import ShapeTable
    from vehicles.world.bodies import BodyIO
    from vehicles.world.collisions import CollisionLog, ContactResponse
    from vehicles.world.dynamics import Dynamics
    from vehicles.world.effectors import EffectorBank
    from vehicles.world.goal import GoalMonitor
    from vehicles.world.objects import WorldObject


class WorldState:
    """The world's state: the level, its objects and every array over them."""

    level: LevelSpec
    origin: LevelSpec
    spec: WorldSpec
    seed: int
    rng: np.random.Generator
    space: pymunk.Space
    objects: list[WorldObject]
    by_name: dict[str, WorldObject]
    moving: list[WorldObject]
    networks: dict[str, Network]
    fork_blueprints: dict[str, str]
    collisions: CollisionLog
    contact_response: ContactResponse
    evaluator: Evaluator
    goal: GoalMonitor | None
    shapes: ShapeTable
    sensors: SensorBank
    effectors: EffectorBank
    dynamics: Dynamics
    bodies: BodyIO
    solid_names: set[str]
    revision: int
    journal: list[tuple[int, dict]]
    step_count: int
    present_offset: float
    _time_offset: float
    _vehicle_names: set[str]
    _may_keyframe: list[WorldObject]

    @property
    def time(self) -> float:
        """Simulated time, seconds (the world's)."""
        raise NotImplementedError

    @property
    def keyframed(self) -> list[WorldObject]:
        """The moving objects under keyframe control (the world's)."""
        raise NotImplementedError

    def _observe(self) -> None:
        """Read the bodies' state into the arrays (the world's)."""
        raise NotImplementedError

    def _sense_now(self) -> None:
        """Read every sensor where the bodies are now (the world's)."""
        raise NotImplementedError

    def _enter(self, obj: WorldObject) -> None:
        """Splice a built object into the arrays (:mod:`.rows`)."""
        raise NotImplementedError

    def _leave(self, obj: WorldObject) -> None:
        """Splice an object out of the arrays (:mod:`.rows`)."""
        raise NotImplementedError
