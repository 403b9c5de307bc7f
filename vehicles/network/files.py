"""Network files: one network on its own, in the same form as a level's network table.

Format ``vehicles-network`` version 1::

    format = "vehicles-network"
    version = 1
    nodes = [ { id = "love", type = "love" } ]
    connections = [ { from = "left_eye", to = "love.in0" } ]
    layout = { left_eye = [0, 0] }   # where the editor draws sensors and effectors (optional)

Loading checks the file against the blueprint the network is for, like a level, and reports
problems with the file and the path inside it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Literal

import tomli_w
from pydantic import ValidationError

from vehicles.atomic import write_atomic
from vehicles.errors import InputError
from vehicles.network.model import Network
from vehicles.network.ports import PortMap
from vehicles.network.registry import NodeType, problems_from_validation
from vehicles.reading import load_toml
from vehicles.schema_types import Version1

NETWORK_FORMAT = "vehicles-network"


class NetworkFile(Network):
    format: Literal["vehicles-network"]
    version: Version1


def save_network(network: Network, path: str | Path) -> None:
    data = {
        "format": NETWORK_FORMAT,
        "version": 1,
        **network.model_dump(mode="json", by_alias=True, exclude_none=True),
    }
    write_atomic(path, tomli_w.dumps(data))


def load_network(
    path: str | Path,
    sensors: Iterable[str],
    effectors: Iterable[str],
    registry: Mapping[str, NodeType],
) -> Network:
    """Read a network file and check it fits the given sensors and effectors.

    Raises:
        InputError: naming the file, the path inside it and what was expected.
    """
    source = str(path)
    data = load_toml(path)
    try:
        parsed = NetworkFile.model_validate(data)
    except ValidationError as exc:
        raise InputError(source, problems_from_validation(exc)) from None
    network = Network.model_validate(
        parsed.model_dump(mode="json", by_alias=True, exclude={"format", "version"})
    )
    problems = PortMap(network, list(sensors), list(effectors), registry).problems
    if problems:
        raise InputError(source, problems)
    return network


__all__ = ["NetworkFile", "load_network", "save_network"]
