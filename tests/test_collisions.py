"""Collision response through pymunk (paper 2.4): inelastic, elastic, counted, no tunnelling."""

import numpy as np
import pytest

from benchmarks.scenes import crowd_level
from tests.conftest import make_world, vehicle
from vehicles.world import World

BALL = {"shape": {"circle": 10}, "mass": 1.0}


def coasting(collision="inelastic", obstacles=(), **world):
    """A body coasting at 100 units/s toward the right wall (newtonian, no damping)."""
    w = make_world(
        world={"dynamics": "newtonian", "linear_damping": 0.0, "collision": collision, **world},
        obstacles=list(obstacles),
        blueprints={"ball": BALL},
        vehicles=[vehicle("v", "ball", (900, 500))],
    )
    w.by_name["v"].pm_body.velocity = (100.0, 0.0)  # initial condition for the test
    w.bodies.read()
    return w


def run_until_contact(w, steps=200):
    for _ in range(steps):
        w.step()
        if w.collisions.events:
            w.step(3)
            return w.bodies.velocity[0].copy()
    raise AssertionError("no contact")


def test_inelastic_contact_removes_the_velocity_into_the_wall():
    w = coasting("inelastic")
    v = run_until_contact(w)
    assert v[0] == pytest.approx(0.0, abs=1e-6)
    assert w.collisions.total == 1


def test_elastic_contact_reverses_and_scales_it():
    w = coasting("elastic", restitution=0.8)
    v = run_until_contact(w)
    assert v[0] == pytest.approx(-80.0, rel=0.01)


def test_an_object_can_override_the_level_response():
    soft = {
        "name": "pad",
        "shape": {"box": [20, 200]},
        "position": [960, 500],
        "collision": "inelastic",
    }
    w = coasting("elastic", obstacles=[soft], restitution=1.0)
    v = run_until_contact(w)
    assert v[0] == pytest.approx(0.0, abs=1e-6)
    assert w.by_name["v"].pm_body.position.x < 960 - 10  # stopped at the pad, short of the wall
    assert w.collisions.total == 1  # the pad, once: it never bounced back to hit it again


def test_collisions_are_counted_once_per_contact():
    w = coasting("elastic", restitution=1.0)
    w.step(1500)  # 30 s at 100 units/s: hits at x = 990 after 0.9 s, then every 9.8 s
    assert w.collisions.total == 3


def test_nothing_tunnels_through_a_thin_obstacle_or_a_wall_at_the_top_speed():
    # The checks allow at most 0.5 * (10 + 5) = 7.5 units per step: 375 units/s at 0.02 s.
    thin = {"name": "sheet", "shape": {"box": [10, 900]}, "position": [700, 500]}
    racer = {
        "shape": {"circle": 10},
        "effectors": [{"name": "m", "position": [0, 0], "direction": 0, "limit": 1e6}],
        "network": {
            "nodes": [{"id": "go", "type": "transfer", "points": [[0, 1e5]]}],
            "connections": [{"from": "go", "to": "m"}],
        },
    }
    for collision in ("inelastic", "elastic"):
        w = make_world(
            world={"max_speed": 375, "collision": collision, "restitution": 1.0},
            obstacles=[thin],
            blueprints={"racer": racer},
            vehicles=[vehicle("v", "racer", (300, 500), 0), vehicle("u", "racer", (900, 300), 0)],
        )
        for _ in range(300):
            w.step()
            assert w.pose("v")[0][0] < 700 - 5, collision  # stays left of the sheet
            assert w.pose("u")[0][0] < 1000, collision  # stays inside the right wall
        assert w.collisions.total >= 2


def _touching_by_pymunk(w):
    """Each moving body's shape is in a contact with a solid shape, by pymunk's own arbiters."""
    touching = np.zeros(len(w.moving), dtype=bool)
    for o in w.moving:
        found: list = []
        o.pm_body.each_arbiter(lambda arbiter, found=found: found.append(arbiter.shapes))
        touching[o.body_index] = any(not (a.sensor or b.sensor) for a, b in found)
    return touching


def test_the_bodies_touching_something_follow_pymunks_contacts_as_objects_come_and_go():
    w = World(crowd_level(150, seed=3))
    checked = 0
    for step in range(120):
        w.step()
        if step == 40:  # take out a body that is in a contact, then add one
            touching = [o for o in w.moving if w.collisions.body_contacts[o.body_index] > 0]
            w.remove_object(touching[0].name)
        assert np.array_equal(w.collisions.body_contacts > 0, _touching_by_pymunk(w))
        checked += int((w.collisions.body_contacts > 0).sum())
    assert checked > 0  # the crowd did touch


def test_a_body_passes_through_a_region_with_no_collision_and_no_contact():
    w = make_world(
        world={"dynamics": "newtonian", "linear_damping": 0.0},
        regions=[{"name": "pool", "shape": {"circle": 30}, "position": [950, 500]}],
        blueprints={"ball": BALL},
        vehicles=[vehicle("v", "ball", (900, 500))],
    )
    w.by_name["v"].pm_body.velocity = (100.0, 0.0)
    w.bodies.read()
    overlapped = 0
    while w.bodies.position[0][0] < 975:  # the wall's contact begins at x = 990
        w.step()
        overlapped += abs(w.bodies.position[0][0] - 950) < 40
        assert w.collisions.total == 0
        assert w.collisions.body_contacts[0] == 0
        assert w.bodies.velocity[0][0] == pytest.approx(100.0)
    assert overlapped > 10
    w.step(100)
    assert w.collisions.total == 1  # the wall
