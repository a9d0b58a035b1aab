"""The program's end without the interpreter's teardown (fstcheck.cli.fast_exit): same exit
codes, output and files as the normal exit, ``atexit`` handlers run, and the normal exit wherever
another thread or a child process is alive."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from fstcheck.cli.fast_exit import can_exit_now

ROOT = Path(__file__).resolve().parents[1]
REF = ROOT / "cases" / "seed004-line3-monolithic.toml"


def _program(args: list[str], tmp_path: Path, debug: bool = False) -> subprocess.CompletedProcess:
    """``python -m fstcheck.cli ARGS``; ``debug``: FSTCHECK_DEBUG=1, i.e. the normal exit."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), FSTCHECK_CACHE_DIR=str(tmp_path / "cache"))
    env.pop("FSTCHECK_DEBUG", None)
    if debug:
        env["FSTCHECK_DEBUG"] = "1"
    return subprocess.run([sys.executable, "-m", "fstcheck.cli", *args], capture_output=True,
                          text=True, env=env, cwd=tmp_path)


def test_refusal_and_validate_end_as_the_normal_exit(tmp_path):
    """Exit code, stdout and stderr of a refused run (exit 2) and of ``validate`` (a long table
    on a pipe) are those of the normal exit, byte for byte."""
    huge = tmp_path / "huge.toml"
    huge.write_text(f'extends = "{(ROOT / "cases" / "seed002-crh6-fst-4.8m.toml").as_posix()}"\n'
                    'schema = 1\nname = "huge"\n[run]\ndistance = "4000 km"\n')
    for args in (["run", str(huge), "--quiet"], ["validate", str(REF)]):
        fast, normal = _program(args, tmp_path), _program(args, tmp_path, debug=True)
        assert (fast.returncode, fast.stdout, fast.stderr) == (
            normal.returncode, normal.stdout, normal.stderr)
    assert fast.returncode == 0 and len(fast.stdout.splitlines()) > 20


@pytest.mark.slow
def test_run_writes_the_same_tables_and_files(tmp_path):
    """A short computed run (seed 004 monolithic, 10 m): the same exit code and tables as the
    normal exit, and a complete JSON file."""
    case = tmp_path / "short.toml"
    case.write_text(f'extends = "{REF.as_posix()}"\nschema = 1\nname = "short"\n'
                    '[run]\ndistance = "10 m"\nlead_in = "5 m"\n')
    runs = []
    for debug in (False, True):
        out = tmp_path / f"out-{debug}.json"
        runs.append((_program(["run", str(case), "--no-cache", "--json", str(out)], tmp_path,
                              debug), out))
    (fast, fast_json), (normal, normal_json) = runs
    assert fast.returncode == normal.returncode and fast.returncode in (0, 1)
    assert fast.stdout.splitlines()[-1] == normal.stdout.splitlines()[-1]  # the verdict line

    def indicators(path: Path) -> list:
        doc = json.loads(path.read_text())  # complete: it parses
        return [(c["name"], i["id"], i["value"], i["passed"]) for c in doc["conditions"]
                for i in c["indicators"]]

    assert indicators(fast_json) == indicators(normal_json)


def test_atexit_handlers_run_before_the_end(tmp_path):
    """A handler registered with ``atexit`` (as multiprocessing, tempfile and coverage do) runs,
    and the exit code is the command's."""
    mark = tmp_path / "handler-ran"
    code = ("import atexit, sys\n"
            f"atexit.register(lambda: open({str(mark)!r}, 'w').write('x'))\n"
            "sys.argv = ['fstcheck', '--version']\n"
            "from fstcheck.cli import main\n"
            "sys.exit(main() + 5)\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("FSTCHECK_DEBUG", None)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert proc.returncode == 0  # ended inside main(), with the command's code (0), not 5
    assert proc.stdout.startswith("fstcheck ") and mark.read_text() == "x"


def test_no_fast_end_while_another_thread_runs(monkeypatch):
    """With a second thread alive (a progress drain, a Dask client) the normal exit waits for
    it; under FSTCHECK_DEBUG too."""
    monkeypatch.delenv("FSTCHECK_DEBUG", raising=False)
    import multiprocessing

    if threading.active_count() == 1 and not multiprocessing.active_children():
        assert can_exit_now()
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait)
    worker.start()
    try:
        assert not can_exit_now()
    finally:
        stop.set()
        worker.join()
    monkeypatch.setenv("FSTCHECK_DEBUG", "1")
    assert not can_exit_now()
