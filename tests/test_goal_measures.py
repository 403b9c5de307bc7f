"""What the goal monitor measures for a result card: when the goal was decided, and how many
times the counted vehicles touched a solid, with ``max_collisions`` failing at one too many."""

import pytest

from tests.conftest import TWO_MOTORS, make_world, vehicle
from vehicles.world.collisions import CollisionEvent

SPEED = 40.0  # world units per second: the motors' constant push, first-order dynamics


def _driver_world(home_x=200.0, **goal):
    """A vehicle driving straight (+x) at SPEED from x = 100 toward a rock whose face is at
    x = 290, and a home region of radius 30 centred at ``home_x``; goal settings as given."""
    blueprint = {
        "shape": {"circle": 10},
        "effectors": TWO_MOTORS,
        "network": {
            "nodes": [{"id": "go", "type": "transfer", "points": [[0, SPEED / 2]]}],
            "connections": [
                {"from": "go", "to": "left_motor"},
                {"from": "go", "to": "right_motor"},
            ],
        },
    }
    return make_world(
        blueprints={"car": blueprint},
        vehicles=[vehicle("car1", "car", (100, 500))],
        obstacles=[{"name": "rock", "shape": {"box": [20, 200]}, "position": [300, 500]}],
        regions=[{"name": "home", "shape": {"circle": 30}, "position": [home_x, 500]}],
        goal={"region": "home", **goal},
    )


def test_the_goal_is_decided_at_the_time_the_vehicle_enters_the_region():
    world = _driver_world(time_limit=10)
    while world.goal_status.state == "running":
        world.step()
    status = world.goal_status
    assert status.state == "met"
    # the centre enters the circle of radius 30 around x = 200 after 70 units
    assert abs(status.time - 70 / SPEED) < 3 * world.spec.time_step
    assert status.collisions == 0


def test_touching_a_solid_fails_a_goal_without_collisions_when_it_happens():
    world = _driver_world(home_x=450.0, allow_collisions=False, time_limit=20)
    while world.goal_status.state == "running":
        world.step()
    status = world.goal_status
    assert (status.state, status.reason) == ("failed", "car1 collided with rock")
    assert status.collisions == 1
    # the car's edge meets the rock's face after (290 - 10) - 100 = 180 units
    assert abs(status.time - 180 / SPEED) < 3 * world.spec.time_step


def test_max_collisions_fails_at_one_collision_too_many():
    world = _driver_world(max_collisions=1)
    monitor = world.goal
    hit = [CollisionEvent(1, "car1", "rock")]
    args = (world.shapes, world.bodies.position)
    assert monitor.update(*args, 0.02, hit, world.solid_names).state == "running"
    assert monitor.status.collisions == 1
    failed = monitor.update(*args, 0.04, hit, world.solid_names)
    assert failed.state == "failed"
    assert failed.reason == "car1 collided with rock (collision 2, 1 allowed)"
    assert (failed.time, failed.collisions) == (0.04, 2)


def test_only_the_counted_vehicles_collisions_with_solids_count():
    world = _driver_world(max_collisions=0)
    monitor = world.goal
    others = [CollisionEvent(1, "rock", "stranger"), CollisionEvent(1, "car1", "home")]
    status = monitor.update(world.shapes, world.bodies.position, 0.02, others, world.solid_names)
    assert (status.state, status.collisions) == ("running", 0)


@pytest.mark.parametrize("cars", [3, 10])  # plain Python and numpy
def test_a_vehicle_is_tested_against_the_region_whenever_it_could_be_in_it(cars):
    """The monitor skips the exact region test only for centres outside the region's bounding
    circle: never for one inside the region, on its edge or at a corner."""
    import numpy as np

    world = make_world(
        blueprints={"car": {"shape": {"circle": 10}, "effectors": TWO_MOTORS}},
        vehicles=[vehicle(f"car{i}", "car", (100 + 30 * i, 100)) for i in range(cars)],
        regions=[
            {"name": "home", "shape": {"box": [80, 40]}, "position": [500, 500], "heading": 30}
        ],
        goal={"region": "home"},
    )
    monitor, shapes = world.goal, world.shapes
    rng = np.random.default_rng(5)
    corners = shapes.vertices[monitor.region_row]
    for trial in range(400):
        position = world.bodies.position.copy()
        k = trial % 4
        if trial % 3 == 0:  # at a corner, nudged by rounding or a little more
            position[monitor.bodies] = corners[k] + rng.normal(0, 1e-9 * 10 ** (trial % 7), 2)
        else:
            position[monitor.bodies] = rng.uniform(440, 560, (len(monitor.bodies), 2))
        inside = (monitor.distances(shapes, position) <= 0.0).any()
        assert monitor._near(shapes, position) or not inside
