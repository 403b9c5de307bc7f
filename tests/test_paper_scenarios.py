"""The paper's scenarios (section 4), checked from their traces."""

import numpy as np
import pytest

from tests.conftest import LEVELS
from vehicles.level import load_level
from vehicles.network.model import Network
from vehicles.run.service import Run
from vehicles.run.trace import TraceRecorder
from vehicles.world import World

# The eight obstacles of the path-finding level stand on a line through (500, 400) along
# (-0.6, 0.8), at -350 ... 350 along it, each 50 wide.
LINE_CENTRE = np.array([500.0, 400.0])
ALONG = np.array([-0.6, 0.8])
ACROSS = np.array([0.8, 0.6])
LINE_HALF_LENGTH = 350.0 + 25.0
GOAL_BOX = (840.0, 640.0, 960.0, 760.0)


def traced(level, steps):
    world = World(level)
    recorder = TraceRecorder(world, "<test>")
    summary = Run.going_on(world, observers=[recorder.observe]).finish(steps)
    return recorder.finish(summary.as_dict())


def paths(trace, names=None):
    names = names or [o["name"] for o in trace["objects"]]
    return {n: np.array([s["objects"][n]["position"] for s in trace["steps"]]) for n in names}


def crossing(path):
    """Where along the obstacle line a path first crosses it (None if it never does)."""
    side = np.sign((path - LINE_CENTRE) @ ACROSS)
    changes = np.flatnonzero(side[:-1] != side[1:])
    return None if not len(changes) else float((path[changes[0]] - LINE_CENTRE) @ ALONG)


def length_to_goal(path):
    x0, y0, x1, y1 = GOAL_BOX
    inside = np.flatnonzero(
        (path[:, 0] > x0) & (path[:, 0] < x1) & (path[:, 1] > y0) & (path[:, 1] < y1)
    )
    assert len(inside), "never reached the goal"
    return float(np.linalg.norm(np.diff(path[: inside[0] + 1], axis=0), axis=1).sum())


def path_finding(avoid_range):
    level = load_level(LEVELS / "paper-path-finding.toml")
    seeker = level.blueprints["seeker"]
    network = seeker.network.with_params("avoid", range=[0, avoid_range])
    goal = level.goal.model_copy(update={"time_limit": 120.0})
    return level.model_copy(
        update={
            "blueprints": {"seeker": seeker.model_copy(update={"network": network})},
            "goal": goal,
        }
    )


def test_path_finding_a_short_avoid_range_passes_between_the_obstacles():
    level = load_level(LEVELS / "paper-path-finding.toml")
    assert level.blueprints["seeker"].network.node("avoid").params["range"] == [0, 25]
    trace = traced(level, 3000)
    assert trace["outcome"]["goal"] == "met"
    for name, path in paths(trace).items():
        where = crossing(path)
        assert where is not None and abs(where) < LINE_HALF_LENGTH, name


def test_path_finding_a_long_avoid_range_takes_the_long_way_around():
    short = paths(traced(path_finding(25), 6000))
    long = paths(traced(path_finding(50), 6000))  # twice the range: more than the gaps' half
    for name, path in long.items():
        where = crossing(path)
        assert where is None or abs(where) > LINE_HALF_LENGTH, name  # never between them
    short_length = np.mean([length_to_goal(p) for p in short.values()])
    long_length = np.mean([length_to_goal(p) for p in long.values()])
    assert long_length > 1.3 * short_length


@pytest.fixture(scope="module")
def attraction():
    trace = traced(load_level(LEVELS / "paper-attraction.toml"), 3000)
    return trace, paths(trace)


def test_attraction_the_cubes_cycle_under_constant_forces(attraction):
    _, p = attraction
    for name in ("cube_west", "cube_east"):
        path = p[name][500:]
        centre = path.mean(axis=0)
        radius = np.linalg.norm(path - centre, axis=1)
        assert radius.mean() == pytest.approx(60, rel=0.1), name  # 48 units/s at 0.8 rad/s
        assert radius.std() < 0.1 * radius.mean(), name  # a steady circle


def test_attraction_the_wanderer_circles_among_the_blocks(attraction):
    trace, p = attraction
    path = p["wanderer"][250:]
    assert path[:, 0].min() > 300 and path[:, 0].max() < 700
    assert path[:, 1].min() > 200 and path[:, 1].max() < 600
    headings = np.unwrap(np.radians([s["objects"]["wanderer"]["heading"] for s in trace["steps"]]))
    assert abs(headings[-1] - headings[250]) > 2 * 2 * np.pi  # round and round, twice or more
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).sum() > 1500  # and always moving


def test_attraction_the_followers_chase_only_the_moving_cubes(attraction):
    _, p = attraction
    cubes = np.stack([p["cube_west"], p["cube_east"]])
    for name in ("follower1", "follower2", "follower3"):
        nearest = np.linalg.norm(cubes - p[name][None], axis=2).min(axis=0)
        assert nearest[0] > 300, name  # they start far from the cubes
        assert np.median(nearest[1000:]) < 100, name  # and stay with them


STILL = 0.01  # world units per step: a seeker moving less than this stands still
LONGEST_STILL = 50  # steps (1 s): no seeker stands still longer


def figure_5_at_defaults(avoid_range, dynamics):
    """The paper's Figure 5 network (love + avoid + arbitrate, avoid first) in the path-finding
    world with every parameter at its default but the avoid range."""
    level = load_level(LEVELS / "paper-path-finding.toml")
    seeker = level.blueprints["seeker"]
    network = Network.model_validate(
        {
            "nodes": [
                {"id": "love", "type": "love"},
                {"id": "avoid", "type": "avoid", "range": [0, avoid_range]},
                {"id": "arbitrate", "type": "arbitrate"},
            ],
            "connections": seeker.network.model_dump(by_alias=True)["connections"],
        }
    )
    world = level.world.model_copy(update={"dynamics": dynamics})
    return level.model_copy(
        update={
            "blueprints": {"seeker": seeker.model_copy(update={"network": network})},
            "world": world,
        }
    )


@pytest.mark.parametrize("dynamics", ["first_order", "newtonian"])
@pytest.mark.parametrize("avoid_range", [25, 50])  # section 4.1: short, and long
def test_figure_5_network_at_its_defaults_finds_its_way_without_stalling(avoid_range, dynamics):
    world = World(figure_5_at_defaults(avoid_range, dynamics))
    names = [v.name for v in world.level.vehicles]
    last = {n: np.array(world.pose(n)[0]) for n in names}
    still = dict.fromkeys(names, 0)
    longest = dict.fromkeys(names, 0)

    def after_step(_world):
        for n in names:
            here = np.array(world.pose(n)[0])
            still[n] = still[n] + 1 if np.linalg.norm(here - last[n]) < STILL else 0
            longest[n] = max(longest[n], still[n])
            last[n] = here

    outcome = Run.going_on(world, observers=[after_step]).finish(3000)
    assert outcome.goal == "met", (outcome.reason, {n: last[n].round(1) for n in names})
    assert max(longest.values()) <= LONGEST_STILL, longest
