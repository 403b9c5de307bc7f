"""Sensors (paper 2.1): what each kind reads, measured to the nearest point of shapes."""

import math

import numpy as np
import pytest

from tests.conftest import make_world, vehicle


def sensor(name="s", kind="distance", **extra):
    return {"name": name, "kind": kind, "angle": 45, **extra}


def eye_world(sensors, obstacles=(), regions=(), heading=0.0, position=(500, 500), **world):
    return make_world(
        world=world,
        obstacles=list(obstacles),
        regions=list(regions),
        blueprints={"probe": {"shape": {"circle": 10}, "sensors": sensors}},
        vehicles=[vehicle("v", "probe", position, heading)],
    )


def box(name, position, size=(100, 100), **extra):
    return {"name": name, "shape": {"box": list(size)}, "position": list(position), **extra}


def direction(world, name):
    obj = world.by_name["v"]
    k = [s.name for s in obj.sensors].index(name)
    return world.sensors.directions[obj.sensor_start + k]


def test_distance_is_to_the_nearest_point_not_the_centre_and_skips_own_body():
    w = eye_world([sensor(range=[0, 500])], [box("wall", (800, 500))])
    # The box's near face is at x = 350; its centre at 400. The sensor sits at the centre of
    # the vehicle's own circle, which it must not sense.
    assert w.sensor_values("v")["s"] == pytest.approx(250.0)
    assert direction(w, "s") == pytest.approx([1.0, 0.0])


def test_distance_to_a_rotated_polygon_and_a_circle():
    triangle = {
        "name": "tri",
        "shape": {"polygon": [[0, 50], [-50, -50], [50, -50]]},
        "position": [500, 700],
    }  # its bottom edge is at y = 650
    circle = {"name": "ball", "shape": {"circle": 40}, "position": [800, 500]}
    w = eye_world(
        [
            sensor("up", orientation=90, angle=10, range=[0, 500]),
            sensor("ahead", angle=10, range=[0, 500]),
        ],
        [triangle, circle],
    )
    values = w.sensor_values("v")
    assert values["up"] == pytest.approx(150.0)
    assert values["ahead"] == pytest.approx(300.0 - 40.0)


def test_readings_when_nothing_is_in_range():
    w = eye_world(
        [
            sensor("d", "distance", range=[0, 50]),
            sensor("p", "proximity", range=[0, 50]),
            sensor("q", "quality", range=[0, 50], filter={"colour": "#ff0000"}),
        ],
        [box("far", (900, 500))],
    )
    assert w.sensor_values("v") == {"d": 50.0, "p": 0.0, "q": 0.0}
    for name in ("d", "p", "q"):
        assert direction(w, name).tolist() == [0.0, 0.0]


def test_angular_range_and_minimum_range_limit_what_is_sensed():
    behind = [box("behind", (430, 500), size=(20, 20))]  # 60 behind the vehicle
    narrow = eye_world([sensor(angle=90, range=[0, 300])], behind)
    wide = eye_world([sensor(angle=180, range=[0, 300])], behind)
    assert narrow.sensor_values("v")["s"] == 300.0
    assert wide.sensor_values("v")["s"] == pytest.approx(60.0)
    # wholly nearer than the minimum range (its far corners are 51 away): not seen
    too_close = eye_world([sensor(range=[100, 500])], [box("near", (540, 500), size=(20, 20))])
    assert too_close.sensor_values("v")["s"] == 500.0
    # from 50 to 150 ahead: its part inside the sector starts at the minimum range
    crossing = eye_world([sensor(range=[100, 500])], [box("near", (600, 500))])
    assert crossing.sensor_values("v")["s"] == pytest.approx(100.0)


def test_proximity_is_the_inverse_of_distance_times_the_interpolated_scale():
    obstacle = [box("b", (800, 500))]  # 250 away
    default = eye_world([sensor(kind="proximity", range=[0, 500])], obstacle)
    assert default.sensor_values("v")["s"] == pytest.approx(1 / 250)
    custom = eye_world([sensor(kind="proximity", range=[0, 500], scale=[2.0, 1.0])], obstacle)
    assert custom.sensor_values("v")["s"] == pytest.approx(1.5 / 250)


def test_nearest_and_average_modes():
    obstacles = [box("near", (650, 500)), box("far", (500, 850))]  # 100 and 300 away
    near = eye_world([sensor(kind="proximity", range=[0, 400], angle=100)], obstacles)
    avg = eye_world(
        [sensor(kind="proximity", range=[0, 400], angle=100, mode="average")], obstacles
    )
    assert near.sensor_values("v")["s"] == pytest.approx(1 / 100)
    assert avg.sensor_values("v")["s"] == pytest.approx((1 / 100 + 1 / 300) / 2)
    # average direction leans toward the stronger (nearer) stimulus: between +x and +y
    d = direction(avg, "s")
    assert d[0] > d[1] > 0
    assert np.hypot(*d) == pytest.approx(1.0)


def test_direction_is_in_the_body_frame():
    # Facing +y (heading 90); an obstacle along world +x is on the vehicle's right: body -y.
    w = eye_world([sensor(range=[0, 500], angle=100)], [box("b", (800, 500))], heading=90)
    assert direction(w, "s") == pytest.approx([0.0, -1.0], abs=1e-9)


def test_quality_sensors_filter_by_colour_and_tag():
    obstacles = [
        box("red", (700, 500), colour="#ff0000"),
        box("blue", (500, 800), colour="#0000ff", tags={"food": 2.0}),
    ]
    w = eye_world(
        [
            sensor("blue_eye", "quality", range=[0, 1000], angle=180, filter={"colour": "#0000ff"}),
            sensor(
                "food",
                "quality",
                range=[0, 1000],
                angle=180,
                filter={"tag": "food", "value": 2.0, "tolerance": 1.0},
            ),
            sensor(
                "hungry",
                "quality",
                range=[0, 1000],
                angle=180,
                filter={"tag": "food", "value": 3.5, "tolerance": 1.0},
            ),
        ],
        obstacles,
    )
    values = w.sensor_values("v")
    assert values["blue_eye"] == pytest.approx(1 - 250 / 1000)  # the red box is nearer
    assert direction(w, "blue_eye") == pytest.approx([0.0, 1.0])
    assert values["food"] == pytest.approx(0.75)
    assert values["hungry"] == 0.0  # value 2 is 1.5 from 3.5: outside the tolerance


def test_colour_tolerance_weakens_a_near_miss():
    w = eye_world(
        [sensor("q", "quality", range=[0, 1000], filter={"colour": "#0000ff", "tolerance": 0.5})],
        [box("b", (800, 500), colour="#4040ff")],
    )
    difference = math.dist((0x40 / 255, 0x40 / 255, 1.0), (0, 0, 1)) / math.sqrt(3)
    assert w.sensor_values("v")["q"] == pytest.approx(0.75 * (1 - difference / 0.5))


def test_regions_are_seen_by_quality_not_by_proximity():
    region = {"name": "goal", "shape": {"circle": 50}, "position": [800, 500], "colour": "#ffffff"}
    w = eye_world(
        [
            sensor("p", "proximity", range=[0, 400]),  # the border walls are 500 away
            sensor("q", "quality", range=[0, 400], filter={"colour": "#ffffff"}),
        ],
        regions=[region],
    )
    values = w.sensor_values("v")
    assert values["p"] == 0.0
    assert values["q"] == pytest.approx(1 - 250 / 400)


def test_walls_are_sensed_at_the_world_border():
    w = eye_world([sensor(orientation=180, angle=5, range=[0, 500])], position=(100, 500))
    # the sensor looks left at the border x = 0
    assert w.sensor_values("v")["s"] == pytest.approx(100.0)


def test_falloff_weakens_stimuli_off_the_axis():
    obstacle = [box("b", (500, 800), size=(10, 10))]  # straight to the left: 90 deg off axis
    flat = eye_world([sensor(kind="proximity", range=[0, 400], angle=180)], obstacle, max_speed=100)
    fall = eye_world(
        [sensor(kind="proximity", range=[0, 400], angle=180, falloff=1.0)], obstacle, max_speed=100
    )
    assert flat.sensor_values("v")["s"] == pytest.approx(1 / 295)
    assert fall.sensor_values("v")["s"] == pytest.approx(1 / 295 * 0.5)


def test_other_vehicles_are_sensed_but_never_the_sensor_s_own_body():
    w = make_world(
        blueprints={
            "probe": {"shape": {"circle": 10}, "sensors": [sensor(kind="distance", range=[0, 300])]}
        },
        vehicles=[vehicle("v", "probe", (400, 500)), vehicle("u", "probe", (600, 500), 180)],
    )
    # each faces the other; each reads the gap to the other's edge, never 0 for itself
    assert w.sensor_values("v")["s"] == pytest.approx(190.0)
    assert w.sensor_values("u")["s"] == pytest.approx(190.0)
