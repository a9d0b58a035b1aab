"""Guard on the size of the work (fstcheck.estimate): estimates against the built model, the
refusal of a huge run in one line (exit 2) and --force passing the guard."""
from __future__ import annotations

import time
from pathlib import Path

import pytest

from fstcheck.case import load_case
from fstcheck.cli import main
from fstcheck.estimate import MAX_WALL_TIME_S, estimate_case, estimate_condition

ROOT = Path(__file__).resolve().parents[1]
REF = ROOT / "cases" / "seed002-crh6-fst-4.8m.toml"
CASES = sorted((ROOT / "cases").glob("*.toml"))


def _huge(tmp_path: Path, extra: str = "") -> Path:
    p = tmp_path / "huge.toml"
    p.write_text(f'extends = "{REF.as_posix()}"\nschema = 1\nname = "huge"\n'
                 f'[run]\ndistance = "4000 km"\n{extra}')
    return p


@pytest.mark.parametrize("path", CASES, ids=[c.name for c in CASES])
def test_estimate_matches_the_built_model(path):
    """Reference: the model the solver builds (fstcheck.model.build_vertical_model) for the first
    vertical condition of every reference case: time step and steps exact (same rule), track
    length exact (whole cells), DOFs exact (measured: exact on all 12, the seed 000 viaduct's
    girder spans counted node by node; it was -3.1 % when the deck was taken as the slab mesh)."""
    from fstcheck.model import build_vertical_model

    case = load_case(path)
    cond = next((c for c in case.conditions if not c.needs_spatial_model), None)
    if cond is None:
        pytest.skip("no vertical condition")
    est = estimate_condition(case, cond)
    m = build_vertical_model(case, cond)
    dofs = m.track.n_dofs + m.vehicle.n_dofs
    steps = round(case.run.lead_in / (m.speed * m.dt)) + round(case.run.distance / (m.speed * m.dt))
    assert est.time_step_s == pytest.approx(m.dt, rel=1e-12)
    assert est.steps == steps
    assert est.moving_window == m.window
    assert est.track_length_m == pytest.approx(m.track.length, rel=1e-9)
    assert est.dofs == dofs


def test_reference_cases_pass_the_guard():
    """Every shipped case runs without --force (the bound is for slips, not for real designs)."""
    for path in CASES:
        total = sum(e.wall_time_s for e in estimate_case(load_case(path)))
        assert total < MAX_WALL_TIME_S, path.name


def test_huge_distance_is_refused_in_one_line(tmp_path, capsys):
    """run.distance = "4000 km": refused before any model is built, exit 2, one line giving the
    estimate and the key to change; in-process well under a second (the whole process adds the
    interpreter and the case loading)."""
    t0 = time.perf_counter()
    rc = main(["run", str(_huge(tmp_path)), "--quiet"])
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert "huge.toml: run.distance: too large to run" in err and "--force" in err
    assert " h and " in err and "GiB" in err and "DOFs" in err
    assert elapsed < 1.0


def test_huge_sweep_is_refused(tmp_path, capsys):
    rc = main(["sweep", str(_huge(tmp_path)), "--vary", "track.slab.thickness=350mm,450mm", "--quiet"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "too large to run: 10 condition runs" in err  # curves: spatial estimate


def test_small_time_step_names_the_time_step(tmp_path, capsys):
    p = tmp_path / "fine.toml"
    p.write_text(f'extends = "{REF.as_posix()}"\nschema = 1\nname = "fine"\n'
                 '[run]\ndistance = "2 km"\ntime_step = "1 us"\n')
    assert main(["run", str(p), "--quiet"]) == 2
    assert "run.time_step: too large to run" in capsys.readouterr().err


def test_force_passes_the_guard(tmp_path, capsys, monkeypatch):
    """--force goes on to planning (stopped there by a stand-in, so no 4000 km solve runs)."""
    import fstcheck.batch.work as work
    from fstcheck.errors import CaseError

    def stop(*args, **kwargs):
        raise CaseError("planning reached", key="test")

    monkeypatch.setattr(work, "plan_case", stop)
    assert main(["run", str(_huge(tmp_path)), "--quiet", "--force"]) == 2
    err = capsys.readouterr().err
    assert "planning reached" in err and "too large" not in err
