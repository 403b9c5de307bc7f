"""``whatif REPLAY --at STEP --commands FILE``: the replay's future with and without commands,
and the step where they diverge, against a direct computation."""

import numpy as np
import pytest

from tests.conftest import LEVELS
from vehicles.commands import EditNetwork, Session, SetSensor
from vehicles.commands.files import save_commands
from vehicles.commands.script import Script
from vehicles.explain.ghost import merged
from vehicles.level import load_level
from vehicles.network.edits import MoveIcon, SetParams
from vehicles.replay import save_replay
from vehicles.run.cli import main
from vehicles.run.service import Run

AT, LATER, SECONDS = 100, 15, 5.0
STEPS = 250


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A recorded run of the path-finding level with a command of its own after ``AT``."""
    session = Session(load_level(LEVELS / "paper-path-finding.toml"))
    run = Run(session, record=True)
    run.step(150)
    run.do(SetSensor("seeker", "left_range", "range", [0, 90]))
    run.step(150)
    path = tmp_path_factory.mktemp("whatif") / "run.replay.json.gz"
    replay = run.replay()
    save_replay(replay, path)
    return path, replay


def change():
    edit = SetParams("avoid", {"range": [0, 60]})
    return [(LATER, EditNetwork("seeker1", edit, scope="blueprint"))]


def direct(replay, extra):
    """The replay re-run from the start with ``extra`` commands (absolute steps), to
    ``AT + STEPS``: the positions of the moving objects after every step, and its summary."""
    session = Session(replay.level, seed=replay.seed)
    run = Run(session, Script(merged(replay.commands, extra)))
    paths = [session.world.bodies.position.copy()]
    run.observers.append(lambda w: paths.append(w.bodies.position.copy()))
    run.step(AT + STEPS)
    return np.array(paths), run.summary()


def test_whatif_diverges_where_the_direct_runs_do(recorded, tmp_path, capsys):
    path, replay = recorded
    commands = tmp_path / "edits.toml"
    save_commands(change(), commands)
    assert main(["whatif", str(path), "--at", str(AT), "--commands", str(commands)]) == 0
    lines = capsys.readouterr().out.splitlines()
    without, without_summary = direct(replay, [])
    with_change, with_summary = direct(replay, [(AT + step, c) for step, c in change()])
    parted = np.flatnonzero((without != with_change).any(axis=(1, 2)))
    assert parted[0] > AT + LATER
    assert lines == [
        f"without: {without_summary.line()}",
        f"with: {with_summary.line()}",
        f"diverged at step {parted[0]}",
    ]


def test_a_change_that_moves_nothing_does_not_diverge(recorded, tmp_path, capsys):
    path, _ = recorded
    commands = tmp_path / "layout.toml"
    save_commands([(0, EditNetwork("seeker1", MoveIcon("love", (10.0, 20.0))))], commands)
    assert main(["whatif", str(path), "--at", "40", "--commands", str(commands)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-1] == "no divergence" and out[0].removeprefix("without: ") == out[1][6:]


@pytest.mark.parametrize(
    ("args", "where"),
    [
        (["--at", "999"], "{replay}: --at: expected a step from 0 to 300"),
        (["--at", "5", "--seconds", "0"], "{replay}: --seconds: expected seconds above 0"),
    ],
)
def test_whatif_refuses_bad_input_in_one_line(recorded, tmp_path, capsys, args, where):
    path, _ = recorded
    commands = tmp_path / "edits.toml"
    save_commands(change(), commands)
    assert main(["whatif", str(path), "--commands", str(commands), *args]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [where.format(replay=path)]


def test_a_refused_command_names_its_entry_in_the_command_file(recorded, tmp_path, capsys):
    path, _ = recorded
    commands = tmp_path / "wrong.toml"
    save_commands([(3, EditNetwork("seeker1", SetParams("nobody", {"range": [0, 9]})))], commands)
    assert main(["whatif", str(path), "--at", "10", "--commands", str(commands)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"{commands}: commands[0]: at step 3: refused: there is no node")


def test_an_unreadable_command_file_is_bad_input(recorded, tmp_path, capsys):
    path, _ = recorded
    missing = tmp_path / "missing.toml"
    assert main(["whatif", str(path), "--at", "10", "--commands", str(missing)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(str(missing))
