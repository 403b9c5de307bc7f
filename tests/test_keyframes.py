"""Keyframe control (paper 3): an object follows its keyframes as a kinematic body that still
collides and is seen by sensors; the world switches to it and back; the present time is set;
a recorded run becomes keyframes of a moving obstacle in another level."""

import math
import subprocess
import sys

import pytest

from tests.conftest import LEVELS, ROOT, make_level, make_world
from tests.replay_util import straight_hashes
from vehicles.commands import Session, SetControl, SetKeyframes, SetPresent
from vehicles.commands.base import CommandError
from vehicles.errors import InputError
from vehicles.level import load_level
from vehicles.level.schema import KeyframeSpec
from vehicles.replay import Playback, Recorder, verify
from vehicles.replay.keyframes import record_keyframes
from vehicles.world.keyframes import pose_at

TOLERANCE = 1e-6  # world units and degrees: a kinematic body lands on its keyframed pose
PATH = [
    {"time": 0.0, "position": [100.0, 500.0], "heading": 0.0},
    {"time": 4.0, "position": [900.0, 500.0], "heading": 90.0},
    {"time": 6.0, "position": [900.0, 800.0], "heading": -170.0},
]
GHOST = {
    "name": "ghost",
    "position": [100.0, 500.0],
    "shape": {"circle": 10.0},
    "control": "keyframes",
    "keyframes": PATH,
}
CRATE = {"name": "crate", "position": [500.0, 500.0], "shape": {"box": [20.0, 20.0]}}
WATCHER = {  # a still vehicle whose distance sensor looks down across the ghost's path
    "shape": {"circle": 10.0},
    "sensors": [
        {"name": "eye", "kind": "distance", "orientation": -90, "range": [0, 300], "angle": 10}
    ],
    "effectors": [{"name": "motor", "position": [-8, 0], "direction": 0, "gain": 1, "limit": 1}],
}


def ghost_world(*others):
    return make_world(props=[GHOST, *others])


def test_interpolation_is_linear_and_turns_the_short_way():
    frames = [KeyframeSpec.model_validate(k) for k in PATH]
    assert pose_at(frames, -1.0) == (100.0, 500.0, 0.0)  # held before the first
    assert pose_at(frames, 1.0) == (300.0, 500.0, 22.5)
    x, y, heading = pose_at(frames, 5.0)  # from 90 to -170 the short way is +100 degrees
    assert (x, y) == (900.0, 650.0) and heading == pytest.approx(140.0)
    assert pose_at(frames, 60.0) == (900.0, 800.0, -170.0)  # held after the last


def test_a_keyframed_object_follows_its_keyframes_within_tolerance():
    world = ghost_world()
    frames = world.by_name["ghost"].keyframes
    for _ in range(round(7.0 / world.spec.time_step)):
        world.step()
        (x, y), heading = world.pose("ghost")
        ex, ey, eh = pose_at(frames, world.present_time)
        assert math.hypot(x - ex, y - ey) < TOLERANCE
        assert abs((heading - eh + 180) % 360 - 180) < TOLERANCE


def test_it_pushes_what_it_meets_and_is_not_pushed_back():
    world = ghost_world(CRATE)
    world.step(round(3.0 / world.spec.time_step))
    assert world.collisions.total >= 1
    crate = world.pose("crate")[0]
    ghost = world.pose("ghost")[0]
    assert crate[0] > ghost[0] + 10 + 10 - 1  # pushed ahead, touching or in front
    frames = world.by_name["ghost"].keyframes
    assert math.dist(ghost, pose_at(frames, world.present_time)[:2]) < TOLERANCE


def test_sensors_see_a_keyframed_object():
    level = make_level(
        props=[GHOST],
        blueprints={"watcher": WATCHER},
        vehicles=[
            {"name": "w", "blueprint": "watcher", "position": [500.0, 700.0], "behaviour": False}
        ],
    )
    session = Session(level)
    world = session.world
    readings = []
    for _ in range(round(4.0 / world.spec.time_step)):
        world.step()
        readings.append(world.sensor_values("w")["eye"])
    assert max(readings) == 300.0  # nothing seen while the ghost is away
    near = min(readings)
    assert near == pytest.approx(200.0 - 10.0, abs=1.0)  # the ghost's near edge, 190 below
    assert world.pose("w")[0] == (500.0, 700.0)  # a free body: it stays


def test_the_worlds_switch_and_the_present_time_are_commands():
    level = make_level(props=[{**GHOST, "control": None}, CRATE])
    session = Session(level)
    world = session.world
    assert world.by_name["ghost"].control == "behaviour"
    session.do(SetControl("keyframes"))
    assert world.by_name["ghost"].control == "keyframes"
    assert world.by_name["crate"].control == "behaviour"  # it has no keyframes
    session.do(SetPresent(5.0))
    assert world.pose("ghost")[0] == (900.0, 650.0)
    world.step()
    assert world.present_time == pytest.approx(5.0 + world.spec.time_step)
    session.undo()
    assert world.present_time == pytest.approx(world.time)
    session.do(SetControl("behaviour"))
    world.step(5)
    assert world.by_name["ghost"].pm_body.mass == 1.0  # a dynamic body again
    with pytest.raises(CommandError, match="crate has no keyframes"):
        session.do(SetControl("keyframes", "crate"))
    with pytest.raises(CommandError, match="outside the world"):
        session.do(SetKeyframes("crate", (KeyframeSpec(time=0, position=(5.0, 5.0)),)))
    assert world.level.props[0].control is None and world.level.props[0].keyframes


def test_a_run_with_keyframe_control_verifies_and_seeks_exactly_through_contacts():
    session = Session(make_level(props=[GHOST, CRATE]))
    recorder = Recorder(session.world)
    for step in range(300):
        if step == 150:
            session.do(SetPresent(1.0))
        session.world.step()
        recorder.after_step()
    replay = recorder.replay()
    assert verify(replay).ok
    hashes = straight_hashes(replay)
    playback = Playback(replay, snapshot_seconds=0.2)
    playback.build_index()
    for step in (290, 120, 160, 101, 250, 131):  # the ghost pushes the crate from step 95 on
        playback.seek(step)
        assert playback.world.state_hash() == hashes[step], step


def test_a_level_file_carries_keyframes_and_bad_ones_are_refused():
    with pytest.raises(InputError, match=r"props\[0\]\.keyframes: .*keyframe times must increase"):
        make_level(props=[{**GHOST, "keyframes": [PATH[1], PATH[0]]}])
    with pytest.raises(InputError, match=r"props\[0\]: .*control = 'keyframes' needs keyframes"):
        make_level(props=[{**GHOST, "keyframes": None}])
    outside = [{**PATH[0], "position": [995.0, 500.0]}]
    with pytest.raises(InputError, match=r"props\[0\]\.keyframes\[0\]\.position: the object"):
        make_level(props=[{**GHOST, "keyframes": outside}])


@pytest.mark.slow
def test_a_recorded_vehicle_becomes_a_moving_obstacle_in_another_level(tmp_path):
    session = Session(load_level(LEVELS / "paper-path-finding.toml"))
    recorder = Recorder(session.world)
    for _ in range(150):
        session.world.step()
        recorder.after_step()
    replay = recorder.replay()
    frames = record_keyframes(replay, "seeker1", every=0.5)
    assert [k.time for k in frames] == pytest.approx([0.5 * i for i in range(7)])
    assert frames[-1].position == pytest.approx(session.world.pose("seeker1")[0])
    path = tmp_path / "r.replay.json"
    from vehicles.replay import save_replay

    save_replay(replay, path)
    out = tmp_path / "with-ghost.toml"
    done = subprocess.run(
        [
            sys.executable,
            "main.py",
            "keyframes",
            str(path),
            "seeker1",
            "--into",
            str(LEVELS / "paper-path-finding.toml"),
            "--out",
            str(out),
            "--name",
            "ghost",
            "--every",
            "0.5",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    level = load_level(out)
    ghost = next(p for p in level.props if p.name == "ghost")
    assert ghost.control == "keyframes" and ghost.keyframes == frames
    world = Session(level).world
    world.step(150)
    assert world.pose("ghost")[0] == pytest.approx(session.world.pose("seeker1")[0], abs=1e-6)
    bad = subprocess.run(
        [
            sys.executable,
            "main.py",
            "keyframes",
            str(path),
            "nobody",
            "--into",
            str(LEVELS / "paper-path-finding.toml"),
            "--out",
            str(out),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "object: no moving object 'nobody'" in bad.stderr
