"""The README's example commands run, and its outcome line is what the first one prints."""

import re
import subprocess
import sys

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

README = ROOT / "README.md"


def headless_block() -> str:
    text = README.read_text()
    section = text.split("## Running levels headless", 1)[1]
    return re.search(r"```sh\n(.*?)```", section, flags=re.S).group(1)


def test_the_readme_commands_run_and_print_the_outcome_line_it_shows(tmp_path):
    text = " ".join(README.read_text().split())  # the line may be wrapped in the file
    shown = re.search(r"`run` prints one line \(`([^`]+)`", text).group(1)
    commands = [line.split("#")[0].strip() for line in headless_block().splitlines()]
    commands = [c for c in commands if c.startswith("python main.py ")]
    assert len(commands) >= 2
    (tmp_path / "levels").symlink_to(ROOT / "levels")  # the commands name levels/...
    example = README.read_text().split("```toml\n", 1)[1].split("```", 1)[0]
    (tmp_path / "edits.toml").write_text(example)  # the command file the README shows
    outputs = []
    for command in commands:
        line = command.replace("python main.py", f"{sys.executable} {ROOT / 'main.py'}", 1)
        out = subprocess.run(line, shell=True, cwd=tmp_path, capture_output=True, text=True)
        assert out.returncode in (0, 1), (command, out.stderr)  # 2 is bad input
        outputs.append(out.stdout.strip())
    assert outputs[0] == shown
