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
# Changed on purpose (issue #13, the sensor read on both cores): a sensor's axis and its cone's
# edge rays are now the body's heading turned by the sensor's precomputed orientation and
# half-angle (rotation products) instead of sines and cosines of the summed angles, which moves
# the last bits of some readings (at most a few 1e-15 on the benchmark crowd; the read still
# agrees with the brute-force reference within 1e-9) and saves about 15% of the read.
GOLDEN_HASH = "8b6fed35f608e997e0357cd39791d88a09799746d707ce50f4f2b41875498372"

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


@pytest.mark.parametrize("hash_seed", ["0", "1", "4242"])
def test_the_golden_level_gives_the_golden_hash(hash_seed):
    assert hash_in_fresh_process(hash_seed) == GOLDEN_HASH


if __name__ == "__main__":
    print(hash_in_fresh_process("0"))
