"""Shared pieces of the sweep tests: a small level whose runs depend on the seed."""

from pathlib import Path

#: Two vehicles driven by random pulses (the world's seeded generator) toward a region: each seed
#: gives other paths, so comparing rows across backends compares real, seed-dependent runs.
WANDER_LEVEL = """
format = "vehicles-level"
version = 1
name = "Wander"

[world]
size = [600, 400]
time_step = 0.02
seed = 3

[[obstacles]]
name = "rock"
shape = { box = [40, 40] }
position = [300, 200]

[[regions]]
name = "home"
shape = { circle = 60 }
position = [520, 200]

[blueprints.wanderer]
shape = { circle = 8 }
sensors = [
  { name = "eye", kind = "distance", position = [8, 0], range = [0, 100], angle = 30 },
]
effectors = [
  { name = "left_motor", position = [-6, 5], direction = 0, gain = 60, limit = 200 },
  { name = "right_motor", position = [-6, -5], direction = 0, gain = 60, limit = 200 },
]

[blueprints.wanderer.network]
nodes = [
  { id = "left_kick", type = "random", probability = 0.3, magnitude = 1.0, hold = 4 },
  { id = "right_kick", type = "random", probability = 0.3, magnitude = 1.0, hold = 4 },
]
connections = [
  { from = "left_kick", to = "left_motor" },
  { from = "right_kick", to = "right_motor" },
]

[[vehicles]]
name = "w1"
blueprint = "wanderer"
position = [100, 150]

[[vehicles]]
name = "w2"
blueprint = "wanderer"
position = [100, 250]
heading = 10

[goal]
region = "home"
require = "any"
time_limit = 3
"""


def wander_level(folder: Path) -> Path:
    path = folder / "wander.toml"
    path.write_text(WANDER_LEVEL)
    return path
