"""Commands change a running world, refuse bad values with a reason, and save back."""

import pytest

from tests.conftest import LEVELS
from vehicles.commands import CommandError, Move, Retime, SetColour, SetEffector, SetSensor
from vehicles.level import load_level, save_level
from vehicles.world import World


def world():
    return World(load_level(LEVELS / "paper-path-finding.toml"))


def test_move_places_a_vehicle_and_refuses_the_outside():
    w = world()
    Move("seeker1", (500.0, 100.0), 90.0).apply(w)
    assert w.pose("seeker1") == ((500.0, 100.0), pytest.approx(90.0))
    with pytest.raises(CommandError, match="outside the world"):
        Move("seeker1", (-5.0, 100.0)).apply(w)
    assert w.pose("seeker1")[0] == (500.0, 100.0)


def test_colour_changes_what_others_sense_and_bad_colours_are_refused():
    w = world()
    SetColour("seeker2", "#2040ff").apply(w)
    assert w.by_name["seeker2"].colour == "#2040ff"
    with pytest.raises(CommandError, match="use #rrggbb"):
        SetColour("seeker2", "blue").apply(w)
    assert w.by_name["seeker2"].colour == "#2040ff"


def test_sensor_and_effector_edits_reach_every_vehicle_of_the_blueprint():
    w = world()
    SetSensor("seeker", "left_range", "range", [0, 40]).apply(w)
    assert all(o.sensors[2].range == (0, 40) for o in w.moving)
    SetEffector("seeker", "left_motor", "gain", 0.0).apply(w)
    w.step()
    assert all(w.effector_values(o.name)["left_motor"] == 0.0 for o in w.moving)
    with pytest.raises(CommandError, match="maximum 10 is below minimum 40"):
        SetSensor("seeker", "left_range", "range", [40, 10]).apply(w)
    with pytest.raises(CommandError, match="expected a number"):
        SetEffector("seeker", "left_motor", "gain", "lots").apply(w)
    assert w.level.blueprints["seeker"].sensors[2].range == (0, 40)


def test_moving_a_motor_tells_the_steering_nodes_which_way_it_turns():
    w = world()
    # mirror the left motor to the right side: both now turn the body left
    SetEffector("seeker", "left_motor", "position", [-8, -7]).apply(w)
    love = w.evaluator.groups[0].compiled.nodes[0]
    assert love.prepared.turn_sign.tolist() == [1.0, 1.0]


def test_retime_keeps_the_clock_and_refuses_a_tunnelling_step():
    w = world()
    w.step(10)
    Retime(time_step=0.01, ticks_per_step=2).apply(w)
    assert w.time == pytest.approx(0.2)
    w.step(10)
    assert w.time == pytest.approx(0.3)
    with pytest.raises(CommandError, match="tunnelling"):
        Retime(time_step=1.0).apply(w)
    assert w.spec.time_step == 0.01


def test_an_edited_world_saves_its_start_state_as_a_level_that_loads_back_unchanged(tmp_path):
    w = world()
    start = w.pose("seeker1")[0]
    w.step(100)
    SetSensor("seeker", "left_blue", "angle", 120).apply(w)
    net = w.network_of("seeker3").with_params("love", forward_scale=0.5)
    w.set_network("seeker3", net)
    path = tmp_path / "saved.toml"
    level = w.level
    save_level(level, path)
    again = load_level(path)
    assert again == level
    assert again.vehicles[2].fork == "seeker3" and again.forks["seeker3"].network == net
    assert again.vehicles[0].fork is None and again.vehicles[0].network is None
    assert again.blueprints["seeker"].sensors[0].angle == 120
    assert again.vehicles[0].position == start != w.pose("seeker1")[0]  # where it starts
    assert World(again).sharing("seeker") == ["seeker1", "seeker2"]
