"""Objects added to and removed from a running world (its arrays spliced in place) give the
same world as one built afresh from the level those edits made."""

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.conftest import LEVELS
from vehicles.commands import AddObject, Move, RemoveObject, Session
from vehicles.level.io import load_level
from vehicles.world import World

SANDBOX = load_level(LEVELS / "sandbox.toml")
CELL = 100.0  # world units: one object per cell of a grid, so no two start touching
COLUMNS, ROWS = 10, 6  # cells, inside the 1200 x 800 sandbox's walls
STEPS = 60  # motion steps both worlds run after the edits
KINDS = ("obstacle", "prop", "seeker", "coward")

cell = st.tuples(st.integers(0, COLUMNS - 1), st.integers(0, ROWS - 1))
edit = st.one_of(
    st.tuples(st.just("add"), st.sampled_from(KINDS), cell, st.floats(-180, 180)),
    st.tuples(st.just("remove"), st.integers(0, 30)),
    st.tuples(st.just("move"), st.integers(0, 30), cell, st.floats(-180, 180)),
)


def centre(spot):
    column, row = spot
    return [150.0 + column * CELL, 150.0 + row * CELL]


def command(world, edit, taken, number):
    """The command an edit makes in ``world`` (None when it does not apply), keeping
    ``taken`` (the cells in use, by object name) up to date."""
    placed = [o.name for o in world.objects if o.role != "wall" and o.name in taken]
    if edit[0] == "add":
        _, kind, spot, heading = edit
        if spot in taken.values():
            return None
        name = f"{kind}{number}"
        taken[name] = spot
        where = {"name": name, "position": centre(spot), "heading": heading}
        if kind == "obstacle":
            return AddObject("obstacle", {**where, "shape": {"box": [30.0, 30.0]}})
        if kind == "prop":
            return AddObject("prop", {**where, "shape": {"circle": 12.0}, "mass": 1.0})
        return AddObject("vehicle", {**where, "blueprint": kind})
    if not placed:
        return None
    name = placed[edit[1] % len(placed)]
    if edit[0] == "remove":
        del taken[name]
        return RemoveObject(name)
    _, _, spot, heading = edit
    if spot in taken.values() or world.by_name[name].role == "obstacle":
        return None
    taken[name] = spot
    return Move(name, tuple(centre(spot)), heading)


def state_by_name(world):
    """Every moving object's pose, velocity, colour and part values, by name: the state,
    whatever order the world keeps its arrays in."""
    state = {}
    for obj in world.moving:
        i = obj.body_index
        state[obj.name] = (
            world.pose(obj.name),
            tuple(world.bodies.velocity[i]),
            float(world.bodies.angular_velocity[i]),
            obj.colour,
            world.sensor_values(obj.name) if obj.has_network else {},
            world.effector_values(obj.name) if obj.has_network else {},
        )
    return state


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(edit, min_size=1, max_size=12))
def test_edits_at_the_start_give_the_world_a_fresh_build_of_their_level_gives(edits):
    session = Session(SANDBOX)
    taken: dict = {}
    for number, change in enumerate(edits):
        made = command(session.world, change, taken, number)
        if made is not None:
            session.do(made)
    edited = session.world
    fresh = World(edited.level)
    assert sorted(o.name for o in edited.objects) == sorted(o.name for o in fresh.objects)
    assert state_by_name(edited) == state_by_name(fresh)
    edited.step(STEPS)
    fresh.step(STEPS)
    assert state_by_name(edited) == state_by_name(fresh)
    assert all(math.isfinite(p[0][0][0]) for p in state_by_name(edited).values())
