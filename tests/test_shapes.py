"""The shape table follows the moving bodies (what every sensor reads shapes from)."""

import numpy as np
import pytest

from tests.conftest import make_world, vehicle

SPINNER = {
    "shape": {"box": [30, 16]},
    "mass": 2.0,
    "effectors": [
        {"name": "left_motor", "position": [-8, 7], "direction": 0},
        {"name": "right_motor", "position": [-8, -7], "direction": 0},
    ],
    "network": {
        "nodes": [
            {"id": "l", "type": "transfer", "points": [[0, 20]]},
            {"id": "r", "type": "transfer", "points": [[0, 60]]},
        ],
        "connections": [{"from": "l", "to": "left_motor"}, {"from": "r", "to": "right_motor"}],
    },
}


def test_a_moving_polygons_vertices_are_its_pymunk_shapes_vertices_in_the_world():
    w = make_world(
        blueprints={"box": SPINNER, "ball": {"shape": {"circle": 10}}},
        vehicles=[vehicle("a", "box", (300, 300), 20.0), vehicle("b", "ball", (700, 700))],
    )
    table = w.shapes
    for _ in range(40):
        w.step()
        for name in ("a", "b"):
            obj, row = w.by_name[name], table.names.index(name)
            body = obj.pm_body
            assert table.centre[row] == pytest.approx(tuple(body.position), abs=1e-9)
            assert table.angle[row] == pytest.approx(body.angle, abs=1e-12)
        body, row = w.by_name["a"].pm_body, table.names.index("a")
        expected = sorted(
            tuple(body.local_to_world(v)) for v in w.by_name["a"].pm_shape.get_vertices()
        )
        got = sorted({(float(x), float(y)) for x, y in np.round(table.vertices[row], 9)})
        assert np.allclose(got, np.round(expected, 9), atol=1e-7)
    assert abs(w.by_name["a"].pm_body.angle - np.radians(20.0)) > 0.1  # it turned
