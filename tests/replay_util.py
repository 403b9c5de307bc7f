"""A scripted run on the path-finding level that gives every kind of command, live."""

from tests.conftest import LEVELS
from vehicles.commands import (
    AddObject,
    AssignNetwork,
    Command,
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
)
from vehicles.level import load_level
from vehicles.level.schema import KeyframeSpec
from vehicles.network.edits import AddNode, Connect
from vehicles.replay import Playback, Recorder

LEVEL = LEVELS / "paper-path-finding.toml"
RUN_STEPS = 260  # motion steps of the scripted run
GHOST_PATH = (
    KeyframeSpec(time=3.0, position=(300.0, 300.0), heading=0.0),
    KeyframeSpec(time=5.0, position=(500.0, 300.0), heading=90.0),
)


def scripted_commands(session: Session) -> dict[int, list[Command]]:
    """Commands by the step they are given at: every command type, a random node among them."""
    love = session.world.network_of("seeker1")
    return {
        0: [Move("seeker2", (180.0, 90.0), 45.0)],
        20: [SetSensor("seeker", "left_range", "range", [0, 90])],
        30: [SetEffector("seeker", "right_motor", "gain", 45.0)],
        40: [
            EditNetwork("seeker1", AddNode("random", "chance", params={"probability": 0.3})),
            EditNetwork("seeker1", Connect("chance.out", "left_motor", scale=20.0)),
        ],
        60: [
            AddObject(
                "prop",
                {"name": "crate", "position": [400.0, 150.0], "shape": {"box": [20.0, 20.0]}},
            )
        ],
        70: [
            AddObject(
                "obstacle",
                {"name": "wall9", "position": [200.0, 400.0], "shape": {"box": [30.0, 30.0]}},
            )
        ],
        80: [SetColour("seeker3", "#40ff40")],
        90: [SetBehaviour("seeker3", False)],
        100: [Fork("seeker2")],
        110: [SetNetwork("seeker3", love.with_params("love", forward_scale=0.7))],
        120: [AssignNetwork("seeker", love, ("seeker2",))],
        130: [Retime(ticks_per_step=2)],
        150: [RemoveObject("wall9"), SetBehaviour("seeker3", True)],
        170: [RemoveObject("crate")],
        175: [SetKeyframes("seeker2", GHOST_PATH)],
        180: [SetControl("keyframes", "seeker2")],
        200: [SetPresent(2.5)],
        230: [SetControl("behaviour")],  # the world's switch back to behavioural control
    }


def record_scripted_run(steps: int = RUN_STEPS):
    """Run the script with a recorder; returns (session, recorder)."""
    session = Session(load_level(LEVEL))
    recorder = Recorder(session.world, every=25, source=str(LEVEL))
    script = scripted_commands(session)
    for step in range(steps):
        for command in script.get(step, []):
            session.do(command)
        session.world.step()
        recorder.after_step()
    return session, recorder


def straight_hashes(replay) -> dict[int, str]:
    """The state hash at every step of a replay played straight through from step 0, the
    states a seek must land on."""
    straight = Playback(replay)
    hashes = {0: straight.world.state_hash()}
    while not straight.at_end:
        straight.advance()
        hashes[straight.step] = straight.world.state_hash()
    return hashes
