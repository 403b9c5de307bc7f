"""The ghost of the future: both futures run on copies by the run service, and are the futures
the world then really takes (bit for bit from a copy made without contacts, within the
documented difference from one made during a contact)."""

import re
import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import LEVELS, ROOT
from vehicles.commands import AddObject, EditNetwork, Session
from vehicles.commands.script import ScriptRefusedError
from vehicles.explain.ghost import CONTACT_DRIFT, Foresight, steps_ahead
from vehicles.level.io import load_level
from vehicles.level.solution import apply_solution, load_solution
from vehicles.network.edits import MoveIcon, Mute, SetParams
from vehicles.replay.playback import copies_exactly
from vehicles.run.service import Run

STEPS = 250  # 5 s at the levels' 0.02 s step


def campaign(name, steps):
    """A campaign level played with its reference solution for ``steps`` steps."""
    level = load_level(LEVELS / "campaign" / f"{name}.toml")
    level = apply_solution(level, load_solution(level, LEVELS / "solutions" / f"{name}.toml"))
    session = Session(level)
    session.world.step(steps)
    return session.world


def real_future(world, change=(), steps=STEPS):
    """Apply ``change`` to ``world`` itself and run it as the live run does; its paths."""
    run = Run(Session.going_on(world.origin, world))
    for command in change:
        run.do(command)
    names = [o.name for o in world.moving]
    paths = [world.bodies.position.copy()]
    run.observers.append(lambda w: paths.append(w.bodies.position.copy()))
    run.step(steps)
    return names, np.array(paths)


def avoid_range(value, vehicle="rover"):
    return [EditNetwork(vehicle, SetParams("avoid", {"range": [0, value]}), scope="blueprint")]


def test_the_ghost_is_the_future_the_world_then_takes():
    world = campaign("11-traffic", 100)
    assert copies_exactly(world)
    before = world.state_hash()
    ghost = Foresight().ghost(world, avoid_range(30))
    assert world.state_hash() == before and world.step_count == 100  # the world is untouched
    assert ghost.without.made == ghost.with_change.made == STEPS
    for future, change in ((ghost.without, ()), (ghost.with_change, avoid_range(30))):
        names, paths = real_future(campaign("11-traffic", 100), change)
        assert list(future.names) == names
        assert np.array_equal(future.paths, paths)


def test_the_paths_part_where_the_real_futures_part():
    world = campaign("11-traffic", 100)
    ghost = Foresight().ghost(world, avoid_range(30))
    names, without = real_future(campaign("11-traffic", 100))
    _, with_change = real_future(campaign("11-traffic", 100), avoid_range(30))
    rover = names.index("rover")
    differs = np.flatnonzero((without != with_change).any(axis=2)[:, rover])
    assert ghost.parted["rover"] == 100 + differs[0]
    assert all(ghost.parted[name] is None for name in names if name.startswith("cube"))
    assert ghost.first == ghost.parted["rover"]


def test_the_future_without_the_change_is_kept_while_only_the_change_varies():
    world = campaign("10-narrow-gap", 100)
    foresight = Foresight()
    first = foresight.ghost(world, avoid_range(20, "seeker"))
    second = foresight.ghost(world, avoid_range(30, "seeker"))
    assert second.without is first.without
    assert second.with_change is not first.with_change
    world.step()
    assert foresight.ghost(world, avoid_range(30, "seeker")).without is not first.without
    kept = foresight.without(world)
    Session.going_on(world.origin, world).do(EditNetwork("seeker", Mute(node="avoid")))
    assert foresight.without(world) is not kept  # the same step and state, another network


def test_a_change_that_leaves_the_world_as_it_was_runs_no_future():
    world = campaign("10-narrow-gap", 100)
    current = world.network_of("seeker").node("avoid").params["range"]
    foresight = Foresight()
    ghost = foresight.ghost(world, avoid_range(current[1], "seeker"))
    assert ghost.with_change is ghost.without and ghost.first is None
    layout_only = foresight.ghost(world, [EditNetwork("seeker", MoveIcon("avoid", (5, 5)))])
    assert layout_only.first is None  # the editor's layout is no part of the future


def test_a_future_stops_at_the_step_its_goal_is_decided():
    decided = Run.going_on(campaign("11-traffic", 0)).finish().steps  # the run on its own
    start = decided - 100
    world = campaign("11-traffic", start)
    ghost = Foresight().ghost(world, avoid_range(60))
    without = ghost.without
    made = decided - start
    assert without.summary.met and without.made == made and without.summary.steps == decided
    assert np.isnan(without.paths[without.made + 1 :]).all()
    assert not np.isnan(without.paths[: without.made + 1]).any()


def test_an_object_the_change_adds_parts_at_the_start():
    world = campaign("11-traffic", 100)
    crate = {"name": "crate", "position": [500.0, 150.0], "shape": {"box": [20.0, 20.0]}}
    ghost = Foresight(seconds=1.0).ghost(world, [AddObject("prop", crate)])
    assert ghost.parted["crate"] == 100 and ghost.first == 100
    assert "crate" not in ghost.without.names
    assert ghost.with_change.path("crate").shape == (steps_ahead(world, 1.0) + 1, 2)


def test_a_refused_change_is_said():
    world = campaign("11-traffic", 100)
    with pytest.raises(ScriptRefusedError):
        Foresight().ghost(world, [EditNetwork("rover", SetParams("nobody", {"range": [0, 9]}))])


def test_a_ghost_from_a_copy_made_during_a_contact_stays_within_the_documented_difference():
    session = Session(load_level(LEVELS / "paper-path-finding-transfer.toml"))
    world = session.world
    world.step(190)
    drifts = []
    while len(drifts) < 6 and world.step_count < 400:
        world.step(5)
        if copies_exactly(world):
            continue
        ghost = Foresight().ghost(world, [])
        twin = Session(world.origin)
        twin.world.step(world.step_count)
        _, real = real_future(twin.world)
        drifts.append(float(np.abs(ghost.without.paths - real).max()))
    assert len(drifts) == 6
    assert max(drifts) <= CONTACT_DRIFT
    assert drifts.count(0.0) >= 3  # most copies made during a contact go on exactly


@pytest.mark.slow
def test_the_benchmark_runs_small_and_ends_with_its_line():
    out = subprocess.run(
        [sys.executable, "-m", "benchmarks.ghost", "--tiny"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    last = out.stdout.strip().splitlines()[-1]
    assert re.fullmatch(r"ghost: level=10-narrow-gap steps=25 ms=[\d.]+ cold_ms=[\d.]+", last)
