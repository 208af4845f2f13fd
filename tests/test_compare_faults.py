"""Faults during ``python -m compare make``: signals, failed writes, a tampered or planted cache.

* A make killed with SIGTERM or SIGINT once it has started work leaves no process behind (its
  workers, their own pools and the multiprocessing resource tracker are found by an environment
  marker and by session id in ``/proc``), no half-written file, and a rerun completes with files
  byte-identical to an uninterrupted run.
* A write that fails half-way leaves the previous file intact (CSV, PNG/PDF, gallery, cache).
* A cache entry with a flipped byte, the wrong structure, or a pickle planted at its path is
  recomputed with a one-line note; the pickle never runs.
"""
from __future__ import annotations

import errno
import io
import json
import logging
import multiprocessing
import os
import pickle
import re
import signal
import subprocess
import sys
import time
import uuid
import zipfile
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

import persson
from compare.cache import DataCache, parameter_hash, read_csv_header, write_data_csv
from compare.cli import main
from compare.config import RunConfig
from compare.pool import Interrupted, process_pool, remove_temporaries, terminate_on_signals
from compare.runner import make_figures
from compare.style import save_figure

ROOT = Path(__file__).resolve().parents[1]
SIGNAL_IDS = ["S2", "S3b", "Eeff"]  # S2 is done in a second; S3b opens a pool of its own


# --- processes --------------------------------------------------------------------------------

def _processes_marked(marker: str, session: int) -> list[tuple[int, str]]:
    """Live processes whose environment holds ``marker`` or that belong to session ``session``."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            stat = (entry / "stat").read_text()
            fields = stat[stat.rindex(")") + 2:].split()
            if fields[0] == "Z":  # a zombie has exited; only its entry waits to be reaped
                continue
            environ = (entry / "environ").read_bytes()
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except (OSError, ValueError):
            continue  # exited while we looked
        if marker.encode() in environ or int(fields[3]) == session:
            found.append((int(entry.name), cmdline.strip()))
    return found


def _start_make(output: Path, marker: str, log: Path) -> subprocess.Popen:
    """Start a make in its own session; its output goes to ``log`` (a pipe would stay open as long
    as any worker lives, so waiting on it would hang on exactly the fault under test)."""
    env = {**os.environ, "COMPARE_FAULT_MARKER": marker, "MPLBACKEND": "Agg"}
    with log.open("w") as handle:
        return subprocess.Popen([sys.executable, "-m", "compare", "make", *SIGNAL_IDS, "--tiny", "--jobs", "2",
                                 "--output", str(output)], cwd=ROOT, env=env, start_new_session=True,
                                stdout=handle, stderr=subprocess.STDOUT)


def _wait_until_started(process: subprocess.Popen, output: Path, timeout: float = 120.0) -> None:
    """Return once the first figure's CSV exists (the pool is then busy with the longer ones)."""
    deadline = time.monotonic() + timeout
    while not any((output / "data").glob("S2_*.csv")):
        assert process.poll() is None, "make ended before it started work"
        assert time.monotonic() < deadline, "make did not start work"
        time.sleep(0.05)


def _wait_for_no_processes(marker: str, session: int, timeout: float) -> list[tuple[int, str]]:
    deadline = time.monotonic() + timeout
    while (left := _processes_marked(marker, session)) and time.monotonic() < deadline:
        time.sleep(0.1)
    return left


def _kill_leftovers(left: list[tuple[int, str]]) -> None:
    for pid, _ in left:  # only the processes this test started
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


_TIMING_LINES = re.compile(rb"^(# compute_seconds: .*|- Computed: .*)\n", re.MULTILINE)
"""The lines that record a wall time (CSV headers, gallery): they differ between two identical runs."""


def _files(root: Path) -> dict[str, bytes]:
    """Every output file below ``root`` by relative path, the cache excluded, without its wall-time lines
    and with ``root`` itself (named in the gallery's commands) written as ``OUT``."""
    return {str(p.relative_to(root)): _TIMING_LINES.sub(b"", p.read_bytes()).replace(str(root).encode(), b"OUT")
            for p in sorted(root.rglob("*")) if p.is_file() and ".cache" not in p.relative_to(root).parts}


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict[str, bytes]:
    """The files of an uninterrupted make of :data:`SIGNAL_IDS`."""
    output = tmp_path_factory.mktemp("reference")
    log = output.parent / "reference.log"
    process = _start_make(output, uuid.uuid4().hex, log)
    assert process.wait(timeout=170) == 0, log.read_text()
    return _files(output)


@pytest.mark.timeout(180)
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT, signal.SIGKILL], ids=lambda s: s.name)
def test_a_signal_stops_make_with_no_process_left_and_a_rerun_resumes(signum, tmp_path, reference):
    """SIGTERM/SIGINT: the parent stops its pool and exits 128 + signum.  SIGKILL (no clean-up in
    the parent possible): the workers notice their parent has gone and exit by themselves."""
    output = tmp_path / "out"
    marker = uuid.uuid4().hex
    log = tmp_path / "make.log"
    process = _start_make(output, marker, log)
    _wait_until_started(process, output)
    assert len(_processes_marked(marker, process.pid)) >= 3  # the parent, two workers (and more)
    os.kill(process.pid, signum)  # the parent alone, as `kill PID` does
    try:
        status = process.wait(timeout=30)
    except subprocess.TimeoutExpired:
        status = None
    left = _wait_for_no_processes(marker, process.pid, timeout=10.0)
    _kill_leftovers(left)
    assert not left, f"processes left behind after {signum.name}: {left}"
    written = _files(output)
    if signum == signal.SIGKILL:
        assert status == -signal.SIGKILL
        written = {name: content for name, content in written.items() if not name.endswith(".tmp")}
    else:
        assert status == 128 + signum, (status, log.read_text())
        assert "interrupted" in log.read_text()
        assert not [name for name in written if name.endswith(".tmp")]
    for name, content in written.items():  # whatever was written is complete
        assert content == reference[name], f"{name} differs from the uninterrupted run"
    rerun = subprocess.run([sys.executable, "-m", "compare", "make", *SIGNAL_IDS, "--tiny", "--jobs", "2",
                            "--output", str(output)], cwd=ROOT, capture_output=True, text=True, timeout=170,
                           env={**os.environ, "MPLBACKEND": "Agg"})
    assert rerun.returncode == 0, rerun.stderr
    assert _files(output) == reference  # temporaries of killed workers swept, every file as uninterrupted


# --- the cache --------------------------------------------------------------------------------

class _CountingFigure:
    """A contract-following figure that counts how often its data are computed."""

    FIGURE_ID = "Count"
    TITLE = "counting test figure"
    CAPTION = "y = x^2 on three points"

    def __init__(self) -> None:
        self.computed = 0

    def compute(self, config):
        self.computed += 1
        points = pd.DataFrame({"x": [0.0, 1.0, 2.0], "y": [0.1, 1.0 / 3.0, 4.0], "label": ["a", "b", "c"]})
        points.attrs["units"] = "x: m, y: Pa"
        return {"points": points}

    def plot(self, data, config):
        fig = Figure()
        fig.subplots().plot(data["points"].x, data["points"].y)
        return fig


def _build(tmp_path: Path, figure: _CountingFigure) -> str:
    report = make_figures(None, RunConfig(mode="tiny", output_dir=tmp_path), registry={"Count": figure})
    assert report.ok, report.failed
    return report.outcomes[0].status


def _entry(tmp_path: Path) -> Path:
    (entry,) = (tmp_path / ".cache" / "Count").glob("*.npz")
    return entry


def _rezip(path: Path, change) -> None:
    """Rewrite the archive at ``path`` with ``change(members)`` applied (a valid zip, the hash unchanged)."""
    with zipfile.ZipFile(path) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    change(members)
    with zipfile.ZipFile(path, "w") as archive:
        for name, content in members.items():
            archive.writestr(name, content)


class _Payload:
    """Unpickling this runs ``Path(target).touch()``: the proof that a pickle was executed."""

    def __init__(self, target: Path) -> None:
        self.target = target

    def __reduce__(self):
        return (Path.touch, (self.target,))


def _tamper_flip_a_byte(path: Path) -> None:
    content = bytearray(path.read_bytes())
    content[len(content) // 2] ^= 0x01
    path.write_bytes(bytes(content))


def _tamper_change_a_value(path: Path) -> None:
    def change(members):
        name = next(n for n in members if n.endswith(".npy"))
        array = np.lib.format.read_array(io.BytesIO(members[name]))
        buffer = io.BytesIO()
        np.lib.format.write_array(buffer, array * 2.0)
        members[name] = buffer.getvalue()
    _rezip(path, change)


def _tamper_drop_a_column(path: Path) -> None:
    _rezip(path, lambda members: members.pop(next(n for n in members if n.endswith(".json") and n != "manifest.json")))


def _tamper_truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[:100])


def _tamper_empty(path: Path) -> None:
    path.write_bytes(b"")


def _tamper_plant_a_pickle(path: Path) -> None:
    path.write_bytes(pickle.dumps(_Payload(path.parent / "pwned")))


def _tamper_plant_a_pickle_in_a_zip(path: Path) -> None:
    _rezip(path, lambda members: members.update({"manifest.json": pickle.dumps(_Payload(path.parent / "pwned"))}))


def _tamper_another_key(path: Path) -> None:
    def change(members):
        manifest = json.loads(members["manifest.json"])
        manifest["key"] = "0" * 64
        members["manifest.json"] = json.dumps(manifest).encode()
    _rezip(path, change)


TAMPERING = {"flipped byte": _tamper_flip_a_byte, "changed value": _tamper_change_a_value,
             "dropped column": _tamper_drop_a_column, "truncated": _tamper_truncate, "empty": _tamper_empty,
             "planted pickle": _tamper_plant_a_pickle, "pickle inside a zip": _tamper_plant_a_pickle_in_a_zip,
             "entry of another key": _tamper_another_key}


@pytest.mark.parametrize("tamper", TAMPERING.values(), ids=TAMPERING.keys())
def test_a_tampered_cache_entry_is_recomputed_with_a_note_and_never_executed(tamper, tmp_path, caplog):
    figure = _CountingFigure()
    assert _build(tmp_path, figure) == "computed"
    csv = tmp_path / "data" / "Count_points.csv"
    good_csv, entry = csv.read_bytes(), _entry(tmp_path)
    tamper(entry)
    with caplog.at_level(logging.WARNING, logger="compare.cache"):
        assert _build(tmp_path, figure) == "computed" and figure.computed == 2
    notes = [r.getMessage() for r in caplog.records if r.name == "compare.cache"]
    assert len(notes) == 1 and str(entry) in notes[0] and "recomputing" in notes[0], notes
    assert "\n" not in notes[0]
    assert not (entry.parent / "pwned").exists()
    assert csv.read_bytes() == good_csv
    assert _build(tmp_path, figure) == "cached" and figure.computed == 2  # the entry was renewed


def test_an_old_pickle_cache_is_never_read(tmp_path):
    figure = _CountingFigure()
    key = parameter_hash("Count", "tiny", persson.__version__, {})
    old = tmp_path / ".cache" / "Count" / f"{key}.pkl"
    old.parent.mkdir(parents=True)
    old.write_bytes(pickle.dumps(_Payload(tmp_path / "pwned")))
    assert _build(tmp_path, figure) == "computed"
    assert not (tmp_path / "pwned").exists()


def test_cached_data_of_another_structure_are_recomputed_once(tmp_path, caplog):
    figure = _CountingFigure()
    key = parameter_hash("Count", "tiny", persson.__version__, {})
    DataCache(tmp_path / ".cache").store("Count", key, {"other": pd.DataFrame({"z": [1.0]})})
    with caplog.at_level(logging.WARNING, logger="compare.runner"):
        assert _build(tmp_path, figure) == "computed" and figure.computed == 1
    assert any("did not draw" in r.getMessage() and "recomputing" in r.getMessage() for r in caplog.records)
    assert sorted(p.name for p in (tmp_path / "data").iterdir()) == ["Count_other.csv", "Count_points.csv"]
    assert _build(tmp_path, figure) == "cached" and figure.computed == 1


def test_cache_entries_are_deterministic_and_exact(tmp_path):
    values = np.array([0.1 + 0.2, 1.0 / 3.0, 1e-300, -np.pi, np.nan, np.inf])
    data = {"t": pd.DataFrame({"f": values, "i": np.arange(6), "b": [True, False] * 3,
                               "s": ["a", "b,c", "", "é", None, "x"],
                               "mixed": [np.nan, True, False, 1.5, np.nan, True]})}
    data["t"].attrs["units"] = "f: Pa"
    cache = DataCache(tmp_path)
    first = cache.store("F", "k", data).read_bytes()
    assert cache.store("F", "k", data).read_bytes() == first
    back = cache.load("F", "k")
    pd.testing.assert_frame_equal(back["t"], data["t"], check_exact=True)
    assert back["t"].attrs == {"units": "f: Pa"}
    assert b"pickle" not in first


@pytest.mark.parametrize("frame, words", [
    (pd.DataFrame({"when": pd.to_datetime(["2020-01-01"])}), ["'when'", "dtype"]),
    (pd.DataFrame({"obj": [object()]}), ["'obj'", "object"]),
    (pd.DataFrame({"x": [1.0]}, index=[5]), ["RangeIndex"]),
    (pd.DataFrame({1: [1.0]}), ["column names"]),
], ids=["datetime", "opaque object", "index", "integer column name"])
def test_cache_refuses_what_it_cannot_store_exactly(frame, words, tmp_path):
    with pytest.raises(TypeError) as info:
        DataCache(tmp_path).store("F", "k", {"t": frame})
    assert all(word in str(info.value) for word in words), str(info.value)
    assert not any(tmp_path.rglob("*.npz"))


# --- writes that fail half-way ----------------------------------------------------------------

def _fail_half_way(first_bytes):
    """A replacement for a writer method: write ``first_bytes`` to its file, then raise OSError."""
    def write_then_fail(self, target, *args, **kwargs):
        if isinstance(target, (str, os.PathLike)):  # a writer that opens the final path itself
            Path(target).write_bytes(first_bytes)
        else:
            target.write(first_bytes if "b" in getattr(target, "mode", "b") else first_bytes.decode())
        raise OSError(28, "No space left on device (simulated)")
    return write_then_fail


def test_a_failed_csv_write_keeps_the_previous_file(tmp_path, monkeypatch):
    path = tmp_path / "t.csv"
    frame = pd.DataFrame({"x": [1.0, 2.0]})
    write_data_csv(frame, path, {"figure": "F"})
    good = path.read_bytes()
    monkeypatch.setattr(pd.DataFrame, "to_csv", _fail_half_way(b"x\n1."))
    with pytest.raises(OSError, match="No space"):
        write_data_csv(frame * 3, path, {"figure": "F"})
    assert path.read_bytes() == good
    assert [p.name for p in tmp_path.iterdir()] == ["t.csv"]


@pytest.mark.parametrize("suffix", [".png", ".pdf"])
def test_a_failed_figure_save_keeps_the_previous_file(suffix, tmp_path, monkeypatch):
    fig = Figure()
    fig.subplots().plot([0, 1], [0, 1])
    png, pdf = save_figure(fig, tmp_path / "fig")
    good = {p: p.read_bytes() for p in (png, pdf)}
    real_savefig = Figure.savefig

    def savefig(self, target, *args, **kwargs):
        if kwargs.get("format") == suffix[1:]:
            return _fail_half_way(b"%PDF-1.4 trunc" if suffix == ".pdf" else b"\x89PNG\r\n")(self, target)
        return real_savefig(self, target, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    with pytest.raises(OSError, match="No space"):
        save_figure(fig, tmp_path / "fig")
    assert {p: p.read_bytes() for p in (png, pdf)} == good
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig.pdf", "fig.png"]


def test_a_failed_cache_store_keeps_the_previous_entry(tmp_path, monkeypatch):
    cache = DataCache(tmp_path)
    data = {"a": pd.DataFrame({"x": [1.0]}), "b": pd.DataFrame({"y": [2.0]})}
    good = cache.store("F", "k", data).read_bytes()
    real_writestr = zipfile.ZipFile.writestr
    calls = []

    def writestr(self, info, content, *args, **kwargs):
        calls.append(info)
        if len(calls) == 2:  # the manifest and one member are in the file already
            raise OSError(27, "File too large (simulated)")
        return real_writestr(self, info, content, *args, **kwargs)

    monkeypatch.setattr(zipfile.ZipFile, "writestr", writestr)
    with pytest.raises(OSError, match="too large"):
        cache.store("F", "k", {name: frame * 2 for name, frame in data.items()})
    assert cache.path("F", "k").read_bytes() == good
    assert [p.name for p in (tmp_path / "F").iterdir()] == ["k.npz"]


_GALLERY_UNDER_A_FILE_SIZE_LIMIT = """
import resource, signal, sys
from pathlib import Path
from compare.gallery import GALLERY_TITLE, write_gallery
out = Path(sys.argv[1])
(out / "README.md").write_text(GALLERY_TITLE + "\\n\\nthe previous one\\n")
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # an over-limit write then fails with EFBIG
resource.setrlimit(resource.RLIMIT_FSIZE, (1000, resource.RLIM_INFINITY))
try:
    write_gallery(out)
except OSError as exc:
    print("failed:", exc.errno)
"""


def test_a_gallery_write_over_the_file_size_limit_keeps_the_previous_gallery(tmp_path):
    result = subprocess.run([sys.executable, "-c", _GALLERY_UNDER_A_FILE_SIZE_LIMIT, str(tmp_path)],
                            cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert result.stdout.strip() == f"failed: {errno.EFBIG}", result.stderr
    assert (tmp_path / "README.md").read_text() == "# Figure gallery\n\nthe previous one\n"
    assert [p.name for p in tmp_path.iterdir()] == ["README.md"]


# --- the pool on its own ----------------------------------------------------------------------

def _running(pid: int) -> bool:
    """Whether process ``pid`` still runs (exists and is not a zombie), from /proc."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def _sleep(seconds: float) -> float:
    time.sleep(seconds)
    return seconds


@pytest.mark.timeout(60)
def test_an_error_in_a_process_pool_block_terminates_the_workers_instead_of_waiting(tmp_path):
    start = time.monotonic()
    with pytest.raises(RuntimeError, match="stop"):
        with process_pool(2) as pool:
            futures = [pool.submit(_sleep, 30.0) for _ in range(4)]
            futures[0].running() or time.sleep(0.5)
            workers = multiprocessing.active_children()
            raise RuntimeError("stop")
    assert time.monotonic() - start < 20.0  # not the 60 s the queued sleeps would take
    # dead as the kernel sees them (gone or a zombie awaiting its reaper); multiprocessing's own
    # is_alive() can lag while the executor's manager thread reaps the same children
    assert workers and not [p.pid for p in workers if _running(p.pid)]
    # queued futures are cancelled at once; running ones fail (BrokenProcessPool) once noticed
    deadline = time.monotonic() + 10.0
    while not all(f.done() for f in futures) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert all(f.cancelled() or isinstance(f.exception(), BrokenProcessPool) for f in futures)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=lambda s: s.name)
def test_terminate_on_signals_raises_interrupted_and_restores_the_handlers(signum):
    previous = signal.getsignal(signum)
    with pytest.raises(Interrupted) as info:
        with terminate_on_signals():
            os.kill(os.getpid(), signum)
            time.sleep(5.0)  # the handler interrupts this
    assert info.value.signum == signum and isinstance(info.value, KeyboardInterrupt)
    assert signal.getsignal(signum) is previous


def test_remove_temporaries_removes_only_atomic_write_leftovers(tmp_path):
    import tempfile

    descriptor, leftover = tempfile.mkstemp(dir=tmp_path, prefix=".S2.png.", suffix=".tmp")  # as atomic_write names it
    os.close(descriptor)
    names = ["S2.png", "notes.tmp", ".hidden", ".notes.tmp", ".swp.tmp", ".a.b.tmp"]  # a user's files stay
    for name in names:
        (tmp_path / name).write_text("x")
    remove_temporaries([tmp_path])
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)


@pytest.mark.timeout(120)
def test_a_second_make_of_another_mode_is_refused_while_the_first_runs(tmp_path, capsys):
    output = tmp_path / "out"
    log = tmp_path / "first.log"
    first = _start_make(output, uuid.uuid4().hex, log)  # tiny, --jobs 2
    try:
        _wait_until_started(first, output)
        assert f"process {first.pid}, mode tiny" in (output / ".cache" / "make.lock").read_text()
        assert main(["make", "S2", "--quick", "--output", str(output)]) == 2
        err = capsys.readouterr().err
        assert f"error: --output {output}: another make (process {first.pid}, mode tiny)" in err
        assert first.wait(timeout=100) == 0, log.read_text()
    finally:
        if first.poll() is None:
            first.kill()
    assert {read_csv_header(path)["mode"] for path in (output / "data").glob("*.csv")} == {"tiny"}
