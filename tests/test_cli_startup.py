"""Start-up cost of the command line: what `import fstcheck.cli` and a cache-served run load, and
the closed-form Butterworth gain that keeps scipy.signal out of a run."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numba", "scipy", "pint", "matplotlib", "numpy", "fstcheck.solve", "fstcheck.model")


def _modules_after(code: str, env_extra: dict | None = None) -> set[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), **(env_extra or {}))
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys, json\n"
                          "print(json.dumps(sorted(sys.modules)))"],
                         capture_output=True, text=True, env=env, check=True, cwd=ROOT)
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


def test_import_of_the_cli_loads_no_heavy_module():
    """`fstcheck --help` must not wait for numba, scipy, pint, matplotlib or numpy."""
    mods = _modules_after("import fstcheck.cli")
    assert not [m for m in mods if m.split(".")[0] in HEAVY or m.startswith(HEAVY)]


@pytest.mark.parametrize("order,edges", [(4, 20.0), (6, 100.0), (4, (0.4, 40.0)), (2, (0.5, 80.0))])
def test_butterworth_gain_matches_scipy_design(order, edges):
    """Reference: scipy.signal.butter(order, edges, fs=fs, output="sos") evaluated by
    scipy.signal.sosfreqz, |H|^2 on 20 001 lines 0..fs/2 (fs = 2000 Hz). Tolerance 1e-9 on a gain
    in [0, 1] (measured: 1e-13 low pass, 1.7e-10 for the 0.4-40 Hz band pass, whose sos
    evaluation itself rounds at 0.4 Hz)."""
    from scipy import signal as ss

    from fstcheck.assess.signal_tools import butterworth_gain_squared

    fs = 2000.0
    f = np.fft.rfftfreq(40001, 1.0 / fs)
    btype = "lowpass" if np.ndim(edges) == 0 else "bandpass"
    sos = ss.butter(order, edges, btype=btype, fs=fs, output="sos")
    ref = np.abs(ss.sosfreqz(sos, worN=f, fs=fs)[1]) ** 2
    assert np.max(np.abs(butterworth_gain_squared(f, fs, order, edges) - ref)) < 1e-9
    # -6 dB (|H|^2 = 1/2 per pass, 1/4 forward-backward is |H|^4) at the edges: |H|^2 = 0.5
    for e in np.atleast_1d(edges):
        assert butterworth_gain_squared(np.array([e]), fs, order, edges)[0] == pytest.approx(0.5, abs=1e-12)


def test_periodic_hann_equals_scipy_window():
    """The Sperling window np.hanning(n + 1)[:-1] is scipy.signal.get_window("hann", n)
    (periodic Hann, fftbins=True). Tolerance 1e-15 (measured 4e-16)."""
    from scipy import signal as ss

    for n in (7, 8, 1000, 1001):
        assert np.max(np.abs(np.hanning(n + 1)[:-1] - ss.get_window("hann", n))) < 1e-15


@pytest.mark.slow
def test_cache_hit_imports_no_solver(tmp_path):
    """A run served from the result cache checks the keys before anything imports numba, the
    time solver, the track assembly or the model builders (first run computes, second is all
    hits). ``fstcheck.model`` itself is light (its builders import the solver when they run):
    the work estimate uses its moving-window rule; so is ``fstcheck.solve.spatial.work``, the
    estimate's count of the spatial model (two empty package modules above it)."""
    ref = ROOT / "cases" / "seed004-line3-monolithic.toml"
    case = tmp_path / "short.toml"
    case.write_text(f'extends = "{ref.as_posix()}"\nschema = 1\nname = "short"\n'
                    '[run]\ndistance = "10 m"\nlead_in = "5 m"\n')
    env = {"FSTCHECK_CACHE_DIR": str(tmp_path / "cache")}
    code = ("from fstcheck.cli import main\n"
            f"rc = main(['run', {str(case)!r}, '--quiet'])\nassert rc in (0, 1), rc")
    first = _modules_after(code, env)
    assert "numba" in first  # the first run computed
    second = _modules_after(code, env)
    light = {"fstcheck.solve", "fstcheck.solve.spatial", "fstcheck.solve.spatial.work"}  # counting
    assert not [m for m in second if m.split(".")[0] == "numba"
                or m.startswith(("fstcheck.solve", "fstcheck.track", "fstcheck.vehicle",
                                 "fstcheck.contact")) and m not in light]


def test_refusal_imports_no_solver(tmp_path):
    """``run.distance = "4000 km"`` on the seed 002 4.8 m case (its conditions resolve to the
    spatial model) is refused from the case values alone: no numba, no scipy beyond the bare
    package pint probes, no track assembly, vehicle or contact model, no solver, no dask."""
    ref = ROOT / "cases" / "seed002-crh6-fst-4.8m.toml"
    case = tmp_path / "huge.toml"
    case.write_text(f'extends = "{ref.as_posix()}"\nschema = 1\nname = "huge"\n'
                    '[run]\ndistance = "4000 km"\n')
    code = ("from fstcheck.cli import main\n"
            f"rc = main(['run', {str(case)!r}, '--quiet'])\nassert rc == 2, rc")
    mods = _modules_after(code)
    assert "fstcheck.estimate" in mods and "fstcheck.solve.spatial.work" in mods
    heavy = [m for m in mods if m.split(".")[0] in ("numba", "llvmlite", "dask", "matplotlib")
             or m.startswith(("scipy.sparse", "scipy.linalg", "scipy.interpolate", "scipy.fft",
                              "fstcheck.solve.spatial.coupled", "fstcheck.solve.spatial.from_case",
                              "fstcheck.solve.time", "fstcheck.track", "fstcheck.vehicle",
                              "fstcheck.contact"))]
    assert not heavy, heavy
