"""Sensing memory is bounded: a crowd in which every sensor sees every object reads in memory
that grows with the sensors and the objects, never with the (sensor, object) pairs."""

import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT

VEHICLES = 1500
SENSORS = 2  # per vehicle, each with a range covering the whole world
PAIR_BYTES = 16  # even the leanest per-pair list (two int64 indices) would take this much
LIMIT_BYTES = 32 * 2**20

SCRIPT = f"""
import numpy as np
from vehicles.level.schema import QualityFilter, SensorSpec, ShapeSpec
from vehicles.sensing.bank import SensorBank
from vehicles.sensing.shapes import ShapeEntry, ShapeTable

def bank(count):
    rng = np.random.default_rng(3)
    position = rng.uniform(50, 950, (count, 2))
    entries = [
        ShapeEntry(f"v{{b}}", ShapeSpec(circle=4.0), b, True, "#e8c040", {{}}, tuple(position[b]))
        for b in range(count)
    ]
    eye = SensorSpec(
        name="eye", kind="quality", range=(0.0, 2000.0), mode="average",
        filter=QualityFilter(colour="#e8c040"),
    )
    near = SensorSpec(name="near", kind="proximity", range=(0.0, 2000.0), mode="average")
    sensors = [(b, s) for b in range(count) for s in (eye, near)]
    return SensorBank(sensors, ShapeTable(entries), (1000.0, 1000.0)), position

small, where = bank(3)
small.read(where, np.zeros(3))  # compiles (or loads) the kernel
big, where = bank({VEHICLES})
angle = np.zeros({VEHICLES})
def status(key):
    with open("/proc/self/status") as f:
        line = next(line for line in f if line.startswith(key))
    return int(line.split()[1]) * 1024

with open("/proc/self/clear_refs", "w") as f:
    f.write("5")  # the peak resident size starts again from the present one
before = status("VmRSS:")
big.read(where, angle)
peak = status("VmHWM:")
seen = int(np.count_nonzero(big.values))
print(peak - before, seen)
"""


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/proc/self/clear_refs"), reason="needs Linux /proc")
def test_a_crowd_where_every_sensor_sees_everything_needs_no_memory_per_pair():
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT], cwd=ROOT, capture_output=True, text=True, check=False
    )
    assert out.returncode == 0, out.stderr
    grown, seen = (int(v) for v in out.stdout.split())
    assert seen == VEHICLES * SENSORS  # every sensor saw the others
    pairs = VEHICLES * SENSORS * (VEHICLES - 1)
    assert pairs * PAIR_BYTES > 2 * LIMIT_BYTES  # a per-pair list would break the limit
    assert grown < LIMIT_BYTES
