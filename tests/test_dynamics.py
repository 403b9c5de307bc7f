"""Effectors and the two dynamics laws (paper 2.2)."""

import math

import numpy as np
import pytest

from tests.conftest import make_world, vehicle


def constant_drive(left, right, **motor):
    """A blueprint whose two rear motors get constant inputs ``left`` and ``right``."""
    motors = [
        {"name": "left_motor", "position": [-8, 7], "direction": 0, **motor},
        {"name": "right_motor", "position": [-8, -7], "direction": 0, **motor},
    ]
    return {
        "shape": {"circle": 10},
        "mass": 2.0,
        "effectors": motors,
        "network": {
            "nodes": [
                {"id": "l", "type": "transfer", "points": [[0, left]]},
                {"id": "r", "type": "transfer", "points": [[0, right]]},
            ],
            "connections": [{"from": "l", "to": "left_motor"}, {"from": "r", "to": "right_motor"}],
        },
    }


def one(blueprint, heading=0.0, position=(500, 500), **world):
    return make_world(
        world=world,
        blueprints={"bp": blueprint},
        vehicles=[vehicle("v", "bp", position, heading)],
    )


def velocity(world):
    i = world.by_name["v"].body_index
    return world.bodies.velocity[i].copy(), float(world.bodies.angular_velocity[i])


def test_first_order_velocity_is_force_over_mass_along_the_heading():
    w = one(constant_drive(50, 50), heading=30)
    w.step()
    v, spin = velocity(w)
    speed = 100 / 2.0  # two motors of 50 on a body of mass 2
    assert v == pytest.approx(
        [speed * math.cos(math.radians(30)), speed * math.sin(math.radians(30))]
    )
    assert spin == pytest.approx(0.0, abs=1e-9)
    w.step(5)
    assert velocity(w)[0] == pytest.approx(v)  # no acceleration: v = F / m every step


def test_first_order_spin_is_torque_over_moment_and_stops_with_the_motors():
    bp = constant_drive(0, 30)
    w = one(bp)
    w.step()
    moment = 2.0 * 10**2 / 2  # solid disc, from the shape
    assert velocity(w)[1] == pytest.approx(-8 * 0 + 7 * 30 / moment)  # tau = p x F
    given = one({**bp, "moment": 300.0})
    given.step()
    assert velocity(given)[1] == pytest.approx(7 * 30 / 300.0)
    w.set_network("v", w.network_of("v").model_copy(update={"connections": ()}))
    w.step()
    v, spin = velocity(w)
    assert np.abs(v).max() < 1e-9 and abs(spin) < 1e-9


def test_newtonian_forces_accelerate_toward_a_damped_terminal_speed_and_coast_down():
    w = one(constant_drive(20, 20), dynamics="newtonian", linear_damping=0.5, position=(100, 500))
    w.step()
    early = velocity(w)[0][0]
    w.step(400)
    terminal = 40 / 2.0 / 0.5  # F / (m c)
    assert early < 0.1 * terminal
    assert velocity(w)[0][0] == pytest.approx(terminal, rel=0.02)
    w.set_network("v", w.network_of("v").model_copy(update={"connections": ()}))
    w.step()
    start = velocity(w)[0][0]
    w.step(50)  # one second
    assert velocity(w)[0][0] == pytest.approx(start * math.exp(-0.5), rel=0.01)


def test_motor_values_are_clamped_to_the_limit_and_negative_values_pull():
    w = one(constant_drive(50, -50, gain=10, limit=100))
    w.step()
    assert w.effector_values("v") == {"left_motor": 100.0, "right_motor": -100.0}
    v, spin = velocity(w)
    assert np.abs(v).max() < 1e-9  # push and pull cancel
    assert spin < 0  # the left motor pushes forward, the right pulls back: a right turn


def test_speed_is_held_to_the_level_maximum():
    w = one(constant_drive(1000, 1000), max_speed=150)
    w.step()
    assert np.hypot(*velocity(w)[0]) == pytest.approx(150.0)


def test_a_colour_effector_changes_a_quality_another_vehicle_senses():
    changer = {
        "shape": {"circle": 10},
        "colour": "#000000",
        "effectors": [{"name": "skin", "kind": "colour", "colours": ["#000000", "#ff0000"]}],
        "network": {
            "nodes": [{"id": "blush", "type": "transfer", "points": [[0, 0.5]]}],
            "connections": [{"from": "blush", "to": "skin"}],
        },
    }
    watcher = {
        "shape": {"circle": 10},
        "sensors": [
            {
                "name": "red",
                "kind": "quality",
                "range": [0, 500],
                "filter": {"colour": "#800000", "tolerance": 0.1},
            }
        ],
    }
    w = make_world(
        blueprints={"changer": changer, "watcher": watcher},
        vehicles=[vehicle("c", "changer", (600, 500)), vehicle("w", "watcher", (400, 500))],
    )
    assert w.sensor_values("w")["red"] == 0.0
    w.step(2)
    assert w.by_name["c"].colour == "#800000"
    match = 1 - (128 / 255 - 0.5) / math.sqrt(3) / 0.1  # #800000 against the blend 0.5 red
    # the watcher's sensor sits at its centre, 190 from the changer's edge
    assert w.sensor_values("w")["red"] == pytest.approx((1 - 190 / 500) * match)


def test_a_prop_with_a_constant_effector_cycles_without_sensors():
    cube = {
        "name": "cube",
        "shape": {"box": [30, 30]},
        "position": [500, 300],
        "mass": 1.0,
        "effectors": [
            {"name": "push", "position": [0, 0], "direction": 0, "gain": 1},
            {"name": "turn", "position": [0, 10], "direction": 180, "gain": 1},
        ],
        "network": {
            "nodes": [{"id": "run", "type": "transfer", "points": [[0, 60]]}],
            "connections": [
                {"from": "run", "to": "push"},
                {"from": "run", "to": "turn", "scale": 0.05},
            ],
        },
    }
    w = make_world(props=[cube])
    start = np.array(w.pose("cube")[0])
    positions = []
    for _ in range(60):
        w.step(25)
        positions.append(w.pose("cube")[0])
    positions = np.array(positions)
    centre = positions.mean(axis=0)
    radii = np.linalg.norm(positions - centre, axis=1)
    assert np.linalg.norm(positions - start, axis=1).max() > 50  # it moves
    assert radii.std() < 0.05 * radii.mean()  # round and round a circle


def _held_reference(vx, vy, spin, max_speed, max_spin):
    """The speed rule computed the plain way: the length (C's hypot, as numpy's and the
    kernels'; Python's own math.hypot rounds differently) of every velocity."""
    speed = np.hypot(vx, vy)
    if speed > max_speed:
        scale = max_speed / speed
        vx, vy = vx * scale, vy * scale
    return vx, vy, min(max(spin, -max_spin), max_spin)


@pytest.mark.parametrize("law", ["first_order", "newtonian"])
def test_velocities_are_held_to_the_top_speed_exactly_as_the_plain_rule_holds_them(law):
    from vehicles.level.schema import WorldSpec
    from vehicles.world.dynamics import Dynamics

    rng = np.random.default_rng(7)
    count = 4000
    spec = WorldSpec.model_validate(
        {"size": [1000, 1000], "dynamics": law, "max_speed": 200.0, "linear_damping": 0.5}
    )
    mass, moment = rng.uniform(0.5, 3, count), rng.uniform(5, 50, count)
    d = Dynamics(spec, mass, moment)
    # speeds a few rounding steps either side of the top speed, and far from it
    ulps = rng.integers(-8, 9, count)
    speed = np.where(
        rng.random(count) < 0.5, 200.0 * (1 + ulps * 2.0**-52), rng.uniform(0, 400, count)
    )
    heading = rng.uniform(-7, 7, count)
    push = np.column_stack((speed * mass, np.zeros(count)))  # body frame: straight ahead
    turn = rng.normal(0, 100, count)
    old = rng.normal(0, 150, (count, 2))
    spin_before = rng.normal(0, 3, count)
    d.contact_velocity = rng.normal(0, 1, (count, 2)) * (rng.random((count, 1)) < 0.3)
    velocity, spin = d.velocities(push, turn, heading, old, spin_before)
    for b in range(count):
        c, s = math.cos(heading[b]), math.sin(heading[b])
        fx = c * push[b, 0] - s * push[b, 1]
        fy = s * push[b, 0] + c * push[b, 1]
        if law == "first_order":
            vx, vy, w = _held_reference(
                fx / mass[b], fy / mass[b], turn[b] / moment[b], d.max_speed, d.max_spin
            )
            vx, vy, w = vx + d.contact_velocity[b, 0], vy + d.contact_velocity[b, 1], w
        else:
            vx = old[b, 0] * d.linear_keep + fx * d.dt / mass[b]
            vy = old[b, 1] * d.linear_keep + fy * d.dt / mass[b]
            w = spin_before[b] * d.angular_keep + turn[b] * d.dt / moment[b]
        expected = _held_reference(vx, vy, w, d.max_speed, d.max_spin)
        assert (velocity[b, 0], velocity[b, 1], spin[b]) == expected
