"""The annotated example in levels/README.md is a valid level and runs."""

import re

from tests.conftest import LEVELS
from vehicles.level.io import parse_level
from vehicles.world import World


def test_the_annotated_example_level_is_valid_and_runs():
    text = (LEVELS / "README.md").read_text()
    blocks = re.findall(r"```toml\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1
    level = parse_level(blocks[0], "levels/README.md")
    world = World(level)
    world.step(100)
    assert world.pose("scout")[0][0] > 100  # it drove off toward home
    assert {v.name for v in level.vehicles} == {"scout", "loner"}
    loner = level.vehicles[1]  # its own network, read as a fork named after it
    assert loner.fork == "loner" and level.forks["loner"].network.nodes
    assert level.props[0].network.nodes


def test_the_documented_limits_are_the_enforced_ones():
    from vehicles import limits as run_limits
    from vehicles.campaign.progress import MAX_ATTEMPTS
    from vehicles.errors import MAX_SHOWN
    from vehicles.frontend.export import MAX_FPS, MAX_FRAMES
    from vehicles.level import budget, schema
    from vehicles.network import model, signals
    from vehicles.network.nodes.transfer import MAX_POINTS
    from vehicles.reading import (
        MAX_DEPTH,
        MAX_FILE_BYTES,
        MAX_REPLAY_BYTES,
        MAX_REPLAY_VALUES,
        MAX_STRING,
        MAX_VALUES,
    )

    text = (LEVELS / "README.md").read_text()
    limits = text[text.index("## Limits") :]
    expected = [
        f"{MAX_FILE_BYTES // 1024} KiB ({MAX_FILE_BYTES:,} bytes)",
        f"| {MAX_DEPTH} deep |",
        f"| {MAX_VALUES:,} |",
        f"| {MAX_STRING:,} characters",
        f"| {schema.MAX_OBJECTS:,} each |",
        f"| blueprints | {schema.MAX_BLUEPRINTS} |",
        f"| {schema.MAX_SENSORS} each |",
        f"| tags of an object | {schema.MAX_TAGS} |",
        f"| {model.MAX_NODES} / {model.MAX_CONNECTIONS:,} / {model.MAX_PARAMS} |",
        f"| points of a transfer function | {MAX_POINTS} |",
        f"| vertices of a polygon | {schema.MAX_POLYGON_VERTICES} |",
        f"| {schema.MAX_PULSES_LIMIT} / {schema.MAX_TICKS_PER_STEP} |",
        f"±{signals.SIGNAL_LIMIT:,.0f}",
        f"| {run_limits.WORK_BUDGET:,} units |",
        f"a replay's end) | {run_limits.MAX_STEPS:,} |",
        f"| {MAX_REPLAY_BYTES // 2**20} MiB ({MAX_REPLAY_BYTES:,} bytes) |",
        f"| values in one replay | {MAX_REPLAY_VALUES:,} |",
        f"| {run_limits.MAX_COMMANDS:,} / {run_limits.MAX_HASHES:,} |",
        f"| {run_limits.MAX_RUNS:,} |",
        f"| {MAX_FRAMES:,} / {MAX_FPS} |",
        f"`progress.json` | {MAX_ATTEMPTS} |",
        f"prints the first {MAX_SHOWN} and a count",
        f"within its range, {budget.SENSE_UNITS} units each",
        f"each moving body costs {budget.BODY_UNITS} units",
    ]
    missing = [e for e in expected if e not in limits]
    assert missing == []
