"""The headless runner, its traces, its exit codes, and repeatable runs."""

import io
import json
import subprocess
import sys

import pytest

from tests.conftest import LEVELS, ROOT
from vehicles.level import load_level
from vehicles.run.service import Run
from vehicles.world import World


def main(*args):
    return subprocess.run(
        [sys.executable, "main.py", *args], cwd=ROOT, capture_output=True, text=True
    )


@pytest.mark.slow
def test_run_prints_one_outcome_line_and_exits_0_when_the_goal_is_met():
    out = main("run", "levels/braitenberg-2b.toml")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("goal met (reached light): ")
    assert "steps" in lines[0] and "s simulated" in lines[0] and "collisions" in lines[0]


@pytest.mark.slow
def test_run_exits_1_when_the_goal_is_not_met_in_the_steps_given():
    out = main("run", "levels/braitenberg-2b.toml", "--steps", "10")
    assert out.returncode == 1
    assert out.stdout.startswith("goal not met: 10 steps, 0.20 s simulated")


@pytest.mark.slow
def test_a_level_without_a_goal_runs_the_steps_and_exits_0():
    out = main("run", "levels/braitenberg-2a.toml", "--steps", "25")
    assert out.returncode == 0
    assert out.stdout.startswith("no goal: 25 steps, 0.50 s simulated")


@pytest.mark.slow
def test_bad_arguments_exit_2():
    assert main("run", "levels/braitenberg-2a.toml", "--steps", "0").returncode == 2
    assert main("run", "levels/braitenberg-2a.toml", "--seed", "x").returncode == 2
    assert main("frobnicate").returncode == 2


@pytest.mark.slow
def test_check_validates_every_file_given():
    out = main("check", *sorted(str(p.relative_to(ROOT)) for p in LEVELS.glob("*.toml")))
    assert out.returncode == 0
    assert out.stdout.count(": ok") == len(list(LEVELS.glob("*.toml")))
    mixed = main("check", "levels/braitenberg-2a.toml", "tests/data/bad_mass.toml")
    assert mixed.returncode == 2
    assert "braitenberg-2a.toml: ok" in mixed.stdout
    assert "bad_mass.toml: blueprints.seeker.mass" in mixed.stderr


@pytest.mark.slow
def test_the_trace_records_every_moving_object_each_step(tmp_path):
    path = tmp_path / "run.json"
    out = main(
        "run",
        "levels/paper-path-finding.toml",
        "--steps",
        "300",
        "--trace",
        str(path),
        "--seed",
        "11",
    )
    assert out.returncode == 1  # 6 s is not enough to reach the goal
    trace = json.loads(path.read_text())
    assert trace["format"] == "vehicles-trace" and trace["version"] == 1
    assert trace["seed"] == 11 and trace["time_step"] == 0.02
    assert [s["step"] for s in trace["steps"]] == list(range(301))
    names = {o["name"] for o in trace["objects"]}
    assert names == {"seeker1", "seeker2", "seeker3"}
    last = trace["steps"][-1]["objects"]["seeker1"]
    assert set(last) == {
        "position",
        "heading",
        "velocity",
        "angular_velocity",
        "sensors",
        "effectors",
    }
    assert set(last["sensors"]) == {"left_blue", "right_blue", "left_range", "right_range"}
    assert set(last["effectors"]) == {"left_motor", "right_motor"}
    collisions = [c for s in trace["steps"] for c in s["collisions"]]
    assert len(collisions) == trace["outcome"]["collisions"]
    assert trace["outcome"]["steps"] == 300


@pytest.mark.slow
def test_the_trace_can_skip_steps_without_losing_collisions(tmp_path):
    full, sparse = tmp_path / "full.json", tmp_path / "sparse.json"
    main("run", "levels/braitenberg-3b.toml", "--steps", "1500", "--trace", str(full))
    main(
        "run",
        "levels/braitenberg-3b.toml",
        "--steps",
        "1500",
        "--trace",
        str(sparse),
        "--trace-every",
        "100",
    )
    a, b = json.loads(full.read_text()), json.loads(sparse.read_text())
    assert [s["step"] for s in b["steps"]] == list(range(0, 1501, 100))
    assert b["steps"][-1] == a["steps"][-1] | {"collisions": b["steps"][-1]["collisions"]}
    count = lambda t: sum(len(s["collisions"]) for s in t["steps"])  # noqa: E731
    assert count(a) == count(b) == a["outcome"]["collisions"]


def test_same_level_and_seed_give_the_same_run_bit_for_bit():
    level = load_level(LEVELS / "paper-path-finding.toml")
    a, b = World(level), World(level)
    for _ in range(4):
        a.step(50)
        b.step(50)
        assert a.state_hash() == b.state_hash()


def test_a_long_run_shows_progress_on_the_stream_given():
    world = World(load_level(LEVELS / "braitenberg-2a.toml"))
    stream = io.StringIO()
    Run.going_on(world).finish(600, progress=stream)
    assert "600/600" in stream.getvalue()


def test_a_short_run_or_no_stream_shows_no_progress():
    stream = io.StringIO()
    Run.going_on(World(load_level(LEVELS / "braitenberg-2a.toml"))).finish(20, progress=stream)
    assert stream.getvalue() == ""


def test_the_paper_path_finding_level_is_solved_by_its_transfer_function_wiring():
    world = World(load_level(LEVELS / "paper-path-finding-transfer.toml"))
    outcome = Run.going_on(world).finish(3000)
    assert outcome.goal == "met"
    assert set(world.goal_status.reached) == {"seeker1", "seeker2", "seeker3"}
    assert outcome.time < 60


def test_a_trace_given_its_file_is_written_as_the_run_goes(tmp_path):
    from vehicles.run.trace import TraceRecorder

    level = load_level(LEVELS / "braitenberg-2b.toml")
    kept, streamed = World(level), World(level)
    out = tmp_path / "run.json"
    memory = TraceRecorder(kept, "level.toml", 5)
    written = TraceRecorder(streamed, "level.toml", 5, out=out)
    sizes = []
    for _ in range(200):
        for world, recorder in ((kept, memory), (streamed, written)):
            world.step()
            recorder.after_step()
        sizes.append(sum(p.stat().st_size for p in tmp_path.iterdir()))
    assert not out.exists() and written.data["steps"] == []  # nothing held, nothing final
    assert sizes[-1] > sizes[0]
    memory.finish({"goal": "none"})
    written.finish({"goal": "none"})
    assert json.loads(out.read_text()) == memory.data
    assert [p.name for p in tmp_path.iterdir()] == ["run.json"]


def test_a_trace_cut_short_leaves_nothing(tmp_path):
    from vehicles.run.trace import TraceRecorder

    world = World(load_level(LEVELS / "braitenberg-2b.toml"))
    recorder = TraceRecorder(world, "level.toml", out=tmp_path / "run.json")
    world.step()
    recorder.after_step()
    recorder.abort()
    assert list(tmp_path.iterdir()) == []
