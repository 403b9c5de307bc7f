"""The cluster backend: a local Dask cluster of two workers gives the process pool's rows."""

import csv

import pytest

from tests.study_util import wander_level
from vehicles.run.cli import main

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

distributed = pytest.importorskip("distributed", reason='needs the cluster extra (".[cluster]")')

CLUSTER_WORKERS = 2


def rows_without_clock(path):
    with open(path, newline="") as handle:
        return [{k: v for k, v in row.items() if k != "run_s"} for row in csv.DictReader(handle)]


def test_a_local_cluster_gives_the_same_rows_as_the_process_pool(tmp_path, capsys):
    level = str(wander_level(tmp_path))
    plan = [
        "--vary",
        "wanderer.left_kick.probability=0.1;0.5",
        "--vary",
        "wanderer.right_motor.gain=30;90",
        "--seeds",
        "3",
        "--steps",
        "100",
        "--quiet",
    ]
    pool_out, cluster_out = tmp_path / "pool.csv", tmp_path / "cluster.csv"
    assert main(["sweep", level, *plan, "--workers", "2", "--out", str(pool_out)]) == 0
    with distributed.LocalCluster(
        n_workers=CLUSTER_WORKERS, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        code = main(
            [
                "sweep",
                level,
                *plan,
                "--backend",
                "dask",
                "--scheduler",
                cluster.scheduler_address,
                "--out",
                str(cluster_out),
            ]
        )
    assert code == 0, capsys.readouterr().err
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith(f"sweep: runs=12 met=0 workers={CLUSTER_WORKERS} ")
    pool, cluster_rows = rows_without_clock(pool_out), rows_without_clock(cluster_out)
    assert len(pool) == 12
    assert cluster_rows == pool
    assert len({r["path_mean"] for r in pool}) == 12  # values and seeds really change the runs


def test_an_unreachable_scheduler_exits_2_before_any_run(tmp_path, capsys):
    out = tmp_path / "r.csv"
    code = main(
        [
            "sweep",
            str(wander_level(tmp_path)),
            "--vary",
            "world.seed=1",
            "--backend",
            "dask",
            "--scheduler",
            "tcp://127.0.0.1:9",
            "--out",
            str(out),
            "--quiet",
        ]
    )
    assert code == 2
    assert capsys.readouterr().err.startswith("--scheduler: cannot reach the scheduler")
    assert out.read_text().count("\n") == 1  # the header only: no run was made
