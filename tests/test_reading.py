"""The guarded loader: any bytes end in a document or in one clear InputError, quickly."""

import gc
import os
import subprocess
import sys
import time

import pytest

from tests.conftest import DATA, ROOT
from vehicles.errors import InputError
from vehicles.level.io import load_level, parse_level
from vehicles.level.schema import MAX_OBJECTS
from vehicles.network.files import load_network
from vehicles.network.nodes import NODE_TYPES
from vehicles.reading import (
    MAX_DEPTH,
    MAX_FILE_BYTES,
    MAX_MAGNITUDE,
    MAX_VALUES,
    load_json,
    parse_json,
    parse_toml,
)

MINIMAL = (DATA / "good_minimal.toml").read_text()


def refused(text, source="bad.toml"):
    with pytest.raises(InputError) as caught:
        parse_level(text, source)
    return caught.value


@pytest.mark.parametrize("opening, closing", [("[", "]"), ("{ a = ", " }")])
def test_nesting_too_deep_for_the_parser_is_one_problem(opening, closing):
    depth = 100_000
    error = refused(MINIMAL + f"\ndeep = {opening * depth}1{closing * depth}\n")
    assert error.render() == "bad.toml: nested too deeply to read (at most 24 levels)"


def test_nesting_deeper_than_the_limit_names_where():
    depth = MAX_DEPTH + 2
    error = refused(
        MINIMAL.replace("version = 1", f"version = 1\ndeep = {'[' * depth}{']' * depth}")
    )
    assert error.problems[0].path[:1] == ("deep",)
    assert f"nested more than {MAX_DEPTH} deep" in error.problems[0].message


def test_integers_too_long_to_convert_or_too_big_are_refused():
    long_int = refused(MINIMAL.replace("mass = 1.0", "mass = " + "9" * 5000))
    assert long_int.render() == "bad.toml: a number has too many digits to read"
    big = refused(MINIMAL.replace("mass = 1.0", "mass = " + "9" * 400))
    assert big.problems[0].path == ("blueprints", "seeker", "mass")
    assert f"at most {MAX_MAGNITUDE:g}" in big.problems[0].message


@pytest.mark.parametrize(
    "box, expected",
    [("[1e-300, 1e-300]", "at least 1e-09"), ("[1e300, 1e300]", "at most 1e+09")],
)
def test_shapes_too_small_or_too_large_to_measure_are_refused(box, expected):
    error = refused(MINIMAL.replace("box = [40, 40]", f"box = {box}"))
    assert error.problems[0].path == ("obstacles", 0, "shape", "box", 0)
    assert expected in error.problems[0].message


def test_control_characters_are_refused_and_never_printed_raw():
    text = MINIMAL.replace('name = "minimal"', 'name = "clear\\u001b[2J"\n"new\\nline" = 1')
    error = refused(text)
    rendered = error.render()
    assert "\x1b" not in rendered
    lines = rendered.splitlines()
    assert sorted(lines) == [
        "bad.toml: key 'new\\nline': control character \\n is not allowed",
        "bad.toml: name: control character \\x1b is not allowed",
    ]


def test_a_file_name_with_control_characters_is_printed_escaped(tmp_path):
    path = tmp_path / "odd\x1bname.toml"
    path.write_text("not toml [")
    with pytest.raises(InputError) as caught:
        load_level(path)
    assert "\x1b" not in caught.value.render() and "\\x1b" in caught.value.render()


def test_cr_only_line_endings_are_refused_crlf_is_fine(tmp_path):
    crlf = tmp_path / "crlf.toml"
    crlf.write_bytes(MINIMAL.replace("\n", "\r\n").encode())
    assert load_level(crlf).name == "minimal"
    cr = tmp_path / "cr.toml"
    cr.write_bytes(MINIMAL.replace("\n", "\r").encode())
    with pytest.raises(InputError, match="line 1: a carriage return without a line feed"):
        load_level(cr)


def test_a_file_over_the_size_limit_is_refused_before_it_is_parsed(tmp_path):
    path = tmp_path / "big.toml"
    path.write_bytes(MINIMAL.encode() + b"#" * MAX_FILE_BYTES)
    with pytest.raises(InputError, match=f"at most {MAX_FILE_BYTES:,} are read"):
        load_level(path)


def test_too_many_values_are_refused():
    values = ", ".join(["0"] * (MAX_VALUES + 1))
    with pytest.raises(InputError, match=f"more than {MAX_VALUES:,} values"):
        parse_toml(f"xs = [{values}]", "many.toml")


def test_more_objects_than_the_limit_are_refused_with_the_path():
    rocks = "".join(
        f'[[obstacles]]\nname = "r{i}"\nshape = {{ circle = 1 }}\nposition = [5, 5]\n'
        for i in range(MAX_OBJECTS + 1)
    )
    error = refused(MINIMAL.replace("[[obstacles]]", rocks + "[[obstacles]]", 1))
    assert error.problems[0].path == ("obstacles",)
    assert f"at most {MAX_OBJECTS}" in error.problems[0].message


def test_json_refuses_nan_infinity_and_deep_nesting(tmp_path):
    with pytest.raises(InputError, match="not valid JSON"):
        parse_json('{"x": NaN}', "t.json")
    with pytest.raises(InputError, match="nested too deeply"):
        parse_json("[" * 100_000 + "]" * 100_000, "t.json")
    path = tmp_path / "ok.json"
    path.write_text('{"steps": [1, 2.5]}')
    assert load_json(path) == {"steps": [1, 2.5]}


def test_network_files_go_through_the_same_guard(tmp_path):
    path = tmp_path / "net.toml"
    path.write_text('format = "vehicles-network"\nversion = 1\nnodes = ' + "[" * 5000 + "]" * 5000)
    with pytest.raises(InputError, match="nested too deeply"):
        load_network(path, ["eye"], ["motor"], NODE_TYPES)


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_special_files_are_refused_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    files = [str(fifo), str(tmp_path)] + (["/dev/zero"] if os.path.exists("/dev/zero") else [])
    start = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "main.py", "check", *files],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert time.perf_counter() - start < 60
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert lines[0] == f"{fifo}: not a regular file (a pipe)"
    assert lines[1] == f"{tmp_path}: not a regular file (a folder)"
    assert lines[2:] in ([], ["/dev/zero: not a regular file (a character device)"])
    assert "Traceback" not in out.stderr


DEEP_IN_THE_PARSER = 200  # Python frames on the stack: far more than the test's own


def test_no_garbage_collection_runs_inside_the_parser():
    """A collection deep in the parser's recursion runs pymunk's finalizers with no stack left
    for their callbacks and crashed the fuzz script (a segmentation fault): none may run there,
    and the collector is back on afterwards."""
    collections = []

    def count(phase, info):
        frame, depth = sys._getframe(), 0
        while frame is not None:
            frame, depth = frame.f_back, depth + 1
        if phase == "start" and depth > DEEP_IN_THE_PARSER:
            collections.append(depth)

    depth = 100_000
    text = "deep = " + "[" * depth + "]" * depth
    threshold = gc.get_threshold()
    gc.callbacks.append(count)
    gc.set_threshold(1)  # a collection at nearly every allocation, were the collector on
    try:
        with pytest.raises(InputError, match="nested"):
            parse_toml(text, "deep")
    finally:
        gc.callbacks.remove(count)
        gc.set_threshold(*threshold)
    assert collections == []
    assert gc.isenabled()
