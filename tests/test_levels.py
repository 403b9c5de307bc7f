"""Level files: every shipped level loads and runs; bad files are refused with a clear path."""

import subprocess
import sys

import pytest

from tests.conftest import DATA, LEVELS, ROOT
from vehicles.errors import InputError
from vehicles.level import load_level, save_level
from vehicles.level.io import level_to_toml, parse_level
from vehicles.resources import shipped_levels
from vehicles.world import World

SHIPPED = shipped_levels() + sorted((LEVELS / "campaign").glob("*.toml"))


def test_levels_are_shipped():
    names = {p.stem for p in SHIPPED}
    assert {
        "paper-path-finding",
        "braitenberg-2a",
        "braitenberg-2b",
        "braitenberg-3a",
        "braitenberg-3b",
    } <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_level_loads_and_steps(path):
    world = World(load_level(path))
    start = world.state_hash()
    world.step(20)
    assert world.step_count == 20
    assert world.state_hash() != start


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_a_saved_level_loads_back_equal_and_runs_the_same(path, tmp_path):
    level = load_level(path)
    copy = tmp_path / path.name
    save_level(level, copy)
    again = load_level(copy)
    assert again == level
    a, b = World(level), World(again)
    a.step(50)
    b.step(50)
    assert a.state_hash() == b.state_hash()
    assert level_to_toml(again) == level_to_toml(level)


BAD = {
    "bad_toml": ("", "not valid TOML"),
    "bad_unknown_key": ("blueprints.seeker.wings", "unknown key"),
    "bad_node_type": ("blueprints.seeker.network.nodes[0].type", "unknown node type 'teleport'"),
    "bad_wrong_type": ("blueprints.seeker.mass", "expected a number, got 'heavy'"),
    "bad_nan": ("blueprints.seeker.mass", "expected a finite number, got nan"),
    "bad_inf": ("world.size[0]", "expected a finite number, got inf"),
    "bad_mass": ("blueprints.seeker.mass", "expected a number above 0, got -2"),
    "bad_into_sensor": ("blueprints.seeker.network.connections[1].to", "sensors have no inputs"),
    "bad_out_of_effector": (
        "blueprints.seeker.network.connections[0].from",
        "effectors have no outputs",
    ),
    "bad_port": ("blueprints.seeker.network.connections[1].from", "has no output 'result'"),
    "bad_range": ("blueprints.seeker.sensors[0].range", "maximum 20 is below minimum 40"),
    "bad_outside": ("vehicles[0].position", "must lie inside the world"),
    "bad_speed": ("world.max_speed", "without tunnelling"),
    "bad_blueprint_ref": ("vehicles[0].blueprint", "no blueprint named 'hunter'"),
    "bad_version": ("version", "expected 1, got 7"),
    "bad_param": ("blueprints.seeker.network.nodes[0].slope", "unknown key"),
    "bad_points": ("blueprints.seeker.network.nodes[0].points", "x must not decrease"),
    "bad_transfer_step": (
        "blueprints.seeker.network.nodes[0].points",
        "at most two points may share an x (a step): points 1, 2 and 3 all have x=1",
    ),
    "bad_distance_falloff": (
        "blueprints.seeker.sensors[0]",
        "a distance sensor reads a distance, so it takes no falloff (got 0.5)",
    ),
    "bad_proximity_scale": (
        "blueprints.seeker.sensors[0]",
        "a proximity sensor is the inverse of distance, so its scale must be",
    ),
    "bad_duplicate_name": ("vehicles[0].name", "already used by obstacles[0]"),
    "bad_love_pairs": (
        "blueprints.seeker.network.nodes[0]",
        "wired inputs are in0, in1 and its wired outputs out0",
    ),
    "bad_arbitrate_priority": (
        "blueprints.seeker.network.nodes[0].priority",
        "lists seek more than once and leaves out avoid",
    ),
    "bad_node_value": (
        "blueprints.seeker.network.nodes[1].angular_threshold",
        "expected a number of at most 180, got 400",
    ),
    "bad_goal_region_outside": ("regions[0].position", "must lie inside the world"),
    "bad_goal_vehicle": ("goal.vehicles[0]", "no vehicle named 'ghost'"),
    "bad_goal_collisions": ("goal.max_collisions", "allow_collisions = false already allows"),
    "bad_constraint_node_type": ("constraints.node_types[1]", "unknown node type 'teleport'"),
    "bad_constraint_part": (
        "constraints.movable[1]",
        "blueprint 'seeker' has no sensor or effector named 'wheel'",
    ),
    "bad_constraint_fixed": ("constraints.fixed[0]", "has no node 'brain'"),
    "bad_constraint_start_budget": (
        "blueprints.seeker.network",
        "the starting network breaks the level's rules: 3 parts (1 node + 2 connections) is"
        " over the level's budget of 1",
    ),
    "bad_constraint_blueprint": ("constraints.blueprint", "no blueprint named 'hunter'"),
    "bad_constraint_keep": ("constraints.keep.brain", "has no node 'brain'"),
    "bad_constraint_keep_aspect": (
        "constraints.keep.f[0]",
        "expected 'parameters', 'inputs' or 'outputs', got 'colour'",
    ),
    "bad_constraint_count_order": ("constraints.counts.transfer", "at_most 1 is below at_least 3"),
    "bad_constraint_count_type": ("constraints.counts.teleport", "unknown node type 'teleport'"),
    "bad_constraint_count_start": (
        "blueprints.seeker.network.nodes",
        "the starting network breaks the level's rules: 1 transfer node is more than this level"
        " allows: none",
    ),
    "bad_constraint_count_unaddable": (
        "constraints.counts.love.at_least",
        "needs a love node, but node_types does not let the player add one",
    ),
    "bad_constraint_wires": ("constraints.wires.scale", "maximum 1 is below minimum 2"),
    "bad_constraint_wire_plain": (
        "constraints.wires.offset",
        "must allow offset 0, which every new wire starts with",
    ),
}


def test_every_bad_file_has_a_case():
    assert {p.stem for p in DATA.glob("bad_*.toml")} == set(BAD)


@pytest.mark.parametrize("name", sorted(BAD))
def test_a_bad_level_names_the_file_the_path_and_what_was_expected(name):
    path, expected = BAD[name]
    source = str(DATA / f"{name}.toml")
    with pytest.raises(InputError) as caught:
        load_level(source)
    error = caught.value
    assert len(error.problems) == 1, error.render()  # no follow-on noise
    line = error.render()
    prefix = f"{source}: {path}: " if path else f"{source}: "
    assert line.startswith(prefix), line
    assert expected in line


def test_the_good_base_of_the_bad_files_is_valid():
    load_level(DATA / "good_minimal.toml")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["bad_toml", "bad_into_sensor", "bad_nan"])
def test_the_command_line_reports_bad_files_with_status_2_and_no_traceback(name):
    path = f"tests/data/{name}.toml"
    for command in (["check", path], ["run", path]):
        out = subprocess.run(
            [sys.executable, "main.py", *command], cwd=ROOT, capture_output=True, text=True
        )
        assert out.returncode == 2
        assert "Traceback" not in out.stderr
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(path)


def test_a_missing_file_is_bad_input():
    with pytest.raises(InputError, match="cannot read the file"):
        load_level("levels/no-such-level.toml")


def test_several_problems_are_all_reported():
    text = (DATA / "good_minimal.toml").read_text()
    schema = text.replace("mass = 1.0", "mass = 0").replace("limit = 100", 'limit = "a lot"')
    with pytest.raises(InputError) as caught:
        parse_level(schema, "two.toml")
    assert {(p.path, p.message) for p in caught.value.problems} == {
        (("blueprints", "seeker", "mass"), "expected a number above 0, got 0"),
        (("blueprints", "seeker", "effectors", 0, "limit"), "expected a number, got 'a lot'"),
    }
    # the cross-checks, which run once the schema holds, also report everything they find
    checks = text.replace('name = "v"', 'name = "rock"').replace(
        '"f", to = "motor"', '"f", to = "wheel"'
    )
    with pytest.raises(InputError) as caught:
        parse_level(checks, "two.toml")
    paths = [p.path for p in caught.value.problems]
    assert ("vehicles", 0, "name") in paths
    assert any(path[:3] == ("blueprints", "seeker", "network") for path in paths)
    assert len(caught.value.render().splitlines()) == len(paths) >= 2


def test_saving_never_leaves_a_half_written_file(tmp_path, monkeypatch):
    level = load_level(DATA / "good_minimal.toml")
    target = tmp_path / "level.toml"
    target.write_text("old contents")

    def broken_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr("os.fsync", broken_fsync)
    with pytest.raises(OSError):
        save_level(level, target)
    assert target.read_text() == "old contents"
    assert [p.name for p in tmp_path.iterdir()] == ["level.toml"]
