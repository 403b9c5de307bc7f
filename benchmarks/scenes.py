"""Large generated worlds for the benchmarks, built through the level schema like any level."""

from __future__ import annotations

import numpy as np

from vehicles.level.io import level_from_data
from vehicles.level.schema import LevelSpec

WORLD_SIZE = 4000.0  # world units, square
OBSTACLES = 50
BEACONS = 8  # blue regions the vehicles' eyes seek
VEHICLE_RADIUS = 6.0
EYE_RANGE = 400.0  # world units
NEAR_RANGE = 60.0  # world units


def crowd_level(vehicles: int, seed: int = 1) -> LevelSpec:
    """``vehicles`` seekers, each with two quality eyes and one proximity sensor wired through
    love, avoid and arbitrate nodes to two motors, among 50 box obstacles and 8 blue beacons
    in a 4,000 x 4,000 world."""
    rng = np.random.default_rng(seed)
    margin = 100.0
    obstacles = [
        {
            "name": f"rock{i}",
            "shape": {"box": [float(w), float(h)]},
            "position": [float(x), float(y)],
            "heading": float(a),
        }
        for i, (x, y, w, h, a) in enumerate(
            zip(
                rng.uniform(margin, WORLD_SIZE - margin, OBSTACLES),
                rng.uniform(margin, WORLD_SIZE - margin, OBSTACLES),
                rng.uniform(30, 120, OBSTACLES),
                rng.uniform(30, 120, OBSTACLES),
                rng.uniform(0, 90, OBSTACLES),
                strict=True,
            )
        )
    ]
    beacons = [
        {
            "name": f"beacon{i}",
            "shape": {"circle": 40.0},
            "colour": "#2040ff",
            "position": [float(x), float(y)],
        }
        for i, (x, y) in enumerate(rng.uniform(margin, WORLD_SIZE - margin, (BEACONS, 2)))
    ]
    eye = {
        "kind": "quality",
        "range": [0, EYE_RANGE],
        "angle": 80,
        "filter": {"colour": "#2040ff", "tolerance": 0.3},
    }
    # The proximity sensor reads 1 - d / NEAR_RANGE; the wires into avoid turn that back into
    # a distance, NEAR_RANGE * (1 - p), with their scale and offset (paper 2.3).
    to_distance = {"scale": -NEAR_RANGE, "offset": NEAR_RANGE}
    blueprint = {
        "shape": {"circle": VEHICLE_RADIUS},
        "sensors": [
            {"name": "left_eye", "position": [5, 3], "orientation": 30, **eye},
            {"name": "right_eye", "position": [5, -3], "orientation": -30, **eye},
            {
                "name": "near",
                "kind": "proximity",
                "position": [6, 0],
                "range": [0, NEAR_RANGE],
                "angle": 60,
            },
        ],
        "effectors": [
            {"name": "left_motor", "position": [-5, 4], "gain": 40, "limit": 100},
            {"name": "right_motor", "position": [-5, -4], "gain": 40, "limit": 100},
        ],
        "network": {
            "nodes": [
                {"id": "love", "type": "love", "revolute_scale": 0.5, "angular_threshold": 5},
                {"id": "avoid", "type": "avoid", "range": [0, NEAR_RANGE], "forward_scale": 0.5},
                {"id": "arbitrate", "type": "arbitrate", "groups": ["avoid", "seek"]},
            ],
            "connections": [
                {"from": "left_eye", "to": "love.in0"},
                {"from": "right_eye", "to": "love.in1"},
                {"from": "near", "to": "avoid.in0", **to_distance},
                {"from": "near", "to": "avoid.in1", **to_distance},
                {"from": "love.out0", "to": "arbitrate.seek0"},
                {"from": "love.out1", "to": "arbitrate.seek1"},
                {"from": "avoid.out0", "to": "arbitrate.avoid0"},
                {"from": "avoid.out1", "to": "arbitrate.avoid1"},
                {"from": "arbitrate.out0", "to": "left_motor"},
                {"from": "arbitrate.out1", "to": "right_motor"},
            ],
        },
    }
    positions = rng.uniform(margin, WORLD_SIZE - margin, (vehicles, 2))
    headings = rng.uniform(-180, 180, vehicles)
    data = {
        "format": "vehicles-level",
        "version": 1,
        "name": f"crowd of {vehicles}",
        "world": {"size": [WORLD_SIZE, WORLD_SIZE], "time_step": 0.02, "max_speed": 200},
        "obstacles": obstacles,
        "regions": beacons,
        "blueprints": {"seeker": blueprint},
        "vehicles": [
            {
                "name": f"v{i}",
                "blueprint": "seeker",
                "position": [float(x), float(y)],
                "heading": float(h),
            }
            for i, ((x, y), h) in enumerate(zip(positions, headings, strict=True))
        ],
    }
    return level_from_data(data, f"<crowd {vehicles}>")
