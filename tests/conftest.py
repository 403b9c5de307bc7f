"""Test setup: no window and no sound, and small helpers to build worlds from dicts."""

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import tempfile

# Autosaves go to a scratch folder, never the user's data folder.
os.environ["VEHICLES_DATA_DIR"] = tempfile.mkdtemp(prefix="vehicles-test-data-")

import copy
from pathlib import Path

import pytest

from vehicles.level.io import level_from_data
from vehicles.world import World

ROOT = Path(__file__).resolve().parent.parent
LEVELS = ROOT / "levels"
DATA = Path(__file__).resolve().parent / "data"

BASE_LEVEL = {
    "format": "vehicles-level",
    "version": 1,
    "world": {"size": [1000, 1000], "time_step": 0.02, "max_speed": 400},
}

TWO_MOTORS = [
    {"name": "left_motor", "position": [-8, 7], "direction": 0, "gain": 1, "limit": 1000},
    {"name": "right_motor", "position": [-8, -7], "direction": 0, "gain": 1, "limit": 1000},
]


def make_level(**tables):
    """A level dict from the base plus the given top-level tables (deep-merged for world)."""
    data = copy.deepcopy(BASE_LEVEL)
    world = tables.pop("world", {})
    data["world"].update(world)
    data.update(copy.deepcopy(tables))
    return level_from_data(data, "<test>")


def make_world(seed=None, **tables):
    return World(make_level(**tables), seed=seed)


def vehicle(name, blueprint, position, heading=0.0, **extra):
    return {
        "name": name,
        "blueprint": blueprint,
        "position": list(position),
        "heading": heading,
        **extra,
    }


@pytest.fixture
def app():
    """The game's window at 1280x720 on the test's display, closed after the test (a test
    file that needs another size or set-up defines its own)."""
    import pygame

    from vehicles.frontend.app import App

    application = App((1280, 720))
    yield application
    application.screen.close()
    pygame.quit()


@pytest.fixture(autouse=True)
def no_preparing_worker(monkeypatch):
    """A window a test opens never starts the first run's worker: a level a test opens is
    open at once, its kernels compiled (once) in the test's own process, as a run does."""
    monkeypatch.setattr("vehicles.frontend.preparing.start_preparation", lambda: None)


@pytest.fixture(autouse=True)
def own_data_folder(tmp_path, monkeypatch):
    """Each test keeps its autosaves in a folder of its own."""
    monkeypatch.setenv("VEHICLES_DATA_DIR", str(tmp_path / "data"))
