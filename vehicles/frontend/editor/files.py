"""Network files the editor saves and loads: the same form as a level's network, in the
``networks`` folder of the player's data folder unless a path names another place."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import pygame
import pygame_gui
from pygame_gui.elements import UITextEntryLine
from pygame_gui.windows import UIFileDialog

from vehicles.autosave import data_folder, in_folder
from vehicles.errors import InputError
from vehicles.frontend.widgets import file_dialog
from vehicles.network.files import load_network, save_network
from vehicles.network.model import Network
from vehicles.network.registry import NodeType

NETWORKS_FOLDER = "networks"  # in the user's data folder: where network files go


class FileError(Exception):
    """A network file could not be saved or loaded; the message says why."""


def default_path(vehicle: str) -> str:
    """Where a vehicle's network is saved unless the player names another file."""
    return str(data_folder(NETWORKS_FOLDER) / f"{vehicle}.toml")


def named(typed: str) -> Path:
    """The network file a path typed names; a bare name is in the networks folder."""
    return in_folder(data_folder(NETWORKS_FOLDER), typed)


def save(network: Network, typed: str) -> Path:
    """Save a network in the file ``typed`` names (its folder made); returns its path."""
    path = named(typed)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        save_network(network, path)
    except OSError as exc:
        raise FileError(f"cannot save {path}: {exc.strerror}") from None
    return path


def load(
    typed: str,
    sensors: Sequence[str],
    effectors: Sequence[str],
    registry: Mapping[str, NodeType],
) -> tuple[Network, Path]:
    """The network in the file ``typed`` names, checked against a vehicle's parts."""
    path = named(typed)
    try:
        return load_network(path, sensors, effectors, registry), path
    except InputError as exc:
        raise FileError(exc.first_line) from None


@dataclass(frozen=True)
class FileTarget:
    """The network a file is saved from and loaded into, and how the editor is told.

    Attributes:
        network: the network now.
        sensors: the vehicle's sensor names, in order (a loaded file is checked against them).
        effectors: the vehicle's effector names, in order.
        registry: the node types.
        replace: put a loaded network in place (one undoable edit).
        say: tell the player what happened.
        refuse: tell the player why something was refused.
    """

    network: Callable[[], Network]
    sensors: Sequence[str]
    effectors: Sequence[str]
    registry: Mapping[str, NodeType]
    replace: Callable[[Network], None]
    say: Callable[[str], None]
    refuse: Callable[[str], None]


class NetworkFiles:
    """Save, Load and "..." (a file dialog) for the path typed in an entry.

    Args:
        manager: the UI manager (for the file dialog).
        path: the entry holding the file's path.
        target: what is saved and loaded.
    """

    def __init__(
        self, manager: pygame_gui.UIManager, path: UITextEntryLine, target: FileTarget
    ) -> None:
        self.manager = manager
        self.path = path
        self.target = target
        self.file_dialog: UIFileDialog | None = None

    def save(self) -> None:
        try:
            path = save(self.target.network(), self.path.get_text())
        except FileError as exc:
            self.target.refuse(str(exc))
            return
        self.path.set_text(str(path))
        self.target.say(f"Saved the network as {path}")

    def load(self) -> None:
        t = self.target
        try:
            network, path = load(self.path.get_text(), t.sensors, t.effectors, t.registry)
        except FileError as exc:
            t.refuse(str(exc))
            return
        t.replace(network)
        t.say(f"Loaded {path}")

    def choose(self) -> None:
        initial = named(self.path.get_text())
        window = self.manager.window_resolution
        self.file_dialog = file_dialog(self.manager, window, "A network file", initial)

    def handle(self, event: pygame.event.Event) -> bool:
        """A path picked in the file dialog; True when the event was that."""
        if event.type == pygame_gui.UI_FILE_DIALOG_PATH_PICKED and (
            event.ui_element is self.file_dialog
        ):
            self.path.set_text(event.text)
            self.target.say(f"Save and Load use {event.text}")
            return True
        return False

    def kill(self) -> None:
        if self.file_dialog is not None:
            self.file_dialog.kill()
