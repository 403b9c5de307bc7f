"""Why, at any step: a vehicle's sensors (and what they saw), nodes, wires and effectors, equal to
what the trace records, headless through ``replay FILE --explain STEP --object NAME``."""

import json
import math

import numpy as np
import pytest

from tests.conftest import TWO_MOTORS, make_world, vehicle
from tests.replay_util import record_scripted_run
from vehicles.explain.at_step import why_at
from vehicles.explain.why import explain, sensed
from vehicles.replay import Playback, save_replay
from vehicles.run.cli import main

EYES = [
    {"name": "near", "kind": "distance", "position": [9, 4], "orientation": 20, "range": [0, 200],
     "angle": 40},
    {"name": "far", "kind": "distance", "position": [9, -4], "range": [30, 300], "angle": 60,
     "scale": [2, 0.5]},
    {"name": "bump", "kind": "proximity", "range": [0, 150], "angle": 90, "falloff": 0.5},
    {"name": "crowd", "kind": "proximity", "range": [0, 400], "angle": 180, "mode": "average"},
    {"name": "red", "kind": "quality", "range": [0, 500], "angle": 70, "falloff": 1.0,
     "filter": {"colour": "#ff0000", "tolerance": 0.5}},
    {"name": "reds", "kind": "quality", "range": [0, 500], "angle": 120, "mode": "average",
     "filter": {"colour": "#ff0000", "tolerance": 0.9}},
]  # fmt: skip


def sensing_world():
    return make_world(
        obstacles=[
            {"name": f"rock{i}", "shape": {"box": [30, 20 + 5 * i]}, "position": [x, y],
             "heading": 15 * i}
            for i, (x, y) in enumerate([(300, 520), (420, 380), (520, 560), (360, 700)])
        ] + [{"name": "post", "shape": {"circle": 12}, "position": [460, 470]}],
        regions=[
            {"name": "lamp", "shape": {"circle": 30}, "position": [600, 520], "colour": "#ff2000"},
            {"name": "ember", "shape": {"circle": 10}, "position": [420, 640], "colour": "#c01010"},
        ],
        blueprints={
            "probe": {
                "shape": {"circle": 10},
                "sensors": EYES,
                "effectors": TWO_MOTORS,
                "network": {
                    "nodes": [{"id": "go", "type": "transfer", "points": [[0, 30], [1, 10]]}],
                    "connections": [
                        {"from": "bump", "to": "go"},
                        {"from": "go", "to": "left_motor"},
                        {"from": "go", "to": "right_motor", "scale": 0.7},
                    ],
                },
            }
        },
        vehicles=[vehicle("p", "probe", (330, 450), 30), vehicle("q", "probe", (400, 520), 200)],
    )  # fmt: skip


def test_what_each_sensor_saw_gives_the_reading_the_sensor_read():
    world = sensing_world()
    checked = 0
    for _ in range(12):
        world.step(7)
        b = world.bodies
        world.sensors.read(b.position, b.angle)  # the read of the poses the sight is taken at
        for name in ("p", "q"):
            obj = world.by_name[name]
            for k, sight in enumerate(sensed(world, name)):
                row = obj.sensor_start + k
                value = world.sensors.values[row]
                if obj.sensors[k].mode == "average":
                    total = 0.0
                    for s in sorted(sight.seen, key=lambda s: s.shape):
                        total += s.reading
                    expected = total / len(sight.seen) if sight.seen else None
                else:
                    expected = sight.reported.reading if sight.reported else None
                if expected is None:
                    assert value == world.sensors.empty_value[row]
                else:
                    assert value == expected
                    checked += 1
    assert checked > 60


def test_a_sighting_says_which_object_where():
    world = make_world(
        obstacles=[{"name": "rock", "shape": {"circle": 10}, "position": [600, 500]}],
        blueprints={
            "eye": {
                "shape": {"circle": 10},
                "sensors": [{"name": "e", "kind": "distance", "range": [0, 300], "angle": 60}],
                "effectors": [],
            }
        },
        vehicles=[vehicle("v", "eye", (500, 400), 45)],
    )
    (sight,) = sensed(world, "v")
    seen = sight.reported
    assert seen is not None and seen.name == "rock"
    assert seen.distance == pytest.approx(math.hypot(100, 100) - 10)
    assert seen.bearing == pytest.approx(0.0, abs=1e-9)  # dead ahead
    assert seen.point == pytest.approx((600 - 10 / math.sqrt(2), 500 - 10 / math.sqrt(2)))
    assert [s.name for s in sight.seen] == ["rock"]  # the walls are out of range


def test_wires_add_up_to_their_inputs_and_forces_turn_into_the_step():
    world = sensing_world()
    world.step(20)
    seen = sensed(world, "p")
    row = world.by_name["p"].body_index
    heading = float(world.bodies.angle[row])
    world.step()
    why = explain(world, "p", seen, heading)
    wires = why.wires
    assert why.nodes["go"].inputs["in"] == wires["bump -> go"].value
    left = wires["go -> left_motor"].value
    assert why.effectors["left_motor"].input == left
    assert why.effectors["right_motor"].input == wires["go -> right_motor"].value
    assert wires["go -> right_motor"].value == why.nodes["go"].outputs["out"] * 0.7
    # the first-order law: velocity is force over mass, the force turned by the heading the
    # step started from (no contact in this step)
    mass = world.by_name["p"].mass
    fx = sum(e.force_world[0] for e in why.effectors.values())
    fy = sum(e.force_world[1] for e in why.effectors.values())
    velocity = world.bodies.velocity[row]
    assert velocity == pytest.approx((fx / mass, fy / mass), rel=1e-12, abs=1e-12)
    assert why.effectors["left_motor"].torque == pytest.approx(
        -7 * why.effectors["left_motor"].force[0]
    )


@pytest.fixture(scope="module")
def scripted(tmp_path_factory):
    """The scripted run with every command type, as a replay file, and its trace."""
    _, recorder = record_scripted_run()
    folder = tmp_path_factory.mktemp("explain")
    path, trace = folder / "run.replay.json.gz", folder / "trace.json"
    save_replay(recorder.replay(), path)
    assert main(["replay", str(path), "--trace", str(trace), "--quiet"]) == 0
    steps = {s["step"]: s for s in json.loads(trace.read_text())["steps"]}
    return path, steps


@pytest.mark.slow
@pytest.mark.parametrize("step", [0, 1, 20, 21, 40, 41, 100, 101, 181, 199, 201, 260])
def test_explain_json_has_the_sensor_and_effector_values_of_the_trace(scripted, step, capsys):
    path, steps = scripted
    for name in ("seeker1", "seeker2"):
        assert main(["replay", str(path), "--explain", str(step), "--object", name, "--json"]) == 0
        why = json.loads(capsys.readouterr().out)
        assert set(why) >= {"sensors", "nodes", "wires", "effectors"}
        traced = steps[step]["objects"][name]
        assert {k: v["value"] for k, v in why["sensors"].items()} == traced["sensors"]
        assert {k: v["value"] for k, v in why["effectors"].items()} == traced["effectors"]


def test_explaining_leaves_the_playback_at_the_step(scripted):
    path, steps = scripted
    from vehicles.replay import load_replay

    playback = Playback(load_replay(path))
    for step in (120, 30, 75):
        why = why_at(playback, step, "seeker3")
        assert playback.step == step and why.step == step
        position = steps[step]["objects"]["seeker3"]["position"]
        assert list(playback.world.pose("seeker3")[0]) == position
        assert why.time == pytest.approx(steps[step]["time"])


def test_explain_prints_readable_lines_and_refuses_bad_input(scripted, capsys):
    path, _ = scripted
    assert main(["replay", str(path), "--explain", "50", "--object", "seeker1"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("seeker1 at step 50 (1.00 s)")
    assert {"sensors:", "nodes:", "wires:", "effectors:"} <= set(out)
    assert any("body frame" in line and "world frame" in line for line in out)
    for args, where in [
        (["--explain", "999", "--object", "seeker1"], "--explain: expected a step from 0 to 260"),
        (["--explain", "5", "--object", "nobody"], "--object: no vehicle or motorised prop"),
        (["--explain", "5"], "--object: needs --object NAME too"),
    ]:
        assert main(["replay", str(path), *args]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith(f"{path}: {where}"), err


def test_a_muted_node_and_its_wires_explain_as_held():
    from vehicles.commands import EditNetwork, Session
    from vehicles.network.edits import Mute

    session = Session(sensing_world().level)
    session.do(EditNetwork("p", Mute(node="go")))
    session.do(EditNetwork("p", Mute(wire=0)))
    world = session.world
    seen, heading = sensed(world, "p"), float(world.bodies.angle[0])
    world.step()
    why = explain(world, "p", seen, heading)
    go = why.nodes["go"]
    assert go.muted and go.outputs == {"out": 0.0} and go.computed["out"] == 30.0
    assert why.wires["bump -> go"].muted and why.wires["bump -> go"].value == 0.0
    assert why.wires["go -> left_motor"].held and why.wires["go -> left_motor"].value == 0.0
    assert np.all(world.effectors.values[:2] == 0.0)
