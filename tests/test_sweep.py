"""``python main.py sweep``: rows equal to single runs, bad input, Ctrl+C, --resume, the plot."""

import csv
import os
import re
import signal
import subprocess
import sys
import time

import pytest

from tests.conftest import DATA, LEVELS, ROOT
from tests.study_util import wander_level
from vehicles.limits import MAX_RUNS
from vehicles.network.files import save_network
from vehicles.run.cli import main
from vehicles.study.command import worker_count
from vehicles.study.pool import default_workers

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

PATH_FINDING = LEVELS / "paper-path-finding.toml"
LAST_LINE = re.compile(
    r"^sweep: runs=(\d+) met=(\d+) workers=(\d+) wall_s=(\d+\.\d\d) speedup=(\d+\.\d\d)$"
)
RUN_LINE = re.compile(
    r"^(.*): (\d+) steps, ([\d.]+) s simulated, \d+ parts, (\d+) collisions, (\d+) contacts$"
)
INTERRUPT_TIMEOUT_S = 60  # seconds for an interrupted sweep to stop
INTERRUPTED_SEEDS = 4  # runs of the interrupted sweep, about a second each, two at a time
VARY_AVOID = "seeker.avoid.range=[0, 40]"
SPEEDUP_SLACK = 0.25  # of the clocks: processor and wall seconds are not read at one instant


def command(*args, **kwargs):
    return subprocess.run(
        [sys.executable, "main.py", *args], cwd=ROOT, capture_output=True, text=True, **kwargs
    )


def rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def without_clock(row):
    return {k: v for k, v in row.items() if k != "run_s"}


@pytest.mark.parametrize(
    ("level", "path", "values", "line", "seeds"),
    [
        ("path-finding", "seeker.avoid.range", ("[0, 40]",), "range = [0, 25]", "5"),
        ("wander", "wanderer.left_kick.probability", ("0.6",), "probability = 0.3", "1,2"),
    ],
)
def test_a_swept_row_is_the_same_run_as_main_py_run(tmp_path, level, path, values, line, seeds):
    source = PATH_FINDING if level == "path-finding" else wander_level(tmp_path)
    out = tmp_path / "results.csv"
    swept = command(
        "sweep",
        str(source),
        "--vary",
        f"{path}={';'.join(values)}",
        "--seed-list",
        seeds,
        "--workers",
        "2",
        "--out",
        str(out),
    )
    assert swept.returncode == 0, swept.stderr
    results = rows(out)
    assert [(r[path], r["seed"]) for r in results] == [
        (v, s) for v in values for s in seeds.split(",")
    ]
    text = source.read_text()
    assert text.count(line) >= 1
    for row in results:
        alone = tmp_path / "alone.toml"
        key = line.split(" = ")[0]
        alone.write_text(text.replace(line, f"{key} = {row[path]}", 1))
        single = command("run", str(alone), "--seed", row["seed"], "--quiet")
        match = RUN_LINE.match(single.stdout.strip())
        outcome, steps, simulated, collisions, contacts = match.groups()
        assert row["met"] == ("true" if outcome.startswith("goal met") else "false")
        assert int(row["steps"]) == int(steps)
        assert (int(row["collisions"]), int(row["contacts"])) == (int(collisions), int(contacts))
        if row["met"] == "true":
            assert f"{float(row['time_to_goal']):.2f}" == simulated
    if level == "wander":  # the seed matters here: different seeds, different runs
        first = [without_clock(r) for r in results if r[path] == values[0]]
        assert first[0]["path_mean"] != first[1]["path_mean"]
    last = swept.stdout.strip().splitlines()[-1]
    runs, met, workers, _, _ = LAST_LINE.match(last).groups()
    assert (int(runs), int(met), int(workers)) == (
        len(results),
        sum(r["met"] == "true" for r in results),
        min(2, len(results)),  # no more workers than runs
    )
    assert "success" in swept.stdout  # the summary table


def sweep_in_process(capsys, *args):
    code = main(["sweep", *args, "--quiet"])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize(
    ("level", "vary", "message"),
    [
        (
            PATH_FINDING,
            "seeker.avoidx.range=[0, 25]",
            "paper-path-finding.toml: --vary seeker.avoidx.range: blueprint seeker has no node,"
            " sensor or effector 'avoidx'",
        ),
        (
            PATH_FINDING,
            "seeker.avoid.range=[0, 25];[0, 99, 3]",
            "paper-path-finding.toml: blueprints.seeker.network.nodes[1].range",
        ),
        (
            PATH_FINDING,
            "world.time_step=0.02;0",
            "paper-path-finding.toml: world.time_step: expected a number above 0, got 0"
            " (with --vary world.time_step=0)",
        ),
        (
            DATA / "bad_mass.toml",
            "world.seed=1",
            "bad_mass.toml: blueprints.seeker.mass: expected a number above 0",
        ),
        (DATA / "missing.toml", "world.seed=1", "missing.toml: cannot read the file"),
    ],
)
def test_bad_input_exits_2_naming_the_path_before_any_run(tmp_path, capsys, level, vary, message):
    out = tmp_path / "results.csv"
    code, stdout, stderr = sweep_in_process(capsys, str(level), "--vary", vary, "--out", str(out))
    assert code == 2
    assert message in stderr.splitlines()[0]
    assert "Traceback" not in stderr and "sweep:" not in stdout
    assert not out.exists()  # nothing ran, nothing was written


def test_resuming_into_the_results_of_another_sweep_is_refused(tmp_path, capsys):
    out = tmp_path / "results.csv"
    args = ["--steps", "5", "--out", str(out), "--workers", "1"]
    assert sweep_in_process(capsys, str(PATH_FINDING), "--vary", "world.seed=1", *args)[0] == 0
    code, _, stderr = sweep_in_process(
        capsys, str(PATH_FINDING), "--vary", "seeker.avoid.steepness=2", *args, "--resume"
    )
    assert code == 2
    assert stderr.startswith(f"{out}: line 1: expected the columns seeker.avoid.steepness,seed,")


def test_a_solution_is_applied_before_the_sweep_varies(tmp_path, capsys):
    from vehicles.level.io import load_level

    network = load_level(PATH_FINDING).blueprints["seeker"].network
    solution = tmp_path / "long-range.toml"
    save_network(network.with_params("avoid", range=[0, 60]), solution)
    common = ["--seed-list", "0", "--steps", "150", "--workers", "1"]
    with_solution, plain = tmp_path / "a.csv", tmp_path / "b.csv"
    code, _, err = sweep_in_process(
        capsys,
        str(PATH_FINDING),
        "--solution",
        str(solution),
        "--vary",
        "seeker.avoid.steepness=2",
        "--out",
        str(with_solution),
        *common,
    )
    assert code == 0, err
    code, _, err = sweep_in_process(
        capsys,
        str(PATH_FINDING),
        "--vary",
        "seeker.avoid.range=[0, 60];[0, 25]",
        "--out",
        str(plain),
        *common,
    )
    assert code == 0, err
    a, b = rows(with_solution), rows(plain)
    same = ("steps", "collisions", "path_mean", "path_max", "goal_distance")
    assert [a[0][k] for k in same] == [b[0][k] for k in same]
    assert [a[0][k] for k in same] != [b[1][k] for k in same]  # the range does matter


def test_sweep_solution_and_run_solution_give_the_same_run(tmp_path, capsys):
    campaign = LEVELS / "campaign"
    level, solution = campaign / "06-arbitrate.toml", LEVELS / "solutions" / "06-arbitrate.toml"
    out = tmp_path / "r.csv"
    args = ["--solution", str(solution), "--vary", "world.seed=0", "--out", str(out)]
    code, _, err = sweep_in_process(capsys, str(level), *args, "--workers", "1")
    assert code == 0, err
    [row] = rows(out)
    single = command("run", str(level), "--solution", str(solution), "--quiet")
    match = RUN_LINE.match(single.stdout.splitlines()[0])
    outcome, steps, simulated, collisions, contacts = match.groups()
    assert row["met"] == "true" and outcome.startswith("goal met")
    assert (row["steps"], row["collisions"], row["contacts"]) == (steps, collisions, contacts)
    assert f"{float(row['time_to_goal']):.2f}" == simulated


def test_a_solution_that_does_not_fit_exits_2(tmp_path, capsys):
    solution = tmp_path / "bad.toml"
    solution.write_text(
        'format = "vehicles-network"\nversion = 1\nconnections = [{ from = "nose", to = "x" }]\n'
    )
    code, _, stderr = sweep_in_process(
        capsys,
        str(PATH_FINDING),
        "--solution",
        str(solution),
        "--vary",
        "world.seed=1",
        "--out",
        str(tmp_path / "r.csv"),
    )
    assert code == 2
    assert stderr.startswith(f"{solution}: connections[0]")


def _descendants(pid):
    found = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as handle:
            for child in (int(p) for p in handle.read().split()):
                found += [child, *_descendants(child)]
    return found


def _alive(pid):
    try:
        with open(f"/proc/{pid}/status") as handle:
            return "\nState:\tZ" not in handle.read()
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="reads /proc")
def test_ctrl_c_stops_the_workers_keeps_finished_rows_and_resume_runs_the_rest(tmp_path):
    out = tmp_path / "results.csv"
    args = [
        "sweep",
        str(PATH_FINDING),
        "--vary",
        "seeker.avoid.range=[0, 40]",
        "--seeds",
        str(INTERRUPTED_SEEDS),
        "--workers",
        "2",
        "--out",
        str(out),
    ]
    sweep = subprocess.Popen(
        [sys.executable, "main.py", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + INTERRUPT_TIMEOUT_S
    while not (out.exists() and len(rows(out)) >= 1):
        assert sweep.poll() is None and time.monotonic() < deadline, "no row appeared"
        time.sleep(0.02)
    processes = _descendants(sweep.pid)  # the workers, and the fork server they come from
    assert len(processes) >= 2
    sweep.send_signal(signal.SIGINT)
    stdout, stderr = sweep.communicate(timeout=INTERRUPT_TIMEOUT_S)
    assert sweep.returncode == 130, stderr
    assert "Traceback" not in stderr and "leaked semaphore" not in stderr
    assert "interrupted" in stderr
    kept = rows(out)
    assert 1 <= len(kept) < INTERRUPTED_SEEDS
    assert all(r["outcome"] == "met" and r["error"] == "" for r in kept)
    deadline = time.monotonic() + INTERRUPT_TIMEOUT_S
    while any(_alive(pid) for pid in processes):
        assert time.monotonic() < deadline, "a worker outlived the sweep"
        time.sleep(0.05)
    runs = int(LAST_LINE.match(stdout.strip().splitlines()[-1]).group(1))
    assert runs == len(kept)

    resumed = command(*args, "--resume")
    assert resumed.returncode == 0, resumed.stderr
    assert f"resume: {len(kept)} of {INTERRUPTED_SEEDS} runs already in" in resumed.stderr
    last = LAST_LINE.match(resumed.stdout.strip().splitlines()[-1])
    assert int(last.group(1)) == INTERRUPTED_SEEDS - len(kept)
    final = rows(out)
    assert [r["seed"] for r in final] == [str(s) for s in range(INTERRUPTED_SEEDS)]
    by_seed = {r["seed"]: r for r in final}
    for row in kept:  # kept as they were, run_s included: they were not run again
        assert by_seed[row["seed"]] == row


def test_the_plot_draws_every_measure_against_the_varied_value(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    from PIL import Image

    plot = tmp_path / "study.png"
    code, _, err = sweep_in_process(
        capsys,
        str(wander_level(tmp_path)),
        "--vary",
        "wanderer.left_motor.gain=20;60;100",
        "--seeds",
        "2",
        "--workers",
        "2",
        "--out",
        str(tmp_path / "r.csv"),
        "--plot",
        str(plot),
    )
    assert code == 0, err
    with Image.open(plot) as image:
        assert image.format == "PNG"
        assert image.size == (1260, 640)  # 3 x 2 panels of 4.2 x 3.2 inches at 100 dpi
        colours = image.convert("RGB").getcolors(maxcolors=1 << 20)
        assert len(colours) > 50  # drawn, not blank


@pytest.mark.parametrize(
    ("module", "option", "hint"),
    [
        (
            "matplotlib",
            ["--plot", "study.png"],
            'study.png: install the plot extra: pip install -e ".[plot]"',
        ),
        ("distributed", ["--backend", "dask"], "--backend dask: install the cluster extra"),
    ],
)
def test_a_missing_extra_exits_2_with_what_to_install(
    tmp_path, capsys, monkeypatch, module, option, hint
):
    monkeypatch.setitem(sys.modules, module, None)  # import fails as if not installed
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = sweep_in_process(
        capsys, str(PATH_FINDING), "--vary", "world.seed=1", "--out", "r.csv", *option
    )
    assert code == 2
    assert stderr.startswith(hint)
    assert not (tmp_path / "r.csv").exists() and "sweep:" not in stdout


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="reads /proc")
def test_kill_9_of_the_sweep_ends_its_workers_fork_server_and_resource_tracker(tmp_path):
    out = tmp_path / "results.csv"
    args = ["sweep", str(PATH_FINDING), "--vary", VARY_AVOID, "--seeds", "40", "--workers", "2"]
    sweep = subprocess.Popen(
        [sys.executable, "main.py", *args, "--out", str(out)],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + INTERRUPT_TIMEOUT_S
    while len(_descendants(sweep.pid)) < 4:  # two workers, the fork server, the tracker
        assert sweep.poll() is None and time.monotonic() < deadline, "the pool did not start"
        time.sleep(0.02)
    processes = _descendants(sweep.pid)
    sweep.kill()
    sweep.wait()
    deadline = time.monotonic() + INTERRUPT_TIMEOUT_S
    while any(_alive(pid) for pid in processes):
        assert time.monotonic() < deadline, "a pool process outlived the sweep"
        time.sleep(0.05)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs named pipes")
def test_results_that_are_not_a_regular_file_are_refused_without_reading(tmp_path, capsys):
    fifo = tmp_path / "results.csv"
    os.mkfifo(fifo)
    for extra in ([], ["--resume"]):
        code, _, stderr = sweep_in_process(
            capsys, str(PATH_FINDING), "--vary", "world.seed=1", "--out", str(fifo), *extra
        )
        assert code == 2
        assert stderr.strip() == f"{fifo}: cannot write it: it exists and is not a regular file"


def test_workers_are_capped_at_the_runs_and_the_cores_with_a_note(tmp_path, capsys):
    cores = default_workers()
    code, stdout, stderr = sweep_in_process(
        capsys,
        str(wander_level(tmp_path)),
        "--vary",
        "wanderer.left_kick.probability=0.2;0.4;0.6",
        "--out",
        str(tmp_path / "r.csv"),
        "--workers",
        "64",
    )
    assert code == 0, stderr
    workers = min(3, cores)
    limits = "3 runs" + (f" and {cores} core{'s' if cores > 1 else ''}")
    assert f"sweep: --workers 64: starting {workers} ({limits})" in stderr
    last = LAST_LINE.match(stdout.strip().splitlines()[-1])
    assert int(last.group(3)) == workers
    # processor seconds over wall seconds: never more runs at once than the workers
    assert float(last.group(5)) <= workers + SPEEDUP_SLACK


@pytest.mark.parametrize("workers", ["-1", "0", "many"])
def test_one_message_gives_the_allowed_number_of_workers(workers, tmp_path):
    out = command(
        "sweep",
        str(PATH_FINDING),
        "--vary",
        "world.seed=1",
        "--out",
        str(tmp_path / "r.csv"),
        "--workers",
        workers,
    )
    assert out.returncode == 2
    assert f"argument --workers: expected a whole number above 0, got '{workers}'" in out.stderr


def test_a_sweep_of_more_runs_than_allowed_is_refused_before_any_run(tmp_path, capsys):
    code, _, stderr = sweep_in_process(
        capsys,
        str(PATH_FINDING),
        "--vary",
        "world.seed=1",
        "--seeds",
        str(MAX_RUNS + 1),
        "--out",
        str(tmp_path / "r.csv"),
    )
    assert code == 2
    assert f"a sweep makes at most {MAX_RUNS:,} runs" in stderr
    assert not (tmp_path / "r.csv").exists()


def test_worker_count_is_what_was_asked_within_the_runs_and_the_cores(capsys):
    assert worker_count(None, 16, 2) == 2 and capsys.readouterr().err == ""
    assert worker_count(None, 1, 8) == 1 and capsys.readouterr().err == ""
    assert worker_count(64, 16, 2) == 2
    assert capsys.readouterr().err == "sweep: --workers 64: starting 2 (16 runs and 2 cores)\n"
    assert worker_count(8, 100, None) == 8  # a cluster's workers are not this machine's cores
