"""Braitenberg's vehicles 2a, 2b, 3a and 3b, checked from their traces."""

import math

import numpy as np
import pytest

from tests.conftest import LEVELS
from vehicles.level import load_level
from vehicles.run.service import Run
from vehicles.run.trace import TraceRecorder
from vehicles.world import World


def trace(name, steps):
    path = str(LEVELS / f"braitenberg-{name}.toml")
    world = World(load_level(path))
    recorder = TraceRecorder(world, path)
    summary = Run.going_on(world, observers=[recorder.observe]).finish(steps)
    data = recorder.finish(summary.as_dict())
    light = next(r for r in world.level.regions if r.name == "light")
    return data, np.array(light.position), light.shape.circle


def path_of(data):
    rows = [s["objects"]["vehicle"] for s in data["steps"]]
    position = np.array([r["position"] for r in rows])
    heading = np.array([r["heading"] for r in rows])
    speed = np.array([math.hypot(*r["velocity"]) for r in rows])
    return position, heading, speed


def off_axis(position, heading, light):
    """Degrees between each heading and the direction to the light."""
    to_light = np.degrees(np.arctan2(light[1] - position[:, 1], light[0] - position[:, 0]))
    return np.abs((to_light - heading + 180) % 360 - 180)


def test_2a_fear_turns_away_from_a_light_off_its_axis():
    data, light, _ = trace("2a", 500)
    position, heading, _ = path_of(data)
    angle = off_axis(position, heading, light)
    assert angle[0] == pytest.approx(32, abs=2)  # starts with the light 32 degrees to its left
    assert angle[-1] > 90  # ends with its back to the light
    assert heading[-1] < heading[0] - 45  # it turned right, away from the light on its left


def test_2a_fear_speeds_off_slower_as_the_light_fades_and_ends_in_the_far_corner():
    data, light, _ = trace("2a", 3000)
    position, _, speed = path_of(data)
    distance = np.linalg.norm(position - light, axis=1)
    travelled = np.linalg.norm(np.diff(position, axis=0), axis=1)
    assert distance[500] > distance[0] + 150  # sped off
    assert travelled[:500].sum() > 250  # and kept going, not stopping after a few units
    assert speed[50] > speed[150] > speed[400] > 0  # slower as the light behind grows faint
    corners = np.array([[0.0, 0.0], [800.0, 0.0], [0.0, 600.0], [800.0, 600.0]])
    far_corner = corners[np.argmax(np.linalg.norm(corners - light, axis=1))]
    assert np.linalg.norm(position[-1] - far_corner) < 50  # cowering in the farthest corner


def test_2b_aggression_turns_toward_the_light_and_reaches_it():
    data, light, radius = trace("2b", 1500)
    position, heading, _ = path_of(data)
    angle = off_axis(position, heading, light)
    assert data["outcome"]["goal"] == "met"
    assert angle[50] < angle[0] / 2  # turned toward it
    distance = np.linalg.norm(position - light, axis=1)
    assert distance[-1] < radius
    assert np.all(np.diff(distance) <= 1e-6)  # it never backs off


def test_3a_love_approaches_and_comes_to_rest_facing_the_light():
    data, light, _ = trace("3a", 3000)
    position, heading, speed = path_of(data)
    distance = np.linalg.norm(position - light, axis=1)
    assert distance[-1] < distance[0] / 2
    assert speed[-1] < 0.05 * speed[:100].max()  # at rest, or nearly
    assert off_axis(position, heading, light)[-1] < 5  # facing it
    assert np.all(np.diff(speed[200:]) <= 1e-6)  # slowing all the way in


def test_3b_explorer_approaches_slows_near_the_light_then_moves_away():
    data, light, _ = trace("3b", 1500)
    position, _, speed = path_of(data)
    distance = np.linalg.norm(position - light, axis=1)
    closest = int(np.argmin(distance))
    assert distance[closest] < distance[0] - 250  # approached
    assert speed[closest] < 0.7 * speed[1]  # slower near the light than far from it
    assert distance[-1] > distance[closest] + 150  # and then went away
    assert distance[closest + 100] > distance[closest]
