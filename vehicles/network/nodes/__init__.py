"""The node types shipped with Vehicles, gathered into :data:`NODE_TYPES`."""

from vehicles.network.nodes.transfer import TransferFunction
from vehicles.network.registry import Registry

#: Every node type by the name written in files.
NODE_TYPES = Registry([TransferFunction()])

__all__ = ["NODE_TYPES"]
