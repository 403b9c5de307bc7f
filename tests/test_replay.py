"""Replays: recorded runs verify in a fresh process, tampering is caught, seeking repeats the
straight run, and bad files are refused with a clear line."""

import gzip
import json
import subprocess
import sys

import pytest

from tests.conftest import ROOT
from tests.replay_util import LEVEL, RUN_STEPS, record_scripted_run, straight_hashes
from vehicles.commands import Command, Session
from vehicles.errors import InputError
from vehicles.level import load_level
from vehicles.replay import Playback, Recorder, load_replay, save_replay, verify
from vehicles.replay.format import parse_replay, replay_to_bytes


def main(*args):
    return subprocess.run(
        [sys.executable, "main.py", *map(str, args)], cwd=ROOT, capture_output=True, text=True
    )


@pytest.fixture(scope="module")
def recorded():
    """The scripted run (every command type, live) and its replay."""
    session, recorder = record_scripted_run()
    return session, recorder.replay()


def write(tmp_path, data, name="run.replay.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


@pytest.mark.slow
def test_a_recorded_run_with_every_command_type_verifies_in_a_fresh_process(recorded, tmp_path):
    session, replay = recorded
    assert {c.name for _, c in replay.commands} == set(Command.registry)
    assert any(n.type == "random" for n in session.world.network_of("seeker1").nodes)
    path = tmp_path / "run.replay.json.gz"
    save_replay(replay, path)
    assert path.read_bytes()[:2] == b"\x1f\x8b"  # gzipped, as the name says
    out = main("replay", path, "--verify")
    assert out.returncode == 0, out.stderr
    assert f"verified: {RUN_STEPS // replay.every + 2} state hashes match" in out.stdout


def test_the_replay_file_round_trips(recorded, tmp_path):
    _, replay = recorded
    for name in ("a.replay.json", "a.replay.json.gz"):
        save_replay(replay, tmp_path / name)
        again = load_replay(tmp_path / name)
        assert again == replay
    assert replay_to_bytes(replay, True) == replay_to_bytes(replay, True)  # same bytes


@pytest.mark.slow
def test_a_headless_run_records_the_same_trace_as_its_replay(tmp_path):
    commands = tmp_path / "edits.json"
    commands.write_text(
        json.dumps(
            {
                "format": "vehicles-commands",
                "version": 1,
                "commands": [
                    {
                        "step": 30,
                        "command": "sensor",
                        "blueprint": "seeker",
                        "sensor": "left_range",
                        "field": "range",
                        "value": [0, 80],
                    },
                    {"step": 60, "command": "remove", "object": "seeker3"},
                ],
            }
        )
    )
    record, first, second = (tmp_path / n for n in ("r.replay.json.gz", "a.json", "b.json"))
    out = main(
        "run", LEVEL, "--steps", 200, "--commands", commands, "--record", record, "--trace", first
    )
    assert out.returncode == 1, out.stderr  # the goal is not met in 200 steps
    replay = load_replay(record)
    assert [s for s, _ in replay.commands] == [30, 60] and replay.end_step == 200
    assert main("replay", record, "--verify").returncode == 0
    out = main("replay", record, "--trace", second)
    assert out.returncode == 0, out.stderr
    a, b = json.loads(first.read_text()), json.loads(second.read_text())
    assert a.pop("level") == str(LEVEL) and b.pop("level") == str(record)
    assert a == b
    assert "seeker3" in a["steps"][60]["objects"] and "seeker3" not in a["steps"][61]["objects"]


@pytest.mark.slow
def test_a_tampered_command_is_caught_at_the_first_hash_after_it(recorded, tmp_path):
    _, replay = recorded
    data = replay.to_data()
    sensor = next(c for c in data["commands"] if c["command"] == "sensor")
    assert sensor["step"] == 20
    sensor["value"] = [0, 95]
    out = main("replay", write(tmp_path, data), "--verify")
    assert out.returncode == 1
    assert "diverges at step 25: the state hash differs" in out.stderr


@pytest.mark.slow
def test_a_command_the_rerun_refuses_is_a_divergence_at_its_step(recorded, tmp_path):
    _, replay = recorded
    data = replay.to_data()
    index = next(i for i, c in enumerate(data["commands"]) if c.get("object") == "crate")
    assert data["commands"][index]["step"] == 170
    data["commands"][index]["object"] = "nobody"
    out = main("replay", write(tmp_path, data), "--verify")
    assert out.returncode == 1
    message = f"diverges at step 170: command {index} refused: there is no object named 'nobody'"
    assert message in out.stderr


@pytest.mark.slow
def test_a_tampered_hash_is_caught_at_its_step(recorded, tmp_path):
    _, replay = recorded
    data = replay.to_data()
    step, digest = data["hashes"][4]
    data["hashes"][4] = [step, ("0" if digest[0] != "0" else "1") + digest[1:]]
    out = main("replay", write(tmp_path, data), "--verify")
    assert out.returncode == 1
    assert f"diverges at step {step}:" in out.stderr
    end = replay.to_data()
    end["end"][1] = "f" * 64
    out = main("replay", write(tmp_path, end), "--verify")
    assert out.returncode == 1
    assert f"diverges at step {RUN_STEPS}: the end state hash differs" in out.stderr


@pytest.mark.slow
@pytest.mark.parametrize("cut", [0.5, 0.99])
def test_a_truncated_file_cannot_be_read(recorded, tmp_path, cut):
    _, replay = recorded
    for compress in (True, False):
        raw = replay_to_bytes(replay, compress)
        path = tmp_path / "cut.replay"
        path.write_bytes(raw[: int(len(raw) * cut)])
        out = main("replay", path, "--verify")
        assert out.returncode == 2
        assert out.stderr.startswith(f"{path}: not a")
        assert "Traceback" not in out.stderr


BAD_FILES = {
    # what is changed: (change to the data, the message expected)
    "future version": (lambda d: d.update(version=2), "version: version 2 is newer than this"),
    "wrong kind": (lambda d: d.update(format="vehicles-trace"), "this is a vehicles-trace file"),
    "bad seed": (lambda d: d.update(seed=-1), "seed: expected a number of at least 0"),
    "unknown key": (lambda d: d.update(script="import os"), "script: unknown key"),
    "bad level": (
        lambda d: d["level"]["world"].update(time_step=-1),
        "level.world.time_step: expected a number above 0",
    ),
    "bad command": (
        lambda d: d["commands"][3].update(command="format_disk"),
        "commands[3].command: unknown command 'format_disk'",
    ),
    "bad hash": (lambda d: d["hashes"][1].__setitem__(1, "xyz"), "hashes[1].hash:"),
    "decreasing steps": (
        lambda d: d["commands"][2].update(step=1),
        "commands[2].step: steps must not decrease",
    ),
    "command after the end": (
        lambda d: d.update(end=[100, d["end"][1]]),
        "after the end (100)",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_a_hand_edited_file_is_refused_naming_the_path(recorded, case):
    _, replay = recorded
    data = json.loads(json.dumps(replay.to_data()))
    change, message = BAD_FILES[case]
    change(data)
    with pytest.raises(InputError) as caught:
        parse_replay(gzip.compress(json.dumps(data).encode()), "x.replay")
    assert message in caught.value.render()
    assert caught.value.render().startswith("x.replay: ")


@pytest.mark.slow
def test_another_kind_of_file_is_refused_by_the_command_line(tmp_path):
    out = main("replay", LEVEL, "--verify")
    assert out.returncode == 2
    assert out.stderr.startswith(f"{LEVEL}: not a replay (expected JSON")
    out = main("replay", tmp_path / "missing.replay.json.gz", "--verify")
    assert out.returncode == 2 and "cannot read the file" in out.stderr


def test_seeking_backward_and_forward_lands_on_the_straight_runs_state(recorded):
    _, replay = recorded
    hashes = straight_hashes(replay)
    playback = Playback(replay, snapshot_seconds=1.0)
    assert playback.build_index()
    assert len(playback.snapshots) == RUN_STEPS // 50 + 1
    for step in (RUN_STEPS, 3, 170, 169, 171, 0, 41, 240, 125, 40, 260):
        playback.seek(step)
        assert playback.step == step
        assert playback.world.state_hash() == hashes[step], step


def test_a_copied_world_carries_node_states_over_a_rewire_as_the_original_does():
    session = Session(load_level(LEVEL))
    session.world.step(30)
    twin = Session(load_level(LEVEL))
    twin.world = session.world.copy()
    network = session.world.network_of("seeker1").with_params("love", forward_scale=0.5)
    for s in (session, twin):
        s.do(Command.registry["network"]("seeker1", network))
    assert twin.world.state_hash() == session.world.state_hash()


def test_a_copied_world_takes_an_added_object_as_the_original_does():
    session = Session(load_level(LEVEL))
    session.world.step(10)
    twin = Session(load_level(LEVEL))
    twin.world = session.world.copy()
    crate = {"name": "crate", "position": [400.0, 150.0], "shape": {"box": [20.0, 20.0]}}
    for s in (session, twin):
        s.do(Command.registry["add"]("prop", crate))
        s.world.step(5)
    assert twin.world.state_hash() == session.world.state_hash()


def test_the_straight_playback_ends_where_the_recording_did(recorded):
    session, replay = recorded
    playback = Playback(replay)
    playback.advance(10 * RUN_STEPS)
    assert playback.step == RUN_STEPS
    assert playback.world.state_hash() == session.world.state_hash()
    assert [o.name for o in playback.world.objects] == [o.name for o in session.world.objects]


def test_a_taken_over_run_records_a_replay_that_verifies(recorded):
    _, replay = recorded
    playback = Playback(replay)
    playback.seek(120)
    session = playback.take_over()
    recorder = Recorder(session.world, replay.every, earlier=replay.hashes)
    session.do(Command.registry["remove"]("seeker1"))
    for _ in range(60):
        session.world.step()
        recorder.after_step()
    taken = recorder.replay()
    assert taken.end_step == 180
    assert taken.commands[:-1] == [c for c in replay.commands if c[0] <= 120]
    assert taken.commands[-1] == (120, Command.registry["remove"]("seeker1"))
    assert verify(taken).ok
    assert taken.hashes[100] == replay.hashes[100] and taken.hashes[125] != replay.hashes[125]


def test_a_run_with_nothing_in_it_verifies():
    session = Session(load_level(LEVEL))
    replay = Recorder(session.world).replay()
    assert replay.end_step == 0 and verify(replay).ok


def test_seeking_is_exact_while_vehicles_touch_and_sit_in_a_region():
    session = Session(load_level(LEVEL))
    recorder = Recorder(session.world)
    for _ in range(560):  # the goal is reached near step 376; they crowd in the goal region
        session.world.step()
        recorder.after_step()
    replay = recorder.replay()
    hashes = straight_hashes(replay)
    playback = Playback(replay, snapshot_seconds=0.5)
    playback.build_index()
    assert max(playback.snapshots) > 400  # copies are kept in the region too
    for step in (555, 380, 470, 401, 520, 377):
        playback.seek(step)
        assert playback.world.state_hash() == hashes[step], step
