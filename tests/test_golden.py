"""A fixed level and seed give a fixed state hash after N steps, in a fresh process, whatever
the hash seed of Python's dicts and sets.

The hash pins the laws: when a sensing, network or dynamics law is changed on purpose, run
``python -m tests.test_golden`` and put the hash it prints into GOLDEN_HASH (and say so in the
change); any other change of the hash is a determinism bug.
"""

import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT

LEVEL = "levels/paper-path-finding.toml"
SEED = 7
STEPS = 300
# The state after STEPS steps of the level with SEED: a change to any law of the simulation
# changes it, and then this value is changed on purpose (last: avoid's urgency is 1 at the
# edge of its range, see vehicles/network/nodes/avoid.py).
GOLDEN_HASH = "42a5f3c730a6b495d8a6b1598423c83d319176065160cd5dccd8f870069ab515"

SCRIPT = f"""
from vehicles.level import load_level
from vehicles.world import World
world = World(load_level({LEVEL!r}), seed={SEED})
world.step({STEPS})
print(world.state_hash())
"""


def hash_in_fresh_process(hash_seed: str) -> str:
    env = {**os.environ, "PYTHONHASHSEED": hash_seed}
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT], cwd=ROOT, capture_output=True, text=True, env=env
    )
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


@pytest.mark.slow
@pytest.mark.parametrize("hash_seed", ["0", "1", "4242"])
def test_the_golden_level_gives_the_golden_hash(hash_seed):
    assert hash_in_fresh_process(hash_seed) == GOLDEN_HASH


if __name__ == "__main__":
    print(hash_in_fresh_process("0"))
