"""The world as it stands, written back as a level: for saving a sandbox or an edited level.

Moving objects keep their current poses and colours; vehicles whose network is no longer the one
their blueprint's other vehicles share get it as a private network; blueprints take the network
their vehicles share. Velocities, signals and node states are not part of a level file.
"""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING

from vehicles.level.schema import LevelSpec

if TYPE_CHECKING:
    from vehicles.world.world import World


def level_of(world: World) -> LevelSpec:
    level = world.level
    shared = {}
    for name, blueprint in level.blueprints.items():
        networks = Counter(
            id(world.network_of(o.name)) for o in world.moving if o.blueprint == name
        )
        if networks:
            most = networks.most_common(1)[0][0]
            owner = next(o for o in world.moving if id(world.network_of(o.name)) == most)
            shared[name] = world.network_of(owner.name)
        else:
            shared[name] = blueprint.network
    blueprints = {
        name: bp.model_copy(update={"network": shared[name]})
        for name, bp in level.blueprints.items()
    }
    props = []
    for prop in level.props:
        (x, y), heading = world.pose(prop.name)
        props.append(
            prop.model_copy(
                update={
                    "position": (x, y),
                    "heading": heading,
                    "colour": world.by_name[prop.name].colour,
                }
            )
        )
    vehicles = []
    for spec in level.vehicles:
        obj = world.by_name[spec.name]
        (x, y), heading = world.pose(spec.name)
        network = world.network_of(spec.name)
        colour = obj.colour if obj.colour != blueprints[spec.blueprint].colour else None
        vehicles.append(
            spec.model_copy(
                update={
                    "position": (x, y),
                    "heading": heading,
                    "colour": colour,
                    "network": None if network is shared[spec.blueprint] else network,
                }
            )
        )
    return level.model_copy(
        update={"blueprints": blueprints, "props": tuple(props), "vehicles": tuple(vehicles)}
    )
