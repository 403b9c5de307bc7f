"""The world: a pymunk space, its objects, effectors, dynamics, collisions and goal."""

from vehicles.world.world import World

__all__ = ["World"]
