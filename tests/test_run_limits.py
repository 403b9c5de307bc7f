"""Bounded runs: a level's work per step is estimated against the budget and refused over it
with what to change, commands may not push a running world over it, and a run's steps are
capped wherever they come in."""

import copy
import subprocess
import sys

import pytest

from tests.conftest import BASE_LEVEL, LEVELS, ROOT
from vehicles.commands import AddObject, CommandError, Retime, Session, SetNetwork
from vehicles.errors import InputError
from vehicles.level.budget import estimate
from vehicles.level.io import level_from_data, load_level
from vehicles.limits import MAX_STEPS, WORK_BUDGET
from vehicles.network.model import Network
from vehicles.resources import shipped_levels

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset


def crowd(count, sensors=1, reach=50.0, nodes=0, ticks=1, pulses=8, size=1000.0):
    """``count`` small vehicles in a grid, each with ``sensors`` distance sensors of range
    ``reach`` and a chain of ``nodes`` transfer nodes."""
    chain = [{"from": f"n{i}", "to": f"n{i + 1}"} for i in range(max(0, nodes - 1))]
    blueprint = {
        "shape": {"circle": 2.0},
        "sensors": [
            {"name": f"s{i}", "kind": "distance", "range": [0, reach]} for i in range(sensors)
        ],
        "effectors": [{"name": "m", "position": [-1, 0]}],
        "network": {
            "nodes": [{"id": f"n{i}", "type": "transfer"} for i in range(nodes)],
            "connections": chain,
        },
    }
    side = int(count**0.5) + 1
    data = copy.deepcopy(BASE_LEVEL)
    data["world"].update(size=[size, size], ticks_per_step=ticks, max_pulses=pulses, max_speed=50)
    data["blueprints"] = {"b": blueprint}
    data["vehicles"] = [
        {"name": f"v{i}", "blueprint": "b", "position": [10 + 8 * (i % side), 10 + 8 * (i // side)]}
        for i in range(count)
    ]
    return data


def refusal(data):
    with pytest.raises(InputError) as caught:
        level_from_data(data, "crowd.toml")
    return caught.value.render().splitlines()


def test_every_shipped_level_is_within_the_budget():
    for path in shipped_levels():
        assert estimate(load_level(path)).total <= WORK_BUDGET, path


def test_sensors_that_see_everything_are_refused_naming_the_range():
    lines = refusal(crowd(5000, sensors=4, reach=1e9))
    assert len(lines) == 1, lines
    assert lines[0].startswith("crowd.toml: blueprints.b.sensors[0].range: the work per motion")
    assert f"over the budget of {WORK_BUDGET:,}" in lines[0]
    assert "reaches past the world's diagonal" in lines[0] and "shorten" in lines[0]


def test_large_networks_pulsed_often_are_refused_naming_ticks_and_pulses():
    lines = refusal(crowd(10, nodes=512, ticks=64, pulses=64))
    assert len(lines) == 1 and lines[0].startswith("crowd.toml: blueprints.b.network: ")
    assert "64 ticks of up to 64 pulses" in lines[0] and "world.ticks_per_step" in lines[0]


def test_a_time_limit_longer_than_a_run_may_last_is_refused():
    data = crowd(1)
    data["regions"] = [{"name": "home", "shape": {"circle": 10}, "position": [500, 500]}]
    data["goal"] = {"region": "home", "time_limit": 1e9}
    lines = refusal(data)
    assert lines == [
        "crowd.toml: goal.time_limit: 1e+09 s is 50,000,000,000 motion steps of 0.02 s; a run"
        f" has at most {MAX_STEPS:,}: shorten the time limit or lengthen world.time_step"
    ]


def test_commands_may_not_push_a_running_world_over_the_budget():
    session = Session(level_from_data(crowd(4, nodes=512, ticks=64, pulses=64), "<crowd>"))
    world = session.world
    before = world.state_hash()
    vehicle = {"name": "v9", "blueprint": "b", "position": [300.0, 300.0]}
    with pytest.raises(CommandError, match="over the budget"):
        session.do(AddObject("vehicle", vehicle))
    small = Session(level_from_data(crowd(5, nodes=512), "<crowd>"))
    with pytest.raises(CommandError, match="over the budget"):
        small.do(Retime(ticks_per_step=64, max_pulses=64))
    assert small.world.spec.ticks_per_step == 1
    big = world.network_of("v0")
    doubled = Network.model_validate(
        {
            "nodes": [{"id": f"n{i}", "type": "transfer"} for i in range(512)],
            "connections": [
                {"from": f"n{i % 512}", "to": f"n{(i + 1) % 512}"} for i in range(2048)
            ],
        }
    )
    with pytest.raises(CommandError, match="would run a network of 2,560 nodes and wires"):
        session.do(SetNetwork("v0", doubled, "blueprint"))
    assert world.network_of("v0") == big and world.state_hash() == before


@pytest.mark.parametrize("steps", ["0", "-1", str(MAX_STEPS + 1)])
def test_a_run_or_a_sweep_of_more_steps_than_allowed_is_refused(steps, tmp_path):
    level = str(LEVELS / "braitenberg-2a.toml")
    for args in (
        ["run", level, "--steps", steps],
        [
            "sweep",
            level,
            "--vary",
            "world.seed=1",
            "--out",
            str(tmp_path / "r.csv"),
            "--steps",
            steps,
        ],
    ):
        out = subprocess.run(
            [sys.executable, "main.py", *args], cwd=ROOT, capture_output=True, text=True
        )
        assert out.returncode == 2
        assert (
            f"argument --steps: expected a whole number from 1 to {MAX_STEPS:,} (a run's length),"
            f" got '{steps}'" in out.stderr
        )
