"""Muting a node or a wire: its output held at 0, as an edit like every other, kept in files
and replays; a network that mutes nothing runs exactly as before."""

import numpy as np
import pytest

from tests.conftest import LEVELS, TWO_MOTORS, make_world, vehicle
from vehicles.commands import CommandError, EditNetwork, Session, command_from_data
from vehicles.commands.base import command_to_data
from vehicles.level.io import level_to_toml, load_level, parse_level
from vehicles.network.compiled import CompiledNetwork
from vehicles.network.edits import Mute, edit_from_data
from vehicles.network.files import load_network, save_network
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.replay import Recorder
from vehicles.replay.verify import verify
from vehicles.run.service import Run

NETWORK = {
    "nodes": [
        {"id": "go", "type": "transfer", "points": [[0, 3]]},
        {"id": "half", "type": "transfer", "points": [[0, 0], [10, 5]]},
    ],
    "connections": [
        {"from": "go", "to": "left_motor", "offset": 0.25},
        {"from": "go", "to": "half"},
        {"from": "half", "to": "right_motor", "scale": 2.0, "offset": 1.0},
    ],
}


def cart_world():
    return make_world(
        blueprints={
            "cart": {
                "shape": {"circle": 10},
                "sensors": [],
                "effectors": TWO_MOTORS,
                "network": NETWORK,
            }
        },
        vehicles=[vehicle("c", "cart", (500, 500))],
    )


def inputs_after_a_step(world):
    world.step()
    return world.effectors.inputs.copy()


def test_unmuted_network_drives_its_motors():
    world = cart_world()
    assert list(inputs_after_a_step(world)) == [3.25, 1.5 * 2.0 + 1.0]


def test_a_muted_node_holds_its_output_at_zero_so_its_wires_carry_only_their_offset():
    session = Session(cart_world().level)
    session.do(EditNetwork("c", Mute(node="go"), scope="blueprint"))
    assert session.world.network_of("c").node("go").muted
    # go's wires carry their offsets only; half hears 0, so right_motor gets 2 * 0 + 1
    assert list(inputs_after_a_step(session.world)) == [0.25, 1.0]


def test_a_muted_wire_carries_nothing_not_even_its_offset():
    session = Session(cart_world().level)
    session.do(EditNetwork("c", Mute(wire=2), scope="blueprint"))
    assert session.world.network_of("c").connections[2].muted
    assert list(inputs_after_a_step(session.world)) == [3.25, 0.0]


def test_mute_is_in_the_history_and_undoes_exactly():
    session = Session(cart_world().level)
    before = session.world.network_of("c")
    session.do(EditNetwork("c", Mute(node="go"), scope="blueprint"))
    assert session.undo() == "mute or unmute (c)"
    assert session.world.network_of("c") == before
    assert list(inputs_after_a_step(session.world)) == [3.25, 4.0]
    session.redo()
    assert list(inputs_after_a_step(session.world)) == [0.25, 1.0]
    session.do(EditNetwork("c", Mute(node="go", muted=False), scope="blueprint"))
    assert session.world.network_of("c") == before


def test_a_mute_names_one_existing_node_or_wire():
    session = Session(cart_world().level)
    for edit in (Mute(), Mute(node="go", wire=0), Mute(node="nobody"), Mute(wire=7)):
        with pytest.raises(CommandError):
            session.do(EditNetwork("c", edit))


def test_mute_round_trips_as_command_data():
    command = EditNetwork("c", Mute(wire=1, muted=False))
    data = command_to_data(command)
    assert data["edit"] == {"edit": "mute", "wire": 1, "muted": False}
    assert command_from_data(data) == command
    assert edit_from_data({"edit": "mute", "node": "go"}) == Mute(node="go")


def test_a_network_that_mutes_nothing_compiles_to_the_same_tables():
    plain = Network.model_validate(NETWORK)
    muted_then_not = Network.model_validate(
        {
            **NETWORK,
            "nodes": [{**n, "muted": False} for n in NETWORK["nodes"]],
            "connections": [{**c, "muted": False} for c in NETWORK["connections"]],
        }
    )
    sensors, effectors = (), ("left_motor", "right_motor")
    a = CompiledNetwork(plain, sensors, effectors, NODE_TYPES)
    b = CompiledNetwork(muted_then_not, sensors, effectors, NODE_TYPES)
    assert np.array_equal(a.packed_ints, b.packed_ints)
    assert np.array_equal(a.packed_floats, b.packed_floats)
    assert plain.model_dump(by_alias=True) == muted_then_not.model_dump(by_alias=True)
    assert "muted" not in level_to_toml(cart_world().level)


def test_muting_keeps_the_order_nodes_settle_in():
    sensors, effectors = (), ("left_motor", "right_motor")
    plain = CompiledNetwork(Network.model_validate(NETWORK), sensors, effectors, NODE_TYPES)
    muted = Network.model_validate(NETWORK)
    muted = muted.with_node(muted.node("go").model_copy(update={"muted": True}))
    held = CompiledNetwork(muted, sensors, effectors, NODE_TYPES)
    assert (held.order, held.depth) == (plain.order, plain.depth)


def test_muted_is_kept_in_levels_and_network_files(tmp_path):
    session = Session(cart_world().level)
    session.do(EditNetwork("c", Mute(node="half"), scope="blueprint"))
    session.do(EditNetwork("c", Mute(wire=0), scope="blueprint"))
    text = level_to_toml(session.world.level)
    assert text.count("muted = true") == 2
    again = parse_level(text, "<saved>").blueprints["cart"].network
    assert again == session.world.network_of("c")
    path = tmp_path / "cart.toml"
    save_network(again, path)
    loaded = load_network(path, (), ("left_motor", "right_motor"), NODE_TYPES)
    assert loaded.node("half").muted and loaded.connections[0].muted
    assert not loaded.node("go").muted and not loaded.connections[1].muted


def test_a_replay_with_a_mute_verifies():
    level = load_level(LEVELS / "paper-path-finding.toml")
    session = Session(level)
    run = Run(session, record=True)
    run.step(40)
    run.do(EditNetwork("seeker1", Mute(node="avoid"), scope="blueprint"))
    run.step(40)
    run.do(EditNetwork("seeker1", Mute(wire=0)))
    run.step(40)
    replay = run.replay()
    assert any(data["edit"]["edit"] == "mute" for _, data in session.world.journal)
    verdict = verify(replay)
    assert verdict.ok, verdict.reason
    assert isinstance(run.recorder, Recorder)
