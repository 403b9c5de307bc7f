"""Each node type at work in a small world (paper 2.3)."""

import math

import numpy as np

from tests.conftest import make_world, vehicle
from vehicles.run.service import Run

MOTORS = [
    {"name": "left_motor", "position": [-8, 7], "gain": 40, "limit": 200},
    {"name": "right_motor", "position": [-8, -7], "gain": 40, "limit": 200},
]
EYES = [
    {
        "name": "left_eye",
        "kind": "quality",
        "position": [8, 4],
        "orientation": 30,
        "range": [0, 4000],
        "filter": {"colour": "#ffff00"},
    },
    {
        "name": "right_eye",
        "kind": "quality",
        "position": [8, -4],
        "orientation": -30,
        "range": [0, 4000],
        "filter": {"colour": "#ffff00"},
    },
]
RANGES = [
    {
        "name": "left_range",
        "kind": "distance",
        "position": [9, 4],
        "orientation": 30,
        "range": [0, 150],
        "angle": 60,
    },
    {
        "name": "right_range",
        "kind": "distance",
        "position": [9, -4],
        "orientation": -30,
        "range": [0, 150],
        "angle": 60,
    },
]
LIGHT = {"name": "light", "shape": {"circle": 20}, "position": [800, 500], "colour": "#ffff00"}


def steer(node, into=("left_motor", "right_motor")):
    """Wires for a two-port node from the two eyes to two targets."""
    return [
        {"from": "left_eye", "to": f"{node}.in0"},
        {"from": "right_eye", "to": f"{node}.in1"},
        {"from": f"{node}.out0", "to": into[0]},
        {"from": f"{node}.out1", "to": into[1]},
    ]


def seeker(nodes, connections, sensors=EYES):
    return {
        "shape": {"circle": 10},
        "sensors": sensors,
        "effectors": MOTORS,
        "network": {"nodes": nodes, "connections": connections},
    }


def path(world, name, steps):
    points = []
    for _ in range(steps):
        world.step()
        points.append(world.pose(name)[0])
    return np.array(points)


def test_love_reaches_the_stimulus():
    w = make_world(
        regions=[LIGHT],
        blueprints={"bp": seeker([{"id": "love", "type": "love"}], steer("love"))},
        vehicles=[vehicle("v", "bp", (150, 150), heading=180)],  # starts facing away
        goal={"region": "light", "time_limit": 30},
    )
    assert Run.going_on(w).finish(1500).goal == "met"


def test_hate_keeps_away_from_the_stimulus():
    w = make_world(
        regions=[LIGHT],
        blueprints={"bp": seeker([{"id": "hate", "type": "hate"}], steer("hate"))},
        vehicles=[vehicle("v", "bp", (600, 400), heading=30)],  # starts facing it
    )
    distance = np.linalg.norm(path(w, "v", 300) - LIGHT["position"], axis=1)
    start = math.dist((600, 400), LIGHT["position"])
    assert distance.min() > start - 40  # turned before getting much closer
    assert distance[-1] > start + 150


def cruise_into_wall(with_avoid):
    nodes = [{"id": "cruise", "type": "transfer", "points": [[0, 1]]}]
    connections = [
        {"from": "cruise", "to": "arb.seek0"},
        {"from": "cruise", "to": "arb.seek1"},
        {"from": "arb.out0", "to": "left_motor"},
        {"from": "arb.out1", "to": "right_motor"},
    ]
    nodes.append({"id": "arb", "type": "arbitrate"})
    if with_avoid:
        nodes.append({"id": "avoid", "type": "avoid", "range": [0, 80], "forward_scale": 0.5})
        connections += [
            {"from": "left_range", "to": "avoid.in0"},
            {"from": "right_range", "to": "avoid.in1"},
            {"from": "avoid.out0", "to": "arb.avoid0"},
            {"from": "avoid.out1", "to": "arb.avoid1"},
        ]
    w = make_world(
        blueprints={"bp": seeker(nodes, connections, sensors=RANGES)},
        vehicles=[vehicle("v", "bp", (300, 500), heading=10)],
    )
    w.step(1500)
    return w.collisions.total


def test_avoid_keeps_away_from_walls():
    assert cruise_into_wall(with_avoid=False) > 0
    assert cruise_into_wall(with_avoid=True) == 0


def love_behind_a_wall(with_avoid):
    nodes = [{"id": "love", "type": "love"}]
    connections = steer("love")
    if with_avoid:
        nodes += [
            {"id": "avoid", "type": "avoid", "range": [0, 60], "forward_scale": 0.5},
            # avoid fades to nothing at the edge of its range: some love must pass through
            {"id": "arb", "type": "arbitrate", "pass_through": 0.5},
        ]
        connections = [
            *steer("love", ("arb.seek0", "arb.seek1")),
            {"from": "left_range", "to": "avoid.in0"},
            {"from": "right_range", "to": "avoid.in1"},
            {"from": "avoid.out0", "to": "arb.avoid0"},
            {"from": "avoid.out1", "to": "arb.avoid1"},
            {"from": "arb.out0", "to": "left_motor"},
            {"from": "arb.out1", "to": "right_motor"},
        ]
    wall = {"name": "wall", "shape": {"box": [30, 300]}, "position": [500, 500]}
    w = make_world(
        obstacles=[wall],
        regions=[LIGHT],
        blueprints={"bp": seeker(nodes, connections, sensors=EYES + RANGES)},
        vehicles=[vehicle("v", "bp", (200, 500))],
        goal={"region": "light", "time_limit": 60},
    )
    outcome = Run.going_on(w).finish(3000)
    return w.collisions.total, outcome.goal


def test_arbitrate_prevents_the_collision_love_alone_would_cause():
    alone, _ = love_behind_a_wall(with_avoid=False)
    assert alone > 0
    collisions, goal = love_behind_a_wall(with_avoid=True)
    assert collisions == 0
    assert goal == "met"  # and it still gets there


def circler(with_random):
    nodes = [
        {"id": "left", "type": "transfer", "points": [[0, 1.0]]},
        {"id": "right", "type": "transfer", "points": [[0, 0.6]]},
    ]
    connections = [{"from": "left", "to": "left_motor"}, {"from": "right", "to": "right_motor"}]
    if with_random:
        nodes.append(
            {"id": "kick", "type": "random", "probability": 0.05, "magnitude": 2.0, "hold": 10}
        )
        connections.append({"from": "kick", "to": "right_motor"})
    return make_world(
        blueprints={"bp": seeker(nodes, connections, sensors=[])},
        vehicles=[vehicle("v", "bp", (500, 500))],
        world={"seed": 4},
    )


def test_random_breaks_the_cycle_a_deterministic_network_falls_into():
    steady = path(circler(False), "v", 2000)
    loop = np.ptp(steady[500:], axis=0).max()  # the circle it keeps repeating
    assert np.ptp(steady[1000:], axis=0).max() <= loop + 1e-6
    wander = path(circler(True), "v", 2000)
    assert np.ptp(wander, axis=0).max() > 2 * loop
    again = path(circler(True), "v", 2000)
    assert np.array_equal(wander, again)  # the same seed, the same wandering


def startled(mode):
    """A sessile watcher blushes when a cycling cube passes its sensor, through a history node."""
    cube = {
        "name": "cube",
        "shape": {"box": [30, 30]},
        "position": [500, 300],
        "mass": 1.0,
        "colour": "#2040ff",
        "effectors": [
            {"name": "push", "direction": 0, "gain": 1},
            {"name": "turn", "position": [0, 10], "direction": 180, "gain": 1},
        ],
        "network": {
            "nodes": [{"id": "run", "type": "transfer", "points": [[0, 60]]}],
            "connections": [
                {"from": "run", "to": "push"},
                {"from": "run", "to": "turn", "scale": 0.2},
            ],
        },
    }
    watcher = {
        "shape": {"circle": 10},
        "sensors": [{"name": "near", "kind": "proximity", "range": [0, 150], "scale": [30, 30]}],
        "effectors": [
            {"name": "blush", "kind": "colour", "gain": 0.25, "colours": ["#000000", "#ff0000"]}
        ],
        "network": {
            "nodes": [
                {"id": "memory", "type": "history", "mode": mode, "rate": 0.02, "bounds": [0, 3]}
            ],
            "connections": [{"from": "near", "to": "memory"}, {"from": "memory", "to": "blush"}],
        },
    }
    w = make_world(
        props=[cube],
        blueprints={"watcher": watcher},
        vehicles=[vehicle("w", "watcher", (500, 200))],
    )
    blush, near = [], []
    for _ in range(1500):
        w.step()
        blush.append(w.effector_values("w")["blush"])
        near.append(w.sensor_values("w")["near"])
    blush, seen = np.array(blush), np.array(near) > 0
    # the peak response to each pass of the cube (a pass: a run of steps the sensor feels it)
    starts = np.flatnonzero(np.diff(seen.astype(int)) == 1) + 1
    return [part.max() for part in np.split(blush, starts)[1:-1]]  # the last may be cut short


def test_history_changes_the_response_over_repeated_stimuli():
    habit = startled("habit")
    accommodation = startled("accommodation")
    assert len(habit) >= 3 and len(accommodation) >= 3  # the cube passed several times
    assert habit[-1] > habit[0] * 1.2  # familiar stimuli come to matter more
    assert accommodation[-1] < accommodation[0] * 0.8  # or less


def chase(threshold):
    w = make_world(
        world={"size": [3000, 1000]},
        regions=[{**LIGHT, "position": [2900, 500]}],
        blueprints={
            "bp": seeker(
                [
                    {
                        "id": "love",
                        "type": "love",
                        "revolute_scale": 0.5,
                        "angular_threshold": threshold,
                    }
                ],
                steer("love"),
            )
        },
        vehicles=[vehicle("v", "bp", (100, 500), heading=40)],
    )
    errors, spins = [], []
    for _ in range(400):
        w.step()
        (x, y), heading = w.pose("v")
        bearing = math.degrees(math.atan2(500 - y, 2900 - x))
        errors.append((bearing - heading + 180) % 360 - 180)
        spins.append(w.bodies.angular_velocity[0])
    return np.array(errors[150:]), np.sign(np.array(spins[150:]))


def test_threshold_zero_corrects_promptly_and_jitters_a_wide_threshold_zig_zags():
    errors, spins = chase(0)
    assert np.abs(errors).max() < 6  # always on course
    assert np.count_nonzero(np.diff(spins)) > 50  # by turning one way then the other, often
    errors, spins = chase(25)
    assert errors.max() > 15 and errors.min() < -15  # swings to both sides
    flips = np.count_nonzero(np.diff(spins))
    assert 2 <= flips < 30  # in long sweeps
