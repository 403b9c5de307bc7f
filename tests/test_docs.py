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
    assert level.vehicles[1].network is not None and level.props[0].network.nodes
