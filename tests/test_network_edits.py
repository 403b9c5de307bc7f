"""Network edits as commands: applied live, refused with a reason, undone exactly, saved."""

import math

import pytest

from tests.conftest import LEVELS
from vehicles.autosave import Autosaves
from vehicles.commands import CommandError, EditNetwork, Session
from vehicles.errors import InputError
from vehicles.level import load_level
from vehicles.network.edits import (
    AddNode,
    Connect,
    Disconnect,
    MoveIcon,
    RemoveNode,
    SetParams,
    SetWire,
    copy_nodes,
)
from vehicles.network.files import load_network, save_network
from vehicles.network.nodes import NODE_TYPES


def braitenberg():
    return Session(load_level(LEVELS / "braitenberg-2a.toml"))


def edit(session, edit, scope="vehicle"):
    session.do(EditNetwork("vehicle", edit, scope))


def test_a_love_node_wired_live_changes_the_path():
    plain, session = braitenberg().world, braitenberg()
    rewired = session.world
    for w in (plain, rewired):
        w.step(5)
    edit(session, RemoveNode("left_wire"))
    edit(session, RemoveNode("right_wire"))
    edit(session, AddNode("love", id="love"))
    for source, target in (
        ("left_eye", "love.in0"),
        ("right_eye", "love.in1"),
        ("love.out0", "left_motor"),
        ("love.out1", "right_motor"),
    ):
        edit(session, Connect(source, target))
    plain.step(200)
    rewired.step(200)
    light = rewired.level.regions[0].position
    assert (
        math.dist(rewired.pose("vehicle")[0], light)
        < 60
        < math.dist(plain.pose("vehicle")[0], light)
    )  # love drives it to the light; fear drove it off


def test_undo_restores_the_network_exactly_and_redo_reapplies():
    session = braitenberg()
    w = session.world
    original = w.network_of("vehicle")
    edit(session, AddNode("hate", id="h"))
    edit(session, SetWire(0, 2.5, -1.0))
    edit(session, SetParams("left_wire", {"points": [[0, 0], [1, 3]]}))
    edited = w.network_of("vehicle")
    while session.undo():
        pass
    assert w.network_of("vehicle") == original
    assert w.network_of("vehicle").model_dump() == original.model_dump()
    while session.redo():
        pass
    assert w.network_of("vehicle") == edited


def test_a_refused_connection_leaves_the_network_unchanged():
    session = braitenberg()
    w = session.world
    before = w.network_of("vehicle")
    with pytest.raises(CommandError, match="sensors have no inputs"):
        edit(session, Connect("left_wire", "left_eye"))
    with pytest.raises(CommandError, match="effectors have no outputs"):
        edit(session, Connect("left_motor", "left_wire"))
    with pytest.raises(CommandError, match="at most 180"):
        edit(session, AddNode("love", params={"angular_threshold": 500}))
    assert w.network_of("vehicle") is before
    assert session.done == [] and w.journal == []


def test_edits_reach_the_vehicle_alone_or_its_whole_blueprint():
    session = Session(load_level(LEVELS / "paper-path-finding.toml"))
    w = session.world
    session.do(EditNetwork("seeker1", SetParams("love", {"forward_scale": 0.2})))
    assert w.network_of("seeker1") != w.network_of("seeker2")
    assert w.network_key_of("seeker1") == "seeker1"  # a fork named after it
    assert w.sharing("seeker") == ["seeker2", "seeker3"]
    session.do(EditNetwork("seeker2", RemoveNode("avoid"), "blueprint"))
    assert w.sharing("seeker") == ["seeker2", "seeker3"]
    assert [n.id for n in w.network_of("seeker3").nodes] == ["love", "arbitrate"]
    assert [n.id for n in w.network_of("seeker1").nodes] == ["love", "avoid", "arbitrate"]


def test_copy_and_paste_brings_the_inner_wires_under_new_ids():
    session = braitenberg()
    w = session.world
    net = w.network_of("vehicle")
    net = net.with_connection(
        net.connections[0].model_copy(update={"source": "left_wire", "target": "right_wire"})
    )
    paste = copy_nodes(net, ["left_wire", "right_wire"])
    assert len(paste.connections) == 1  # only the wire between them
    edit(session, paste)
    ids = [n.id for n in w.network_of("vehicle").nodes]
    assert ids == ["left_wire", "right_wire", "transfer1", "transfer2"]
    assert w.network_of("vehicle").connections[-1].source == "transfer1"


def test_moving_icons_is_kept_with_the_network():
    session = braitenberg()
    edit(session, MoveIcon("left_eye", (10, 20)))
    edit(session, MoveIcon("left_wire", (100, 20)))
    net = session.world.network_of("vehicle")
    assert net.layout == {"left_eye": (10.0, 20.0)} and net.node("left_wire").at == (100, 20)
    with pytest.raises(CommandError):
        edit(session, Disconnect(99))


def test_a_network_file_saves_and_loads_back_and_a_bad_one_is_refused(tmp_path):
    w = braitenberg().world
    net = w.network_of("vehicle")
    path = tmp_path / "wiring.toml"
    save_network(net, path)
    sensors, effectors = ("left_eye", "right_eye"), ("left_motor", "right_motor")
    assert load_network(path, sensors, effectors, NODE_TYPES) == net
    text = path.read_text().replace('to = "left_motor"', 'to = "left_eye"')
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(InputError) as caught:
        load_network(bad, sensors, effectors, NODE_TYPES)
    assert caught.value.first_line.startswith(f"{bad}: connections[")
    assert "sensors have no inputs" in caught.value.first_line


def test_autosave_keeps_work_and_sets_a_corrupt_file_aside(tmp_path):
    saves = Autosaves(tmp_path)
    source = str(LEVELS / "braitenberg-2a.toml")
    session = braitenberg()
    session.do(EditNetwork("vehicle", AddNode("love", id="love")))
    saves.save(source, session.world.level)
    restored, message = saves.find(source)
    assert restored is not None
    # the only vehicle of its blueprint: its edited network becomes the blueprint's
    assert "love" in [n.id for n in restored.blueprints["braitenberg"].network.nodes]
    assert "kept" in message
    saves.path_for(source).write_text("format = 'vehicles-level'\nversion = [")
    restored, message = saves.find(source)
    assert restored is None and "set aside" in message
    assert not saves.path_for(source).exists()
    assert saves.path_for(source).with_name(saves.path_for(source).name + ".corrupt").exists()
