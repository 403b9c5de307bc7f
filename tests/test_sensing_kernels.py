"""The compiled sensor read agrees with the brute-force reference (every sensor against every
shape, plain numpy: benchmarks/sensing_reference.py) on randomised worlds: every sensor kind and
mode, cones and full circles, minimum ranges, falloff, colour and tag filters, circles,
polygons and walls, fixed and moving shapes, bodies on cell borders, ranges much larger than a
cell, empty worlds and a lone vehicle."""

import math

import numba
import numpy as np
import pytest

from benchmarks.sensing_reference import reference_read
from vehicles.cores import ONE, SHARED, CoreShare
from vehicles.level.schema import QualityFilter, SensorSpec, ShapeSpec
from vehicles.sensing.bank import SensorBank
from vehicles.sensing.shapes import ShapeEntry, ShapeTable

AGREEMENT = 1e-9
WALLS = ("wall_left", "wall_right", "wall_bottom", "wall_top")
PALETTE = ("#e8c040", "#2040ff", "#20ff40", "#ffffff", "#d0b040", "#808080")


def walls(colour="#404040"):
    return [
        ShapeEntry(name, None, -1, True, colour, {"wall": 1.0}, wall=k)
        for k, name in enumerate(WALLS)
    ]


def random_shape(rng, size):
    """A circle, a box or a convex polygon about ``size`` across."""
    pick = rng.integers(3)
    if pick == 0:
        return ShapeSpec(circle=float(rng.uniform(0.2, 0.5) * size))
    if pick == 1:
        return ShapeSpec(box=(float(rng.uniform(0.2, 1) * size), float(rng.uniform(0.2, 1) * size)))
    count = int(rng.integers(3, 9))
    turns = np.sort(rng.uniform(0, 2 * math.pi, count))
    turns = turns[np.diff(np.append(turns, turns[0] + 2 * math.pi)) > 0.05]
    if len(turns) < 3:
        turns = np.array([0.0, 2.0, 4.0])
    radius = rng.uniform(0.2, 0.5) * size
    return ShapeSpec(
        polygon=tuple((float(radius * math.cos(t)), float(radius * math.sin(t))) for t in turns)
    )


def random_sensor(rng, name, reach):
    """A sensor of any kind, mode, range, cone, scale and falloff, reaching about ``reach``."""
    kind = ("distance", "proximity", "quality")[rng.integers(3)]
    low = float(rng.choice([0.0, rng.uniform(0, 0.5) * reach]))
    high = float(low + rng.uniform(0.05, 1) * reach)
    angle = float(rng.choice([180.0, rng.uniform(1, 179), 90.0, 10.0]))
    extra = {}
    if kind != "distance" and rng.random() < 0.6:
        extra["falloff"] = float(rng.uniform(0, 1))
    if rng.random() < 0.5:
        near = float(rng.uniform(0, 3))
        far = float(rng.uniform(0, near)) if kind == "proximity" else float(rng.uniform(-2, 3))
        extra["scale"] = (near, far)
    if kind == "quality":
        if rng.random() < 0.6:
            extra["filter"] = QualityFilter(
                colour=str(rng.choice(PALETTE)), tolerance=float(rng.uniform(0.05, 0.6))
            )
        else:
            extra["filter"] = QualityFilter(
                tag="heat", value=float(rng.uniform(0, 2)), tolerance=float(rng.uniform(0.2, 2))
            )
    return SensorSpec(
        name=name,
        kind=kind,
        position=(float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5))),
        orientation=float(rng.uniform(-180, 180)),
        range=(low, high),
        angle=angle,
        mode=("nearest", "average")[rng.integers(2)],
        **extra,
    )


def random_world(seed, bodies=30, fixed=25, size=(1000.0, 800.0), reach=300.0, sensors=3):
    """A bank over a random world and the bodies' poses: ``(bank, position, angle)``."""
    rng = np.random.default_rng(seed)
    width, height = size
    entries = walls(str(rng.choice(PALETTE)))

    def qualities():
        colour = str(rng.choice(PALETTE))
        tags = {"heat": float(rng.uniform(0, 2))} if rng.random() < 0.5 else {}
        return colour, tags

    for i in range(fixed):
        colour, tags = qualities()
        centre = (float(rng.uniform(0, width)), float(rng.uniform(0, height)))
        solid = bool(rng.random() < 0.7)  # obstacles; the others are regions
        heading = float(rng.uniform(-math.pi, math.pi))
        shape = random_shape(rng, rng.uniform(10, 120))
        entries.append(ShapeEntry(f"f{i}", shape, -1, solid, colour, tags, centre, heading))
    position = np.column_stack(
        (rng.uniform(-20, width + 20, bodies), rng.uniform(-20, height + 20, bodies))
    )
    angle = rng.uniform(-math.pi, math.pi, bodies)
    for b in range(bodies):
        colour, tags = qualities()
        shape = random_shape(rng, rng.uniform(8, 40))
        pose = (float(position[b, 0]), float(position[b, 1]))
        entries.append(ShapeEntry(f"m{b}", shape, b, True, colour, tags, pose, float(angle[b])))
    shapes = ShapeTable(entries)
    specs = [(b, random_sensor(rng, f"s{k}", reach)) for b in range(bodies) for k in range(sensors)]
    return SensorBank(specs, shapes, size), position, angle


def assert_agrees(bank, position, angle):
    bank.shapes.update(position, angle)
    bank.read(position, angle)
    values, directions = reference_read(bank, position, angle)
    assert np.abs(bank.values - values).max(initial=0.0) <= AGREEMENT
    assert np.abs(bank.directions - directions).max(initial=0.0) <= AGREEMENT
    return values


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(8))
def test_the_read_agrees_with_the_reference_on_random_worlds(seed):
    bank, position, angle = random_world(seed)
    values = assert_agrees(bank, position, angle)
    assert np.any(values != bank.empty_value)  # something was seen
    # the bodies move (and turn) and the read follows
    rng = np.random.default_rng(100 + seed)
    assert_agrees(bank, position + rng.normal(0, 30, position.shape), angle + 0.7)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(3))
def test_it_agrees_in_a_crowd_where_ranges_span_many_cells(seed):
    # many small bodies, sensors from 5 to 600 units: cells are sized from the shortest
    bank, position, angle = random_world(
        seed, bodies=120, fixed=40, size=(1500.0, 1500.0), reach=600.0, sensors=2
    )
    ranges = bank.range_max
    assert ranges.min() < 0.1 * ranges.max()
    assert_agrees(bank, position, angle)


def test_it_agrees_with_bodies_on_cell_borders():
    # every sensor reaches 50 and every body is a circle of radius 5, in a crowd denser than
    # one body per 55 x 55 cell: cells are 55 wide, from the lowest centre (0, 0), and bodies
    # sit on their borders, just either side of them and at their corners
    cell = 55.0
    rng = np.random.default_rng(5)
    grid = np.arange(12) * cell
    nudge = np.array([-1e-9, 0.0, 1e-9, 1e-6, -1e-6])
    xs = np.concatenate([grid + d for d in nudge])
    points = np.array([(x, y) for x in xs for y in rng.choice(xs, 3)])
    points[0] = (0.0, 0.0)
    count = len(points)
    angle = rng.uniform(-math.pi, math.pi, count)
    entries = walls() + [
        ShapeEntry(f"m{b}", ShapeSpec(circle=5.0), b, True, "#ffffff", {}, tuple(points[b]))
        for b in range(count)
    ]
    specs = [
        (b, SensorSpec(name="s", kind=kind, range=(0.0, 50.0), angle=angle_deg, mode=mode))
        for b in range(count)
        for kind, angle_deg, mode in (
            ("distance", 180.0, "nearest"),
            ("proximity", 60.0, "average"),
        )
    ]
    bank = SensorBank(specs, ShapeTable(entries), (700.0, 700.0))
    assert_agrees(bank, points, angle)


def test_average_readings_do_not_depend_on_the_grid():
    # a second, very short sensor makes the cells much smaller; the first sensor's average
    # (a sum over many objects) stays the same to the last bit
    bank, position, angle = random_world(11, bodies=60, sensors=1)
    rows = _distance_sensors(bank)
    wide = SensorSpec(name="wide", kind="proximity", range=(0.0, 900.0), mode="average")
    tiny = SensorSpec(name="tiny", kind="proximity", range=(0.0, 0.5))
    alone = SensorBank([*rows, (0, wide)], bank.shapes, bank.world_size)
    alone.read(position, angle)
    crowded = SensorBank([*rows, (0, wide), (1, tiny)], bank.shapes, bank.world_size)
    crowded.read(position, angle)
    assert alone.values[-1] > 0
    assert crowded.values[-2] == alone.values[-1]
    np.testing.assert_array_equal(crowded.directions[-2], alone.directions[-1])


def _distance_sensors(bank):
    """A distance sensor of range 100 in place of each of the bank's sensors."""
    return [
        (int(bank.body[i]), SensorSpec(name=f"k{i}", kind="distance", range=(0.0, 100.0)))
        for i in range(bank.count)
    ]


def test_a_lone_vehicle_sees_only_the_walls():
    entries = [*walls(), ShapeEntry("v", ShapeSpec(circle=10.0), 0, True, "#ffffff", {})]
    specs = [
        (0, SensorSpec(name="d", kind="distance", range=(0.0, 400.0), angle=180.0)),
        (0, SensorSpec(name="p", kind="proximity", range=(0.0, 400.0), mode="average")),
        (0, SensorSpec(name="q", kind="quality", filter=QualityFilter(colour="#ffffff"))),
    ]
    bank = SensorBank(specs, ShapeTable(entries), (1000.0, 1000.0))
    position, angle = np.array([[100.0, 500.0]]), np.array([0.0])
    values = assert_agrees(bank, position, angle)
    assert values[0] == pytest.approx(100.0)  # the left wall, 100 away
    assert values[2] == 0.0  # its own white body is never seen


def test_empty_worlds_read_nothing():
    # no sensors at all
    bank = SensorBank([], ShapeTable(walls()), (100.0, 100.0))
    bank.read(np.zeros((0, 2)), np.zeros(0))
    assert bank.values.shape == (0,)
    # sensors that reach nothing: no walls in range, no other shapes
    entries = [*walls(), ShapeEntry("v", ShapeSpec(circle=1.0), 0, True, "#ffffff", {})]
    specs = [(0, SensorSpec(name="d", kind="distance", range=(2.0, 10.0)))]
    bank = SensorBank(specs, ShapeTable(entries), (1000.0, 1000.0))
    values = assert_agrees(bank, np.array([[500.0, 500.0]]), np.array([0.0]))
    assert values[0] == 10.0  # nothing seen: the maximum
    # a world with no shapes at all (not even walls)
    bank = SensorBank(specs, ShapeTable([]), (1000.0, 1000.0))
    bank.read(np.array([[500.0, 500.0]]), np.array([0.0]))
    assert bank.values[0] == 10.0


def test_huge_worlds_with_tiny_ranges_agree():
    # coordinates of a million and ranges of a few units: the grid stays small (a few cells
    # per shape) and no neighbour is lost to rounding
    bank, position, angle = random_world(3, bodies=40, fixed=30, size=(1e6, 1e6), reach=5.0)
    assert_agrees(bank, position, angle)
    clustered = position * 1e-3 + 5e5  # every body within 1,000 units of the middle
    assert_agrees(bank, clustered, angle)


def test_the_kernel_compiles_once_whatever_arrays_the_read_is_given():
    from vehicles.sensing import kernels

    bank, position, angle = random_world(2, bodies=5, fixed=3)
    bank.read(position, angle)
    expected = bank.values.copy()
    frozen = position.copy()
    frozen.flags.writeable = False
    for pose in (frozen, np.asfortranarray(position), position.astype(np.float32)):
        bank.read(pose, angle[::-1].copy()[::-1])  # a strided view of the angles, too
        assert len(kernels._read.signatures) == len(kernels._read_chunk.signatures) == 1
    bank.read(frozen, angle)
    np.testing.assert_array_equal(bank.values, expected)


def _readings(bank, position, angle):
    bank.read(position, angle)
    return bank.values, bank.directions, bank.world_position, bank.world_axis


def test_readings_are_the_same_to_the_last_bit_on_any_number_of_threads_and_chunks():
    # a crowded world read by one chunk on this thread (the small-world path), by chunks
    # shared among every thread numba may use and by chunks run one after another on one thread
    bank, position, angle = random_world(
        21, bodies=300, fixed=40, size=(1200.0, 1200.0), reach=300.0, sensors=3
    )
    bank.shapes.update(position, angle)
    most = numba.config.NUMBA_NUM_THREADS
    threads = numba.get_num_threads()
    try:
        bank.cores = CoreShare(0, always=ONE)  # one chunk
        expected = _readings(bank, position, angle)
        assert np.any(expected[0] != bank.empty_value)
        bank.cores = CoreShare(0, always=SHARED)  # a chunk per thread
        for count in sorted({1, 2, most}):
            if count > most:
                continue
            numba.set_num_threads(count)
            for got, want in zip(_readings(bank, position, angle), expected, strict=True):
                assert np.array_equal(got, want)
    finally:
        numba.set_num_threads(threads)


@pytest.mark.parametrize("chunks", [2, 3, 7])
def test_the_kernel_gives_the_same_readings_however_the_sensors_are_chunked(chunks):
    # more chunks than threads, too: each chunk then runs after another on the same thread
    from vehicles.sensing import kernels

    bank, position, angle = random_world(22, bodies=150, fixed=30, sensors=3)
    bank.shapes.update(position, angle)
    bank.cores = CoreShare(0, always=ONE)
    expected = _readings(bank, position, angle)
    shapes = bank.shapes
    out = (np.empty(bank.count), np.empty((bank.count, 2)), np.empty((bank.count, 2)))
    axis = np.empty(bank.count)
    kernels.read_sensors(
        bank._floats, bank._ints, bank._order, bank._channel_start, position, angle,
        shapes.centre, shapes.radius, shapes.vertices, bank._shape_ints, bank._matches(),
        *map(float, bank.world_size), chunks, *out, axis,
    )  # fmt: skip
    for got, want in zip((*out, axis), expected, strict=True):
        assert np.array_equal(got, want)
