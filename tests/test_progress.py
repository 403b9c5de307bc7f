"""Progress: bests per measure with their solutions, earlier attempts, locked/open/solved, and a
file that survives a killed process."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from tests.conftest import ROOT
from vehicles.campaign.progress import (
    MAX_ATTEMPTS,
    Progress,
    ProgressStore,
    level_states,
    read_progress,
    with_attempt,
)
from vehicles.network.model import Connection, Network
from vehicles.reading import MAX_FILE_BYTES
from vehicles.run.summary import Summary

ONE_WIRE = Network(connections=(Connection(source="eye", target="motor"),))
TWO_WIRES = Network(
    connections=(
        Connection(source="eye", target="motor"),
        Connection(source="eye", target="motor", scale=2.0),
    )
)


def _score(met=True, time=5.0, parts=1, collisions=0):
    reason = "reached light" if met else "time limit"
    return Summary("met" if met else "failed", reason, 0, time, time, parts, collisions)


def test_each_measure_keeps_its_own_best_and_the_solution_that_made_it():
    progress = with_attempt(Progress(), "a", _score(time=6.0, parts=1, collisions=2), ONE_WIRE)
    progress = with_attempt(progress, "a", _score(time=4.0, parts=2, collisions=3), TWO_WIRES)
    best = progress.of("a").best
    assert (best["time"].value, best["time"].solution) == (4.0, TWO_WIRES)
    assert (best["parts"].value, best["parts"].solution) == (1, ONE_WIRE)
    assert (best["collisions"].value, best["collisions"].solution) == (2, ONE_WIRE)
    assert [a.time for a in progress.of("a").attempts] == [6.0, 4.0]


def test_a_failed_attempt_is_remembered_but_never_a_best():
    progress = with_attempt(Progress(), "a", _score(met=False, time=1.0), ONE_WIRE)
    assert not progress.of("a").solved
    assert progress.of("a").best == {}
    assert len(progress.of("a").attempts) == 1


def test_earlier_attempts_are_capped_keeping_the_latest():
    progress = Progress()
    for i in range(MAX_ATTEMPTS + 5):
        progress = with_attempt(progress, "a", _score(met=False, time=float(i)), ONE_WIRE)
    times = [a.time for a in progress.of("a").attempts]
    assert len(times) == MAX_ATTEMPTS and times[-1] == MAX_ATTEMPTS + 4


def test_a_level_opens_when_the_one_before_it_is_solved():
    keys = ["one", "two", "three"]
    assert level_states(keys, Progress()) == ["open", "locked", "locked"]
    progress = with_attempt(Progress(), "one", _score(), ONE_WIRE)
    assert level_states(keys, progress) == ["solved", "open", "locked"]
    progress = with_attempt(progress, "two", _score(met=False), ONE_WIRE)
    assert level_states(keys, progress) == ["solved", "open", "locked"]
    progress = with_attempt(progress, "three", _score(), ONE_WIRE)  # solved out of order
    assert level_states(keys, progress) == ["solved", "open", "solved"]


def test_the_store_lives_in_the_data_folder_and_reads_back_what_it_wrote(tmp_path, monkeypatch):
    monkeypatch.setenv("VEHICLES_DATA_DIR", str(tmp_path / "data"))
    store = ProgressStore()
    assert store.path == tmp_path / "data" / "progress.json"
    assert store.load() == (Progress(), "")
    written = store.record("a", _score(time=3.5), TWO_WIRES)
    assert ProgressStore().load() == (written, "")
    assert written.of("a").best["time"].solution == TWO_WIRES


def test_an_unreadable_file_is_set_aside_and_reported(tmp_path):
    path = tmp_path / "progress.json"
    path.write_text(json.dumps({"format": "vehicles-progress", "version": 1, "levels": 3}))
    progress, message = ProgressStore(path).load()
    assert progress == Progress()
    assert "could not be read and was set aside" in message and "levels" in message
    assert not path.exists() and (tmp_path / "progress.json.corrupt").exists()


WRITER = """
import sys
from vehicles.run.summary import Summary
from vehicles.campaign.progress import ProgressStore
from vehicles.network.model import Network

store = ProgressStore(sys.argv[1])
nodes = [{"id": f"n{i}", "type": "transfer"} for i in range(40)]
network = Network.model_validate({"nodes": nodes})
i = 0
while True:
    goal = "met" if i % 2 == 0 else "failed"
    store.record(f"level{i % 3}", Summary(goal, "r", i, float(i), float(i), i, 0), network)
    i += 1
    if i == 5:
        print("writing", flush=True)
"""


@pytest.mark.slow
def test_progress_survives_a_kill_at_any_moment(tmp_path):
    """A writer recording attempts in a loop is killed with SIGKILL again and again; the file
    always loads, and attempts only ever accumulate."""
    path = tmp_path / "progress.json"
    seen = 0
    for round_ in range(6):
        writer = subprocess.Popen(
            [sys.executable, "-c", WRITER, str(path)],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            text=True,
            env={**os.environ, "PYTHONPATH": str(ROOT)},
        )
        assert writer.stdout.readline() == "writing\n"
        time.sleep(0.01 + 0.037 * round_)  # a different moment each round
        os.kill(writer.pid, signal.SIGKILL)
        writer.wait()
        progress = read_progress(path)  # raises if the file were torn
        total = sum(len(p.attempts) for p in progress.levels.values())
        assert total >= seen
        seen = total
    assert not list(tmp_path.glob("*.corrupt"))


def test_the_history_stays_within_what_the_reader_reads(tmp_path):
    """40 levels of 200 attempts each, every one met: bests and recent attempts are kept, and
    the file reads back (unbounded, it took 966 KB, over the reader's limit)."""
    store = ProgressStore(tmp_path / "progress.json")
    progress = Progress()
    for level in range(40):
        for i in range(200):
            score = _score(time=200.0 - i * 0.37 - level, parts=1 + i % 7, collisions=i % 3)
            progress = with_attempt(progress, f"levels/campaign/{level:02d}.toml", score, TWO_WIRES)
    store.save(progress)
    assert store.path.stat().st_size <= MAX_FILE_BYTES
    again, message = store.load()
    assert message == "" and again == progress
    level = again.of("levels/campaign/07.toml")
    assert level.attempted == 200 and len(level.attempts) == MAX_ATTEMPTS
    assert level.best["time"].value == 200.0 - 199 * 0.37 - 7
