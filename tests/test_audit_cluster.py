"""The audit on a local Dask cluster of two workers finds what it finds in one process."""

import pytest

from tests.conftest import DATA
from vehicles.run.cli import main

pytestmark = pytest.mark.slow  # a local Dask cluster: not in the fast subset

pytest.importorskip("distributed", reason='needs the cluster extra (".[cluster]")')

LOOSE = DATA / "audit" / "loose.toml"


def _last_line(capsys, *args):
    assert main(["audit", str(LOOSE), "--tries", "24", "--seed", "2", "--quiet", *args]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    return line.rsplit(" tries_per_s=", 1)[0]  # all but the clock


def test_a_local_cluster_gives_the_audit_of_one_process(capsys):
    here = _last_line(capsys, "--workers", "1")
    assert here.startswith("audit: level=loose tries=24 ")
    assert _last_line(capsys, "--backend", "dask", "--workers", "2") == here
