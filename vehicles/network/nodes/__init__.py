"""The node types shipped with Vehicles (paper 2.3), gathered into :data:`NODE_TYPES`."""

from vehicles.network.nodes.arbitrate import Arbitrate
from vehicles.network.nodes.avoid import Avoid
from vehicles.network.nodes.chance import RandomPulse
from vehicles.network.nodes.history import History
from vehicles.network.nodes.logic import And, Not, Or
from vehicles.network.nodes.steering import Hate, Love
from vehicles.network.nodes.transfer import TransferFunction
from vehicles.network.registry import Registry

#: Every node type by the name written in files.
NODE_TYPES = Registry(
    [
        TransferFunction(),
        Love(),
        Hate(),
        Avoid(),
        Arbitrate(),
        And(),
        Or(),
        Not(),
        RandomPulse(),
        History(),
    ]
)

__all__ = ["NODE_TYPES"]
