"""The moving window is the default wherever its accuracy was measured within the documented
tolerance (fstcheck.model.use_moving_window), and a reference case run with the default gives
every indicator of the full-track run."""
from __future__ import annotations

from pathlib import Path

import pytest

from fstcheck.case import load_case
from fstcheck.model import WINDOW_MAX_CELL_M, build_vertical_model, use_moving_window
from fstcheck.pipeline import run_case

ROOT = Path(__file__).resolve().parents[1]
REF = ROOT / "cases" / "seed002-crh6-fst-4.8m.toml"


def test_rule():
    assert use_moving_window(None, False, 4.9, 130.0, 215.0)  # unset, short cells, shorter
    assert not use_moving_window(None, False, 4.9, 130.0, 130.0)  # not shorter: no gain
    assert not use_moving_window(True, False, 4.9, 140.0, 130.0)  # asked, but not shorter
    assert not use_moving_window(None, True, 4.9, 130.0, 215.0)  # viaduct: no periodic cell
    assert not use_moving_window(True, True, 4.9, 130.0, 215.0)
    assert not use_moving_window(False, False, 4.9, 130.0, 215.0)  # asked off
    assert use_moving_window(True, False, 30.6, 170.0, 400.0)  # asked on, long cells
    assert use_moving_window(None, False, WINDOW_MAX_CELL_M, 170.0, 400.0)
    assert not use_moving_window(None, False, 30.6, 170.0, 400.0)  # cells beyond those measured


@pytest.mark.parametrize("stem,window", [("seed002-crh6-fst-4.8m", True),
                                         ("seed000-viaduct-light-fst", False),
                                         ("seed004-steel-spring-fst", False)])
def test_model_chooses_the_window_by_default(stem, window):
    """Unset ``run.moving_window``, 300 m: the seed 002 FST (4.9 m cells) runs a window, the
    viaduct and the seed 004 FST (cells beyond WINDOW_MAX_CELL_M) the full track."""
    case = load_case(ROOT / "cases" / f"{stem}.toml",
                     overrides={"run.moving_window": None, "run.distance": "300 m"})
    assert case.run.moving_window is None
    cond = next(c for c in case.conditions if not c.needs_spatial_model)
    assert build_vertical_model(case, cond).window is window


def test_default_window_gives_the_full_track_indicators():
    """Seed 002 4.8 m, 120 m evaluated, its three straight conditions: the default (a 1578-DOF
    window) against ``run.moving_window = false`` (2506 DOFs). Documented accuracy of the window
    (docs/validation.md): maxima 0.5 %, RMS accelerations 5 %. Measured (held rear end): rail
    acceleration RMS -0.25 %, every other indicator within 1.7e-5 (fastener force); asserted 1 %
    and 1e-4."""
    values, windows = {}, {}
    for w in (None, False):
        case = load_case(REF, overrides={"run.moving_window": w, "run.distance": "120 m",
                                         "run.model": "vertical"})
        conds = [c for c in case.conditions if not c.needs_spatial_model]
        res = run_case(case, conditions=conds)
        windows[w] = {c.solver.extra["moving_window"] for c in res.conditions}
        values[w] = {(c.name, i.id): i.value for c in res.conditions for i in c.indicators
                     if i.value is not None}
    assert windows == {None: {True}, False: {False}}
    assert values[None].keys() == values[False].keys() and len(values[None]) >= 30
    for key, full in values[False].items():
        rel = 1e-2 if key[1].endswith("acceleration_rms") else 1e-4
        assert values[None][key] == pytest.approx(full, rel=rel), key
