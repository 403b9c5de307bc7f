"""Commands: every change a player (or a script) makes to a running world, as plain data.

The front end turns input into these and hands them to a :class:`Session`; nothing else
changes a world while it runs. Each command names its targets, checks itself against the world
as it is (a bad value or a missing target is refused with a reason and changes nothing),
changes the world in place and returns the commands that undo it. Commands round-trip to
plain data (:func:`command_to_data`, :func:`command_from_data`) so runs can be recorded,
scripted (:mod:`vehicles.commands.files`) and replayed.
"""

from vehicles.commands.base import Command, CommandError, command_from_data, command_to_data
from vehicles.commands.keyframes import SetControl, SetKeyframes, SetPresent
from vehicles.commands.networks import AssignNetwork, EditNetwork, Fork, SetNetwork
from vehicles.commands.objects import AddObject, Move, RemoveObject, SetBehaviour, SetColour
from vehicles.commands.parts import Retime, SetEffector, SetSensor
from vehicles.commands.session import Session
from vehicles.network.edits import Replace

__all__ = [
    "AddObject",
    "AssignNetwork",
    "Command",
    "CommandError",
    "EditNetwork",
    "Fork",
    "Move",
    "RemoveObject",
    "Replace",
    "Retime",
    "Session",
    "SetBehaviour",
    "SetColour",
    "SetControl",
    "SetEffector",
    "SetKeyframes",
    "SetNetwork",
    "SetPresent",
    "SetSensor",
    "command_from_data",
    "command_to_data",
]
