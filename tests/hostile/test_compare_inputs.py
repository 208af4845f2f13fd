"""Hostile inputs to the compare command line and API: each is refused at once, naming the parameter.

Every case asserts the exit status (2, a usage error) or the exception type, that the message
names the parameter, and that nothing was computed or written.  A hang is caught by the timeout.
"""
from __future__ import annotations

import os
from pathlib import Path

import pandas as pd
import pytest

from compare.cli import main
from compare.config import RunConfig
from compare.runner import make_figures

pytestmark = pytest.mark.timeout(120)

FAST_ID = "S2"  # a schematic: builds in well under a second


def _output_is_a_file(tmp_path: Path) -> str:
    path = tmp_path / "taken"
    path.write_text("a file, not a directory")
    return str(path)


def _output_below_a_file(tmp_path: Path) -> str:
    return str(Path(_output_is_a_file(tmp_path)) / "sub")


def _output_read_only_filesystem(tmp_path: Path) -> str:
    return "/proc/self"  # a directory no one, root included, may create files in


# argv (``{out}`` is replaced by a fresh directory), words the error must contain
CLI_CASES = {
    "unknown id": (["make", "NoSuchFigure", "--output", "{out}"], ["unknown figure id", "'NoSuchFigure'"]),
    "id in the wrong case": (["make", "s2", "--output", "{out}"], ["unknown figure id", "'s2'"]),
    "empty id": (["make", "", "--output", "{out}"], ["unknown figure id", "''"]),
    "one good, one unknown id": (["make", FAST_ID, "S99", "--output", "{out}"], ["unknown figure id", "'S99'"]),
    "mistyped sub-command": (["mak", "--output", "{out}"], ["unknown figure id", "'mak'"]),
    "jobs zero": (["make", FAST_ID, "--jobs", "0", "--output", "{out}"], ["--jobs", "0"]),
    "jobs negative": (["make", FAST_ID, "--jobs", "-1", "--output", "{out}"], ["--jobs", "-1"]),
    "jobs not a number": (["make", FAST_ID, "--jobs", "x", "--output", "{out}"], ["--jobs", "'x'"]),
    "jobs a fraction": (["make", FAST_ID, "--jobs", "1.5", "--output", "{out}"], ["--jobs", "'1.5'"]),
    "jobs empty": (["make", FAST_ID, "--jobs", "", "--output", "{out}"], ["--jobs"]),
    "jobs missing its value": (["make", FAST_ID, "--output", "{out}", "--jobs"], ["--jobs"]),
    "quick and full": (["make", "--quick", "--full", "--output", "{out}"], ["--full", "--quick"]),
    "tiny and full": (["make", "--tiny", "--full", "--output", "{out}"], ["--full", "--tiny"]),
    "quick and tiny": (["make", "--quick", "--tiny", "--output", "{out}"], ["--tiny", "--quick"]),
    "unknown executor": (["make", FAST_ID, "--executor", "mpi", "--output", "{out}"], ["--executor", "'mpi'"]),
    "executor in capitals": (["make", FAST_ID, "--executor", "PROCESS", "--output", "{out}"],
                             ["--executor", "'PROCESS'"]),
    "empty executor": (["make", FAST_ID, "--executor", "", "--output", "{out}"], ["--executor"]),
    "unknown option": (["make", FAST_ID, "--fast", "--output", "{out}"], ["--fast"]),
    "list with an argument": (["list", FAST_ID], ["unrecognized arguments", FAST_ID]),
    "output missing its value": (["make", FAST_ID, "--output"], ["--output"]),
    "version after make": (["make", "--version"], ["unrecognized arguments", "--version"]),
    "id with a path": (["make", f"../{FAST_ID}", "--output", "{out}"], ["unknown figure id", f"'../{FAST_ID}'"]),
    "id with a NUL byte": (["make", f"{FAST_ID}\0", "--output", "{out}"], ["unknown figure id", f"'{FAST_ID}\\x00'"]),
    "output is a device": (["make", FAST_ID, "--tiny", "--output", "/dev/null"], ["--output /dev/null", "not a writable directory"]),
    "output empty": (["make", FAST_ID, "--tiny", "--output", ""], ["--output", "not a writable directory"]),
    "output with a NUL byte": (["make", FAST_ID, "--tiny", "--output", "{out}/a\0b"],
                               ["--output", "not a writable directory"]),
    "output is a file": (["make", FAST_ID, "--tiny", "--output", _output_is_a_file],
                         ["--output", "not a writable directory"]),
    "output below a file": (["make", FAST_ID, "--tiny", "--output", _output_below_a_file],
                            ["--output", "not a writable directory"]),
    "output on a read-only file system": (["make", FAST_ID, "--tiny", "--output", _output_read_only_filesystem],
                                          ["--output", "not a writable directory"]),
}


def _argv(template, tmp_path: Path) -> list[str]:
    out = tmp_path / "out"
    return [item(tmp_path) if callable(item) else item.replace("{out}", str(out)) for item in template]


@pytest.mark.parametrize("argv, words", CLI_CASES.values(), ids=CLI_CASES.keys())
def test_bad_command_line_exits_2_at_once_naming_the_parameter(argv, words, tmp_path, capsys):
    status = main(_argv(argv, tmp_path))
    err = capsys.readouterr().err
    assert status == 2, err
    for word in words:
        assert word in err, err
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into a directory without write permission")
def test_output_without_write_permission_exits_2(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    assert main(["make", FAST_ID, "--tiny", "--output", str(locked)]) == 2
    assert "--output" in capsys.readouterr().err and not any(locked.iterdir())


# RunConfig(**kwargs): exception type, words the message must contain
CONFIG_CASES = {
    "mode unknown": ({"mode": "huge"}, ValueError, ["mode", "'huge'"]),
    "mode in capitals": ({"mode": "QUICK"}, ValueError, ["mode", "'QUICK'"]),
    "mode None": ({"mode": None}, ValueError, ["mode", "None"]),
    "mode a number": ({"mode": 1}, ValueError, ["mode", "1"]),
    "jobs zero": ({"jobs": 0}, ValueError, ["jobs", "0"]),
    "jobs negative": ({"jobs": -3}, ValueError, ["jobs", "-3"]),
    "jobs a float": ({"jobs": 2.0}, ValueError, ["jobs", "2.0"]),
    "jobs a string": ({"jobs": "2"}, ValueError, ["jobs", "'2'"]),
    "jobs a bool": ({"jobs": True}, ValueError, ["jobs", "True"]),
    "jobs None": ({"jobs": None}, ValueError, ["jobs", "None"]),
    "executor unknown": ({"executor": "mpi"}, ValueError, ["executor", "'mpi'"]),
    "executor None": ({"executor": None}, ValueError, ["executor", "None"]),
    "force a string": ({"force": "yes"}, ValueError, ["force", "'yes'"]),
    "force an int": ({"force": 1}, ValueError, ["force", "1"]),
    "output_dir a number": ({"output_dir": 3}, ValueError, ["output_dir", "3"]),
    "output_dir bytes": ({"output_dir": b"out"}, ValueError, ["output_dir", "b'out'"]),
}


@pytest.mark.parametrize("kwargs, error, words", CONFIG_CASES.values(), ids=CONFIG_CASES.keys())
def test_bad_run_config_raises_naming_the_field(kwargs, error, words):
    with pytest.raises(error) as info:
        RunConfig(**kwargs)
    for word in words:
        assert word in str(info.value)


# make_figures(ids, config, registry): exception type, words the message must contain
API_CASES = {
    "ids a single string": (dict(ids=FAST_ID), TypeError, ["ids", repr(FAST_ID)]),
    "ids holding a number": (dict(ids=[FAST_ID, 3]), ValueError, ["unknown figure id", "3"]),
    "ids a number": (dict(ids=3), TypeError, ["ids", "3"]),
    "config a dict": (dict(ids=[FAST_ID], config={"mode": "tiny"}), TypeError, ["config", "RunConfig"]),
    "config a mode name": (dict(ids=[FAST_ID], config="tiny"), TypeError, ["config", "'tiny'"]),
    "registry a list": (dict(ids=[FAST_ID], registry=[FAST_ID]), TypeError, ["registry", "mapping"]),
    "registry empty": (dict(ids=None, registry={}), ValueError, ["registry", "no figures"]),
}


@pytest.mark.parametrize("kwargs, error, words", API_CASES.values(), ids=API_CASES.keys())
def test_bad_make_figures_arguments_raise_before_any_work(kwargs, error, words, tmp_path):
    kwargs = dict(kwargs)
    kwargs.setdefault("config", RunConfig(mode="tiny", output_dir=tmp_path / "out"))
    with pytest.raises(error) as info:
        make_figures(**kwargs)
    for word in words:
        assert word in str(info.value), str(info.value)
    assert not (tmp_path / "out").exists()


def test_duplicate_ids_are_built_once(tmp_path, capsys):
    assert main(["make", FAST_ID, FAST_ID, "--tiny", "--output", str(tmp_path)]) == 0
    summary = [line for line in capsys.readouterr().out.splitlines() if line.startswith(FAST_ID + " ")]
    assert len(summary) == 1
    assert isinstance(pd.read_csv(tmp_path / "data" / f"{FAST_ID}_elements.csv", comment="#"), pd.DataFrame)
