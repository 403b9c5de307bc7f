"""The behaviour core read against the paper: what sensors see, when motion happens,
collision settings, proximity, steering routes and average mode, each from behaviour."""

import itertools
import math

import numpy as np
import pytest

from tests.conftest import make_level, make_world, vehicle
from tests.test_node_behaviour import LIGHT, MOTORS, seeker, steer
from vehicles.errors import InputError
from vehicles.network.edits import Connect, EditError, Wiring
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.run.service import Run
from vehicles.run.trace import TraceRecorder
from vehicles.world import World

# -- 1. a sensor sees what lies in its range and cone ---------------------------------------


def probe(sensors, obstacles=(), heading=0.0, position=(500, 500)):
    return make_world(
        obstacles=list(obstacles),
        blueprints={"probe": {"shape": {"circle": 10}, "sensors": sensors}},
        vehicles=[vehicle("v", "probe", position, heading)],
    )


def eye(**extra):
    return {"name": "s", "kind": "distance", "range": [0, 400], **extra}


def reading(world):
    obj = world.by_name["v"]
    return world.sensor_values("v")["s"], world.sensors.directions[obj.sensor_start].copy()


def test_a_wall_met_at_an_angle_is_read_along_the_nearest_edge_of_the_cone():
    wall = {"name": "wall", "shape": {"box": [20, 900]}, "position": [610, 500]}  # face x = 600
    # aimed 45 degrees to the left, 10 either side: the wall's nearest point (600, 500) lies
    # outside the cone; the cone's right edge, at 35 degrees, meets the face first
    value, direction = reading(probe([eye(orientation=45, angle=10)], [wall]))
    assert value == pytest.approx(100 / math.cos(math.radians(35)))
    assert direction == pytest.approx([math.cos(math.radians(35)), math.sin(math.radians(35))])
    # turned so that no ray of the cone meets the face within range: nothing
    value, _ = reading(probe([eye(orientation=150, angle=10, range=[0, 300])], [wall]))
    assert value == 300.0


def circle_at(bearing_deg, distance, radius, name="ball"):
    b = math.radians(bearing_deg)
    return {
        "name": name,
        "shape": {"circle": radius},
        "position": [500 + distance * math.cos(b), 500 + distance * math.sin(b)],
    }


def test_a_circle_at_the_edge_of_the_cone_is_read_where_the_edge_enters_it():
    # centre 200 away at 40 degrees, radius 40: it spans 28.5 to 51.5 degrees, the cone 0 +- 30
    value, direction = reading(probe([eye(angle=30)], [circle_at(40, 200, 40)]))
    offset = 200 * math.sin(math.radians(10))  # the centre's distance from the 30-degree ray
    along = 200 * math.cos(math.radians(10))
    assert value == pytest.approx(along - math.sqrt(40**2 - offset**2))
    assert direction == pytest.approx([math.cos(math.radians(30)), math.sin(math.radians(30))])
    # at 45 degrees the circle spans 33.5 to 56.5: wholly outside the cone, not seen
    value, _ = reading(probe([eye(angle=30)], [circle_at(45, 200, 40)]))
    assert value == 400.0


def test_a_polygon_corner_poking_into_the_cone_is_seen():
    # its nearest point overall, the vertex (650, 600), lies 33.7 degrees off the axis; its
    # corner (700, 525) pokes into the cone (0 +- 10); the cone's upper edge crosses the edge
    # from (650, 600) to (700, 525) first
    triangle = {
        "name": "tri",
        "shape": {"polygon": [[-50, 50], [0, -25], [100, 50]]},
        "position": [700, 550],
    }
    value, direction = reading(probe([eye(angle=10)], [triangle]))
    a, b = np.array([650.0, 600.0]), np.array([700.0, 525.0])
    u = np.array([math.cos(math.radians(10)), math.sin(math.radians(10))])
    # solve 500 + t u = a + s (b - a) for t
    t, _ = np.linalg.solve(np.column_stack((u, a - b)), a - np.array([500.0, 500.0]))
    assert 0 < t < math.dist((500, 500), b)
    assert value == pytest.approx(t)
    assert direction == pytest.approx(u)
    # a narrower cone (0 +- 5) misses the corner (7.1 degrees up): nothing
    value, _ = reading(probe([eye(angle=5)], [triangle]))
    assert value == 400.0


# -- 2. motion answers this step's effectors --------------------------------------------------


def test_a_stimulus_sensed_at_the_start_of_a_step_moves_the_body_in_that_step():
    # a proximity eye drives both motors: sensing, pulse, effectors and motion in one step
    blueprint = {
        "shape": {"circle": 10},
        "mass": 2.0,
        "sensors": [{"name": "eye", "kind": "proximity", "range": [0, 400], "angle": 30}],
        "effectors": MOTORS,
        "network": {
            "nodes": [],
            "connections": [
                {"from": "eye", "to": "left_motor", "scale": 100},
                {"from": "eye", "to": "right_motor", "scale": 100},
            ],
        },
    }
    block = {"name": "block", "shape": {"box": [20, 200]}, "position": [800, 500]}
    w = make_world(
        obstacles=[block],
        blueprints={"bp": blueprint},
        vehicles=[vehicle("v", "bp", (500, 500))],
    )
    recorder = TraceRecorder(w, "<test>")
    for _ in range(5):
        w.step()
        recorder.after_step()
    steps = recorder.data["steps"]
    dt = w.spec.time_step
    for before, after in itertools.pairwise(steps):
        seen = after["objects"]["v"]["sensors"]["eye"]  # read at the start of the step
        drive = after["objects"]["v"]["effectors"]
        assert drive["left_motor"] == pytest.approx(40 * 100 * seen)  # this step's reading
        moved = after["objects"]["v"]["position"][0] - before["objects"]["v"]["position"][0]
        # first order: v = F / m with this step's two motors, moving the body this step
        assert moved == pytest.approx((drive["left_motor"] + drive["right_motor"]) / 2.0 * dt)
    assert steps[1]["objects"]["v"]["position"][0] > 500  # it moved in the very first step


def test_newtonian_motion_also_uses_this_step_s_force():
    blueprint = {
        "shape": {"circle": 10},
        "mass": 2.0,
        "effectors": [{"name": "m", "direction": 0}],
        "network": {
            "nodes": [{"id": "go", "type": "transfer", "points": [[0, 50]]}],
            "connections": [{"from": "go", "to": "m"}],
        },
    }
    w = make_world(
        world={"dynamics": "newtonian", "linear_damping": 0.0},
        blueprints={"bp": blueprint},
        vehicles=[vehicle("v", "bp", (500, 500))],
    )
    w.step()
    dt = w.spec.time_step
    assert w.pose("v")[0][0] - 500 == pytest.approx(50 / 2.0 * dt * dt)  # v = F dt / m, x += v dt


# -- 3. per-object collision settings override the world's -------------------------------------


BALL = {"shape": {"circle": 10}, "mass": 1.0}


def bounce_ratio(world=None, obstacle=None, ball=None):
    """The measured ratio of speeds after and before a ball meets a pad head-on."""
    pad = {"name": "pad", "shape": {"box": [20, 300]}, "position": [800, 500], **(obstacle or {})}
    w = make_world(
        world={"dynamics": "newtonian", "linear_damping": 0.0, **(world or {})},
        obstacles=[pad],
        blueprints={"ball": {**BALL, **(ball or {})}},
        vehicles=[vehicle("v", "ball", (600, 500))],
    )
    w.by_name["v"].pm_body.velocity = (100.0, 0.0)  # initial condition of the experiment
    w.bodies.read()
    for _ in range(400):
        w.step()
        if w.collisions.events:
            break
    else:
        raise AssertionError("no contact")
    w.step(5)
    return -w.bodies.velocity[0][0] / 100.0


def test_an_object_s_own_collision_overrides_the_world_s():
    inelastic = {"collision": "inelastic"}
    assert bounce_ratio(inelastic) == pytest.approx(0.0, abs=1e-6)
    assert bounce_ratio({"collision": "elastic", "restitution": 0.9}) == pytest.approx(
        0.9, rel=0.01
    )
    # an elastic wall in an inelastic world bounces
    pad = {"collision": "elastic", "restitution": 0.7}
    assert bounce_ratio(inelastic, obstacle=pad) == pytest.approx(0.7, rel=0.01)
    # an elastic vehicle in an inelastic world bounces
    ball = {"collision": "elastic", "restitution": 0.8}
    assert bounce_ratio(inelastic, ball=ball) == pytest.approx(0.8, rel=0.01)
    # a wall of 0.6 in a 0.9 world gives 0.6, not a blend of the two
    elastic = {"collision": "elastic", "restitution": 0.9}
    assert bounce_ratio(elastic, obstacle={"restitution": 0.6}) == pytest.approx(0.6, rel=0.01)
    # an inelastic pad in an elastic world stops the ball
    assert bounce_ratio(elastic, obstacle=inelastic) == pytest.approx(0.0, abs=1e-6)


def test_when_both_objects_set_their_own_the_smaller_restitution_wins():
    world = {"collision": "elastic", "restitution": 1.0}
    soft, hard = {"restitution": 0.5}, {"restitution": 0.9}
    assert bounce_ratio(world, obstacle=soft, ball=hard) == pytest.approx(0.5, rel=0.01)
    assert bounce_ratio(world, obstacle=hard, ball=soft) == pytest.approx(0.5, rel=0.01)
    assert bounce_ratio(world, obstacle={"collision": "inelastic"}, ball=hard) == pytest.approx(
        0.0, abs=1e-6
    )


def test_a_first_order_body_driving_into_a_wall_is_held_at_it():
    racer = {
        "shape": {"circle": 10},
        "effectors": [{"name": "m", "direction": 0, "limit": 1e4}],
        "network": {
            "nodes": [{"id": "go", "type": "transfer", "points": [[0, 300]]}],
            "connections": [{"from": "go", "to": "m"}],
        },
    }
    w = make_world(blueprints={"r": racer}, vehicles=[vehicle("v", "r", (900, 500))])
    xs = []
    for _ in range(200):
        w.step()
        xs.append(w.pose("v")[0][0])
    resting = np.array(xs[100:])
    assert resting.max() < 1000 - 10 + 1.0  # touching the right wall, barely sinking into it
    assert np.ptp(resting) < 0.5  # and still, not chattering


# -- 5. proximity is the inverse of distance ---------------------------------------------------


@pytest.mark.parametrize("scale", [None, [1, 1], [1, 0], [3, 0.5], [0.2, 0.2]])
def test_proximity_falls_with_distance_for_every_valid_scale(scale):
    extra = {} if scale is None else {"scale": scale}
    readings = []
    for gap in (20, 60, 150, 300):
        block = {"name": "b", "shape": {"box": [20, 20]}, "position": [500 + gap + 10, 500]}
        w = probe([{"name": "s", "kind": "proximity", "range": [0, 400], **extra}], [block])
        readings.append(w.sensor_values("v")["s"])
        near, far = scale or (1, 1)
        expected = (near + (far - near) * gap / 400) / gap  # scale at d, over d (1 / units)
        assert readings[-1] == pytest.approx(expected)
    assert all(a > b for a, b in itertools.pairwise(readings))


def test_a_proximity_scale_that_rises_with_distance_is_refused():
    with pytest.raises(InputError, match="inverse of distance"):
        make_level(
            blueprints={
                "p": {
                    "shape": {"circle": 5},
                    "sensors": [{"name": "s", "kind": "proximity", "scale": [0, 1]}],
                }
            }
        )


# -- 6. steering never fails silently ----------------------------------------------------------


def lover(between, connections):
    return make_level(
        regions=[LIGHT],
        blueprints={"bp": seeker([{"id": "love", "type": "love"}, *between], connections)},
        vehicles=[vehicle("v", "bp", (150, 150), heading=180)],
        goal={"region": "light", "time_limit": 30},
    )


def test_love_through_a_falling_transfer_still_steers_toward_the_light():
    flip = [
        {"id": "flip0", "type": "transfer", "points": [[-5, 5], [5, -5]]},
        {"id": "flip1", "type": "transfer", "points": [[-5, 5], [5, -5]]},
    ]
    wires = [
        *steer("love", ("flip0", "flip1")),
        {"from": "flip0", "to": "left_motor", "scale": -1},
        {"from": "flip1", "to": "right_motor", "scale": -1},
    ]
    assert Run.going_on(World(lover(flip, wires))).finish(1500).goal == "met"


def test_love_wired_through_an_or_node_is_refused_at_load_and_in_the_editor():
    gate = [{"id": "gate", "type": "or", "inputs": 1}]
    wires = [
        *steer("love", ("gate.in0", "right_motor")),
        {"from": "gate", "to": "left_motor"},
    ]
    with pytest.raises(InputError) as caught:
        lover(gate, wires)
    message = caught.value.render()
    assert "blueprints.bp.network.nodes[0]" in message
    assert "output out0 reaches or node 'gate', which does not pass input in0 on" in message
    # the editor refuses the same wire, with the same reason
    network = Network.model_validate(
        {"nodes": [{"id": "love", "type": "love"}, *gate], "connections": wires[:2]}
    )
    wiring = Wiring(("left_eye", "right_eye"), ("left_motor", "right_motor"), NODE_TYPES)
    with pytest.raises(EditError, match="does not pass input in0 on"):
        Connect("love.out0", "gate.in0").apply(network, wiring)


# -- 10. average mode as documented ------------------------------------------------------------


def test_an_average_distance_sensor_weights_directions_by_nearness():
    near = {"name": "near", "shape": {"box": [20, 20]}, "position": [610, 500]}  # 100 ahead
    far = {"name": "far", "shape": {"box": [20, 20]}, "position": [500, 810]}  # 300 left
    w = probe([eye(angle=100, mode="average")], [near, far])
    value, direction = reading(w)
    assert value == pytest.approx((100 + 300) / 2)
    weights = np.array([1 / 100, 1 / 300])  # each object's proximity, the inverse of distance
    expected = weights[0] * np.array([1.0, 0.0]) + weights[1] * np.array([0.0, 1.0])
    assert direction == pytest.approx(expected / np.linalg.norm(expected))


def test_falloff_is_refused_for_a_distance_sensor():
    with pytest.raises(InputError, match="takes no falloff"):
        probe([eye(falloff=0.5)])


def test_falloff_still_weakens_a_proximity_sensor_off_its_axis():
    block = {"name": "b", "shape": {"box": [20, 20]}, "position": [500, 710]}  # 90 deg left
    flat = probe([{"name": "s", "kind": "proximity", "range": [0, 400]}], [block])
    fall = probe([{"name": "s", "kind": "proximity", "range": [0, 400], "falloff": 0.5}], [block])
    # the box's nearest point is 200 away, 90 of the 180 degrees off the axis
    assert flat.sensor_values("v")["s"] == pytest.approx(1 / 200)
    assert fall.sensor_values("v")["s"] == pytest.approx(1 / 200 * (1 - 0.5 * 0.5))


# -- 8. the timing: ticks, pulses and motion steps (the README's example) -----------------------


def chain_world(max_pulses, ticks_per_step=1):
    """The README's example: a sensor, two transfer nodes in a chain, a motor."""
    blueprint = {
        "shape": {"circle": 10},
        "sensors": [{"name": "eye", "kind": "proximity", "range": [0, 400], "angle": 30}],
        "effectors": [{"name": "motor", "direction": 0, "limit": 1e4}],
        "network": {
            "nodes": [
                {"id": "a", "type": "transfer", "points": [[0, 0], [1, 1000]]},
                {"id": "b", "type": "transfer", "points": [[0, 0], [1000, 1000]]},
            ],
            "connections": [
                {"from": "eye", "to": "a"},
                {"from": "a", "to": "b"},
                {"from": "b", "to": "motor"},
            ],
        },
    }
    block = {"name": "block", "shape": {"box": [20, 200]}, "position": [800, 500]}
    w = make_world(
        world={"max_pulses": max_pulses, "ticks_per_step": ticks_per_step},
        obstacles=[block],
        blueprints={"bp": blueprint},
        vehicles=[vehicle("v", "bp", (500, 500))],
    )
    motor = []
    for _ in range(3):
        w.step()
        motor.append(w.effector_values("v")["motor"])
    return motor


def test_a_signal_crosses_two_nodes_in_one_tick_with_two_pulses_and_in_two_ticks_with_one():
    eye = 1 / 290  # the block's face is 290 from the eye
    settled = chain_world(max_pulses=8)
    assert settled == pytest.approx([1000 * eye] * 3, rel=1e-3)  # the first step already moves
    lagging = chain_world(max_pulses=1)
    assert lagging[0] == 0.0  # one pulse: node a has it, node b not yet
    assert lagging[1] == pytest.approx(1000 * eye, rel=1e-3)  # the next tick it arrives
    assert chain_world(max_pulses=1, ticks_per_step=2)[0] == pytest.approx(1000 * eye, rel=1e-3)
