"""The play controller decides what a player's intents do, headless: no window, no pygame."""

import subprocess
import sys

import pytest

from tests.conftest import LEVELS, ROOT
from vehicles.campaign.entries import load_campaign
from vehicles.campaign.progress import ProgressStore
from vehicles.commands import Move, SetNetwork, SetSensor
from vehicles.level.io import load_level
from vehicles.play.controller import PlayController
from vehicles.play.puzzle import puzzle_for
from vehicles.replay.format import load_replay
from vehicles.replay.store import saved_replays
from vehicles.replay.verify import verify
from vehicles.resources import CAMPAIGN_FILE

PATH_FINDING = LEVELS / "paper-path-finding.toml"
SANDBOX = LEVELS / "sandbox.toml"


def left_range(play):
    """The range of the seekers' left_range sensor in the level the run starts from."""
    sensors = play.world.level.blueprints["seeker"].sensors
    return next(s for s in sensors if s.name == "left_range").range


def controller(path=PATH_FINDING, puzzle=None):
    return PlayController(load_level(path), str(path), puzzle=puzzle)


def campaign_controller(index=0, tmp_path=None):
    entries = load_campaign(CAMPAIGN_FILE)
    level = entries[index].level
    store = ProgressStore(tmp_path / "progress.json") if tmp_path else None
    puzzle = puzzle_for(level, str(entries[index].level_path), store, entries, index)
    return PlayController(level, str(entries[index].level_path), puzzle=puzzle), entries


@pytest.mark.slow
def test_the_controller_and_the_run_service_import_no_pygame():
    code = (
        "import sys\n"
        "import vehicles.play.controller, vehicles.play.describe, vehicles.run.service\n"
        "from vehicles.level.io import load_level\n"
        "from vehicles.play.controller import PlayController\n"
        "p = PlayController(load_level('levels/sandbox.toml'), 'levels/sandbox.toml')\n"
        "p.step(3)\n"
        "print('pygame' in sys.modules)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "False"


def test_a_change_undone_and_redone_says_what_in_words():
    play = controller()
    start = play.world.pose("seeker1")
    assert not play.do(Move("seeker1", (100.0, 120.0))).refused
    assert play.step_history().text.startswith("Undone: ")
    assert play.world.pose("seeker1") == start
    assert play.step_history(redo=True).text.startswith("Redone: ")
    assert play.world.pose("seeker1")[0] == (100.0, 120.0)
    nothing = controller().step_history()
    assert nothing.refused and nothing.text == "Nothing to undo"


def test_a_refused_command_says_why_and_changes_nothing():
    play = controller()
    before = play.world.level
    reply = play.do(SetSensor("seeker", "no_such_sensor", "range", [0, 10]))
    assert reply.refused and reply.text.startswith("Refused: ")
    assert "no_such_sensor" in reply.text
    assert play.world.level == before


def test_reset_keeps_the_edits_and_restore_goes_back_to_the_level_as_shipped():
    play = controller()
    play.do(SetSensor("seeker", "left_range", "range", [0, 70]))
    play.step(20)
    assert "Reset" in play.reset().text
    assert play.world.step_count == 0
    assert left_range(play) == (0, 70)
    assert play.edited
    play.restore()
    assert not play.edited and play.world.step_count == 0
    assert play.step_history().text == "Undone: restore level"
    assert play.edited


def test_typed_values_are_checked_with_the_reason():
    play = controller()
    assert play.retime(ticks="0").text == "Refused: 0 is below 1"
    assert play.retime(time_step="fast").text == "Refused: 'fast' is not a number"
    assert play.retime(pulses="4").text == "Clock changed"
    assert play.world.spec.max_pulses == 4
    assert play.edit_pose("seeker1", "10", "x", "0", "#ffffff").refused
    assert play.set_present("-1").refused


def test_placing_names_each_new_object_and_delete_takes_it_away(tmp_path):
    play = controller(SANDBOX)
    first, said = play.place("obstacle", (200.0, 200.0))
    second, _ = play.place("obstacle", (300.0, 200.0))
    assert (first, second) == ("obstacle1", "obstacle2")
    assert said.text.startswith("Placed obstacle1")
    name, refused = play.place("vehicle", (100.0, 100.0), blueprint="no such blueprint")
    assert name is None and refused.refused
    assert play.delete("obstacle1").text.startswith("Deleted obstacle1")
    assert "obstacle1" not in play.world.by_name
    assert play.delete(None).refused


def test_saving_refuses_a_name_that_is_not_a_level_and_writes_one_that_is(tmp_path):
    play = controller(SANDBOX)
    assert play.save(str(tmp_path / "level.txt")).text.endswith("ends in .toml")
    reply = play.save(str(tmp_path / "mine.toml"))
    assert not reply.refused and (tmp_path / "mine.toml").is_file()
    assert load_level(tmp_path / "mine.toml") == play.world.level


def test_work_is_autosaved_and_offered_back_once():
    play = controller()
    play.do(SetSensor("seeker", "left_range", "range", [0, 70]))
    again = controller()
    assert not again.offer_work().refused and again.restorable is not None
    assert again.restore_work().text == "Your work is back"
    assert left_range(again) == (0, 70)
    declined = controller()
    declined.offer_work()
    declined.decline_work()
    assert controller().offer_work().text == "" and controller().restorable is None


def test_a_kept_replay_verifies_and_a_run_that_never_stepped_is_not_kept():
    play = controller()
    assert play.keep_replay().text == "Nothing to keep yet: run the world first"
    play.do(SetSensor("seeker", "left_range", "range", [0, 70]))
    play.step(60)
    play.do(Move("seeker2", (300.0, 300.0)))
    play.step(40)
    said = play.keep_replay()
    assert said.text.startswith("Replay kept in ")
    [path] = saved_replays()
    replay = load_replay(path)
    assert replay.end_step == 100 and len(replay.commands) == 2
    assert verify(replay).ok


def test_a_puzzle_result_is_taken_once_per_run_and_recorded(tmp_path):
    play, entries = campaign_controller(0, tmp_path)
    vehicle = play.vehicle_to_wire()
    play.do(SetNetwork(vehicle, entries[0].solution, "blueprint"))
    while (result := play.take_result()) is None:
        assert play.step(50) > 0 or play.world.decided
    assert result.summary.met and result.earlier == ()
    assert play.take_result() is None  # once per run
    assert len(play.puzzle.progress().attempts) == 1
    play.reset()  # a new run is decided afresh
    while (again := play.take_result()) is None:
        play.step(50)
    assert again.summary == result.summary and len(again.earlier) == 1
    assert len(play.puzzle.progress().attempts) == 2


def test_a_puzzle_refuses_a_part_change_its_rules_forbid():
    play, _ = campaign_controller(0)
    vehicle = play.vehicle_to_wire()
    sensor = play.world.by_name[vehicle].sensors[0].name
    reply = play.edit_part(vehicle, f"sensor:{sensor}", "position", "5, 3")
    assert reply.refused and "may not be moved" in reply.text
