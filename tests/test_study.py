"""The parts of a study: paths into a level, the plan, one run's measures, results, statistics."""

import copy
import math

import numpy as np
import pytest

from tests.conftest import LEVELS
from tests.study_util import WANDER_LEVEL
from vehicles.errors import InputError
from vehicles.level.io import level_from_data, load_level, parse_level
from vehicles.level.solution import apply_solution, check_solution
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.run.summary import summarise as summary_of
from vehicles.study.execute import run_tasks
from vehicles.study.measures import RunResult, Task, run_task
from vehicles.study.paths import PathError, assign, parse_vary
from vehicles.study.plan import make_plan
from vehicles.study.plot import axis_values
from vehicles.study.pool import PoolBackend
from vehicles.study.results import read_results, write_results
from vehicles.study.stats import summarise
from vehicles.world import World

PATH_FINDING = LEVELS / "paper-path-finding.toml"


def level_data(level):
    return level.model_dump(mode="json", by_alias=True, exclude_none=True)


def test_a_vary_reads_each_value_as_toml():
    vary = parse_vary('seeker.avoid.range=[0, 25];[0,80] ; 3.5;"far";true')
    assert vary.path == "seeker.avoid.range"
    assert vary.values == ([0, 25], [0, 80], 3.5, "far", True)
    assert vary.texts == ("[0, 25]", "[0, 80]", "3.5", '"far"', "true")


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("seeker.avoid.range", "expected PATH=V1;V2"),
        ("=1;2", "expected PATH=V1;V2"),
        ("seeker..range=1", "expected names joined by dots"),
        ("seeker.avoid.range=1;;2", "an empty value"),
        ("seeker.avoid.range=[0,", "is not a TOML value"),
    ],
)
def test_a_vary_that_cannot_be_read_says_why(text, reason):
    with pytest.raises(PathError, match=reason):
        parse_vary(text)


def test_each_path_form_sets_the_value_it_names():
    data = level_data(load_level(PATH_FINDING))
    assign(data, "seeker.avoid.range", [0, 60], NODE_TYPES)
    assign(data, "seeker.left_range.range", [0, 90], NODE_TYPES)
    assign(data, "seeker.left_motor.gain", 12, NODE_TYPES)
    assign(data, "seeker.left_blue.filter.tolerance", 0.5, NODE_TYPES)
    assign(data, "world.max_speed", 150, NODE_TYPES)
    seeker = data["blueprints"]["seeker"]
    assert next(n for n in seeker["network"]["nodes"] if n["id"] == "avoid")["range"] == [0, 60]
    assert seeker["sensors"][2]["range"] == [0, 90]
    assert seeker["sensors"][3]["range"] == [0, 150]  # the other distance sensor is untouched
    assert seeker["effectors"][0]["gain"] == 12
    assert seeker["sensors"][0]["filter"]["tolerance"] == 0.5
    assert data["world"]["max_speed"] == 150


def test_a_node_parameter_reaches_the_private_networks_of_the_blueprints_vehicles():
    data = level_data(load_level(PATH_FINDING))
    data["vehicles"][1]["network"] = copy.deepcopy(data["blueprints"]["seeker"]["network"])
    assign(data, "seeker.avoid.steepness", 4, NODE_TYPES)
    private = data["vehicles"][1]["network"]["nodes"]
    assert next(n for n in private if n["id"] == "avoid")["steepness"] == 4


@pytest.mark.parametrize(
    ("path", "reason"),
    [
        ("seekr.avoid.range", "no blueprint 'seekr'"),
        ("seeker.avoidx.range", "no node, sensor or effector 'avoidx'"),
        ("seeker.avoid.rang", "node avoid (type avoid) has no parameter 'rang'"),
        ("seeker.left_range.rnge", "sensor left_range has no field 'rnge'"),
        ("seeker.left_range.name", "has no field 'name'"),
        ("seeker.left_range.filter.tolerance", "there is no table 'filter'"),
        ("world.gravity", "world has no key 'gravity'"),
        ("seeker.avoid", "expected BLUEPRINT.NODE.PARAM"),
    ],
)
def test_a_path_that_names_nothing_says_what_there_is(path, reason):
    data = level_data(load_level(PATH_FINDING))
    with pytest.raises(PathError, match=reason.replace("(", r"\(").replace(")", r"\)")):
        assign(data, path, 1, NODE_TYPES)


def test_the_plan_runs_every_combination_once_per_seed_in_order():
    level = load_level(PATH_FINDING)
    varies = [
        parse_vary("seeker.avoid.range=[0, 25];[0, 80]"),
        parse_vary("world.max_speed=150;200"),
    ]
    plan = make_plan(level, "pf.toml", varies, [4, 9], steps=10)
    assert plan.paths == ("seeker.avoid.range", "world.max_speed")
    assert [(t.values, t.seed) for t in plan.tasks] == [
        (values, seed)
        for values in [
            ("[0, 25]", "150"),
            ("[0, 25]", "200"),
            ("[0, 80]", "150"),
            ("[0, 80]", "200"),
        ]
        for seed in (4, 9)
    ]
    assert [t.index for t in plan.tasks] == list(range(8))
    last = parse_level(plan.tasks[-1].level_text)
    assert last.world.max_speed == 200
    assert last.blueprints["seeker"].network.node("avoid").params["range"] == [0, 80]


def test_without_seeds_each_combination_runs_with_its_own_world_seed():
    plan = make_plan(load_level(PATH_FINDING), "pf.toml", [parse_vary("world.seed=5;6")], None)
    assert [t.seed for t in plan.tasks] == [5, 6]


def test_a_value_the_schema_refuses_is_named_before_any_run():
    level = load_level(PATH_FINDING)
    varies = [parse_vary("seeker.avoid.steepness=2;50")]
    with pytest.raises(InputError) as caught:
        make_plan(level, "pf.toml", varies, [0])
    assert caught.value.first_line == (
        "pf.toml: blueprints.seeker.network.nodes[1].steepness: expected a number of at most 20,"
        " got 50 (with --vary seeker.avoid.steepness=50)"
    )


def test_a_path_given_twice_is_refused():
    varies = [parse_vary("world.seed=1"), parse_vary("world.seed=2")]
    with pytest.raises(InputError, match="given more than once"):
        make_plan(load_level(PATH_FINDING), "pf.toml", varies, [0])


def _straight_run(level_text, seed, steps):
    """The reference: the world stepped by hand to its goal's decision, with path lengths
    summed here by hand."""
    world = World(parse_level(level_text), seed=seed)
    vehicles = [o.body_index for o in world.moving if o.role == "vehicle"]
    lengths = np.zeros(len(vehicles))
    last = world.bodies.position[vehicles].copy()

    def after_step():
        nonlocal last
        now = world.bodies.position[vehicles].copy()
        lengths[:] += np.sqrt(((now - last) ** 2).sum(axis=1))
        last = now

    for _ in range(steps):
        world.step()
        after_step()
        if world.decided:
            break
    return summary_of(world), lengths, world


def test_a_run_measures_steps_collisions_paths_and_the_distance_left():
    task = Task(0, ("x",), 2, WANDER_LEVEL, "wander.toml", steps=120)
    result = run_task(task)
    outcome, lengths, world = _straight_run(WANDER_LEVEL, 2, 120)
    assert result.error == ""
    assert (result.outcome, result.steps, result.collisions) == (
        outcome.goal,
        outcome.steps,
        outcome.collisions,
    )
    assert result.path_mean == pytest.approx(lengths.mean(), rel=1e-12)
    assert result.path_max == pytest.approx(lengths.max(), rel=1e-12)
    assert result.path_max > 10  # the random kicks really moved them
    # home is a circle of radius 60 at (520, 200): the distance left is geometry.
    expected = [max(0.0, math.dist(world.pose(n)[0], (520, 200)) - 60) for n in ("w1", "w2")]
    assert result.goal_distance == pytest.approx(np.mean(expected), rel=1e-9)
    assert result.time_to_goal is None and not result.met


def test_time_to_goal_is_the_simulated_time_when_the_goal_is_met():
    text = PATH_FINDING.read_text()
    result = run_task(Task(0, (), 7, text, "pf.toml"))
    assert result.met and result.reason == "reached goal"
    assert result.time_to_goal == pytest.approx(result.steps * 0.02)
    assert result.goal_distance is not None


@pytest.mark.slow
def test_a_run_that_fails_in_a_worker_is_a_row_with_its_error():
    good = Task(0, ("1",), 1, WANDER_LEVEL, "wander.toml", steps=20)
    broken = Task(1, ("2",), 1, WANDER_LEVEL.replace("time_step = 0.02", "time_step = -1"), "w")
    results = []
    run_tasks([good, broken], PoolBackend(2), results.append)
    by_values = {r.values: r for r in results}
    assert set(by_values) == {("1",), ("2",)}
    assert (by_values[("1",)].outcome, by_values[("1",)].steps) == ("running", 20)
    assert by_values[("2",)].outcome == "error"
    assert "world.time_step: expected a number above 0" in by_values[("2",)].error


def test_results_read_back_exactly_as_written(tmp_path):
    rows = [run_task(Task(0, ("[0, 25]",), s, WANDER_LEVEL, "w", steps=30)) for s in (0, 1)] + [
        RunResult(("[0, 80]",), 0, "error", error="worker failed: boom, badly")
    ]
    path = tmp_path / "r.csv"
    write_results(path, ["seeker.avoid.range"], rows)
    assert read_results(path, ["seeker.avoid.range"]) == rows
    assert read_results(tmp_path / "missing.csv", ["x"]) == []


def test_results_of_another_sweep_are_refused(tmp_path):
    path = tmp_path / "r.csv"
    write_results(path, ["world.seed"], [])
    with pytest.raises(InputError) as caught:
        read_results(path, ["seeker.avoid.range"])
    assert caught.value.first_line.startswith(f"{path}: line 1: expected the columns")


def test_a_solution_rewires_the_blueprint_and_a_vehicle_with_its_own_network_keeps_it():
    level = load_level(PATH_FINDING)
    data = level_data(level)
    data["vehicles"][0]["network"] = copy.deepcopy(data["blueprints"]["seeker"]["network"])
    level = level_from_data(data, "pf")
    network = level.blueprints["seeker"].network.with_params("avoid", range=[0, 80])
    check_solution(level, network, "solution.toml")
    solved = apply_solution(level, network)
    assert solved.blueprints["seeker"].network == network
    first = solved.vehicles[0]  # its own network (read as a fork) is its own still
    assert first.fork == first.name and solved.forks[first.name] == level.forks[first.name]


def test_a_solution_that_does_not_fit_names_the_problem():
    level = load_level(PATH_FINDING)
    network = Network.model_validate({"connections": [{"from": "nose", "to": "left_motor"}]})
    with pytest.raises(InputError) as caught:
        check_solution(level, network, "solution.toml")
    assert caught.value.first_line.startswith("solution.toml: connections[0]")
    assert "nose" in caught.value.first_line


def test_statistics_are_over_the_seeds_of_each_combination():
    def result(values, seed, steps, met):
        return RunResult(values, seed, "met" if met else "failed", steps=steps)

    rows = [result(("a",), 0, 10, True), result(("a",), 1, 20, False), result(("b",), 0, 5, True)]
    rows.append(RunResult(("b",), 1, "error", error="x"))
    a, b = summarise(rows, [("a",), ("b",)])
    assert (a.runs, a.met, a.errors, a.success_rate) == (2, 1, 0, 0.5)
    assert a.measures["steps"].mean == 15 and a.measures["steps"].sd == pytest.approx(math.sqrt(50))
    assert (b.runs, b.errors, b.success_rate, b.measures["steps"].sd) == (2, 1, 1.0, 0.0)
    assert a.measures["time_to_goal"] is None


def test_the_plot_axis_is_the_element_of_a_range_that_varies():
    assert axis_values(["[0, 25]", "[0, 80]"], "p") == ([25.0, 80.0], "p[1]", None)
    assert axis_values(["1", "2.5"], "p") == ([1.0, 2.5], "p", None)
    assert axis_values(['"a"', '"b"'], "p") == ([0.0, 1.0], "p", ['"a"', '"b"'])
