"""The command stream: every change is a command on the live world, stored as data, undone
exactly, kept by Reset, and journaled so that a run re-runs from its level and commands."""

import numpy as np
import pytest

from tests.conftest import DATA, LEVELS
from vehicles.commands import (
    AddObject,
    AssignNetwork,
    Command,
    CommandError,
    EditNetwork,
    Fork,
    Move,
    RemoveObject,
    Retime,
    Session,
    SetBehaviour,
    SetColour,
    SetControl,
    SetEffector,
    SetKeyframes,
    SetNetwork,
    SetPresent,
    SetSensor,
    command_from_data,
    command_to_data,
)
from vehicles.commands.files import load_commands, parse_commands, save_commands
from vehicles.commands.script import Script
from vehicles.errors import InputError
from vehicles.level import load_level, save_level
from vehicles.level.schema import KeyframeSpec
from vehicles.network.edits import AddNode, Connect, RemoveNode, SetParams
from vehicles.run.cli import main
from vehicles.world import World

PATH_FINDING = LEVELS / "paper-path-finding.toml"
CORNER = (40.0, 760.0)  # a free spot of the path-finding level, far from the vehicles' paths


def session() -> Session:
    return Session(load_level(PATH_FINDING))


def every_command(world: World) -> list:
    """One command of every type, valid for the path-finding level."""
    net = world.network_of("seeker2")
    return [
        AddObject(
            "obstacle", {"name": "rock", "position": list(CORNER), "shape": {"box": [20, 20]}}
        ),
        AddObject("vehicle", {"name": "extra", "position": [60.0, 60.0], "blueprint": "seeker"}),
        AddObject("prop", {"name": "crate", "position": [960.0, 40.0], "shape": {"circle": 8}}),
        Move("seeker1", (120.0, 90.0), 30.0),
        SetColour("seeker2", "#ff8800"),
        SetBehaviour("seeker3", False),
        SetSensor("seeker", "left_range", "range", [0, 80]),
        SetEffector("seeker", "right_motor", "gain", 40),
        Retime(ticks_per_step=2, max_pulses=4),
        EditNetwork("seeker1", SetParams("love", {"forward_scale": 0.5})),
        EditNetwork("seeker2", AddNode("random", id="jitter"), "blueprint"),
        SetNetwork("extra", net.with_params("love", forward_scale=0.8)),
        Fork("seeker2", "calm"),
        AssignNetwork("calm", net, ("seeker3",)),
        SetKeyframes("crate", (KeyframeSpec(time=0, position=(960.0, 40.0)),)),
        SetControl("keyframes", "crate"),
        SetPresent(1.5),
        RemoveObject("crate"),
    ]


def test_every_command_type_round_trips_through_plain_data_and_a_file(tmp_path):
    commands = every_command(session().world)
    assert {c.name for c in commands} == set(Command.registry)  # none is left out
    for command in commands:
        data = command_to_data(command)
        assert isinstance(data["command"], str)
        assert command_from_data(data) == command
    timed = [(10 * k, c) for k, c in enumerate(commands)]
    for suffix in (".toml", ".json"):
        save_commands(timed, tmp_path / f"script{suffix}")
        assert load_commands(tmp_path / f"script{suffix}") == timed


def test_every_command_applies_live_and_undo_brings_the_level_back_exactly():
    s = session()
    w = s.world
    w.step(20)
    before = w.level
    for command in every_command(w):
        s.do(command)
        w.step(3)
    assert w.level != before
    edited = w.level
    while s.undo():
        pass
    assert w.level == before
    assert w.level.model_dump() == before.model_dump()
    while s.redo():
        pass
    assert w.level == edited


def test_a_command_whose_target_is_gone_is_refused_and_changes_nothing():
    s = session()
    w = s.world
    w.step(10)
    for bad, reason in (
        (Move("nobody", (10.0, 10.0)), "no object named 'nobody'"),
        (SetSensor("seeker", "nose", "range", [0, 9]), "no sensor named 'nose'"),
        (SetSensor("seeker", "left_range", "range", [90, 10]), "below minimum"),
        (Move("seeker1", (5000.0, 10.0)), "outside the world"),
        (RemoveObject("goal"), "part of the level's goal"),
        (SetColour("seeker1", "blue"), "use #rrggbb"),
        (EditNetwork("seeker1", Connect("love.out0", "left_blue")), "sensors have no inputs"),
        (
            AddObject(
                "obstacle", {"name": "block9", "shape": {"box": [40, 40]}, "position": [650, 200]}
            ),
            "would overlap block2",
        ),
        (Retime(time_step=1.0), "tunnelling"),
    ):
        hashed, level = w.state_hash(), w.level
        with pytest.raises(CommandError, match=reason):
            s.do(bad)
        assert (w.state_hash(), w.level) == (hashed, level), reason
    assert s.done == [] and w.journal == []


def test_undo_of_an_edit_whose_vehicle_was_deleted_outside_the_history_is_refused_cleanly():
    s = session()
    s.do(EditNetwork("seeker1", SetParams("love", {"forward_scale": 0.4})))
    s.world.remove_object("seeker1")  # as a script or a replay might, not through the history
    hashed = s.world.state_hash()
    with pytest.raises(CommandError, match=r"cannot undo .*no object named .seeker1."):
        s.undo()
    assert s.world.state_hash() == hashed and len(s.done) == 1


def test_adding_and_removing_objects_mid_run_keeps_time_velocities_signals_and_chance():
    plain, s = World(load_level(PATH_FINDING)), session()
    edited = s.world
    for w in (plain, edited):
        w.step(120)
    velocity = edited.readout().velocity.copy()
    s.do(
        AddObject("obstacle", {"name": "rock", "position": list(CORNER), "shape": {"box": [8, 8]}})
    )
    s.do(AddObject("vehicle", {"name": "extra", "position": [960.0, 40.0], "blueprint": "seeker"}))
    assert edited.time == pytest.approx(plain.time) and edited.step_count == 120
    assert np.array_equal(edited.readout().velocity[:3], velocity)
    s.do(RemoveObject("extra"))
    s.do(RemoveObject("rock"))
    # The far corner was out of everyone's way: the run goes on exactly as if untouched.
    assert edited.state_hash() == plain.state_hash()
    for w in (plain, edited):
        w.step(200)
    assert edited.state_hash() == plain.state_hash()


def test_reset_keeps_the_players_work_restore_returns_the_level_and_both_undo():
    s = session()
    shipped = s.world.level
    s.do(SetSensor("seeker", "left_range", "range", [0, 80]))
    s.do(
        AddObject("obstacle", {"name": "rock", "position": list(CORNER), "shape": {"box": [8, 8]}})
    )
    s.do(RemoveObject("block8"))
    s.world.step(150)
    running, hashed = s.world, s.world.state_hash()
    s.reset()
    assert s.world.time == 0.0 and s.world.level == running.level
    assert s.world.pose("seeker1")[0] == shipped.vehicles[0].position
    assert "rock" in s.world.by_name and "block8" not in s.world.by_name
    s.undo()
    assert s.world is running and s.world.state_hash() == hashed  # the run is back as it was
    s.redo()
    s.restore()
    assert s.world.level == shipped and not s.edited
    s.undo()
    assert s.world.level == running.level


def test_network_sharing_is_named_and_survives_save_reload_and_undo(tmp_path):
    s = session()
    s.do(EditNetwork("seeker1", RemoveNode("avoid")))  # seeker1 alone: a fork named after it
    s.do(Fork("seeker2", "calm"))
    s.do(AssignNetwork("calm", s.world.network_of("seeker2"), ("seeker3",)))
    w = s.world
    assert [w.network_key_of(n) for n in ("seeker1", "seeker2", "seeker3")] == [
        "seeker1",
        "calm",
        "calm",
    ]
    path = tmp_path / "shared.toml"
    save_level(w.level, path)
    again = World(load_level(path))
    assert again.sharing("calm") == ["seeker2", "seeker3"] and again.sharing("seeker") == []
    assert again.network_of("seeker1") == w.network_of("seeker1")
    s.undo()
    assert w.sharing("calm") == ["seeker2"] and w.network_key_of("seeker3") == "seeker"


def test_off_behavioural_control_a_vehicle_is_a_free_body_whose_sensors_still_read():
    s = session()
    s.world.step(30)
    s.do(SetBehaviour("seeker1", False))
    s.world.step(30)
    w = s.world
    assert all(v == 0.0 for v in w.effector_values("seeker1").values())
    assert np.hypot(*w.readout().velocity[w.by_name["seeker1"].body_index]) == pytest.approx(0.0)
    assert any(v > 0 for v in w.sensor_values("seeker1").values())
    assert any(v != 0 for v in w.effector_values("seeker2").values())
    s.undo()
    s.world.step(5)
    assert any(v != 0 for v in w.effector_values("seeker1").values())


def test_a_run_is_its_level_seed_and_journal_replayed_it_repeats_bit_for_bit():
    s = session()
    w = s.world
    for k, command in enumerate(every_command(w)):
        w.step(7 + k)
        s.do(command)
        if k % 4 == 3:
            s.undo()
    w.step(50)
    again = Session(w.origin, seed=w.seed)
    script = Script(
        parse_commands(
            {
                "format": "vehicles-commands",
                "version": 1,
                "commands": [{"step": step, **data} for step, data in w.journal],
            },
            "<journal>",
        )
    )
    while again.world.step_count < w.step_count:
        script.apply_due(again)
        again.world.step()
    assert again.world.state_hash() == w.state_hash()
    assert again.world.level == w.level


@pytest.mark.parametrize(
    ("fixture", "message"),
    [
        ("commands_bad_unknown.toml", "commands[0].command: unknown command 'teleport'"),
        ("commands_bad_value.toml", "commands[1].position"),
        ("commands_bad_order.toml", "commands[1].step: steps must not decrease"),
    ],
)
def test_a_bad_command_file_names_the_entry_and_exits_2(fixture, message, capsys):
    with pytest.raises(InputError) as caught:
        load_commands(DATA / fixture)
    assert message in caught.value.render()
    assert main(["run", str(PATH_FINDING), "--commands", str(DATA / fixture)]) == 2
    assert message in capsys.readouterr().err


def test_a_command_refused_during_a_headless_run_exits_2_naming_its_step(tmp_path, capsys):
    save_commands([(30, RemoveObject("seeker9"))], tmp_path / "gone.toml")
    assert main(["run", str(PATH_FINDING), "--commands", str(tmp_path / "gone.toml")]) == 2
    err = capsys.readouterr().err
    assert "commands[0]: at step 30: refused: there is no object named 'seeker9'" in err


def test_the_readmes_command_file_example_is_valid_and_takes_the_long_way(tmp_path):
    readme = (LEVELS.parent / "README.md").read_text()
    example = readme.split("```toml\n")[1].split("```")[0]
    assert example.startswith('format = "vehicles-commands"')
    path = tmp_path / "edits.toml"
    path.write_text(example)
    (step, command), *_ = load_commands(path)
    s = session()
    s.world.step(step)
    s.do(command)
    assert s.world.network_of("seeker3").node("avoid").params["range"] == [0, 50]
