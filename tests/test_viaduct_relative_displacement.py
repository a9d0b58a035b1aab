"""On a viaduct the FST displacement indicators are evaluated relative to the deck below
(channels ``deck_rel_<rail|slab>_disp_<point>``): the CJJ/T 191 limits bound the track's own
deformation; the deck's deflection is a bridge check. References: the sensor weights are the
deck element's cubic Hermite shape functions, which reproduce a linear deck field exactly
(tolerance 1e-12 relative, round-off); the assessment takes the relative channel and names the
absolute value in its note."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fstcheck.case import load_case
from fstcheck.model import build_vertical_model, simulate_model
from fstcheck.solve.time.driver import _define_sensors

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "seed000-viaduct-light-fst.toml"
SHORT = {"run.distance": "20 m", "run.lead_in": "10 m"}


def _model():
    case = load_case(CASE, overrides=SHORT)
    cond = next(c for c in case.conditions if not c.needs_spatial_model)
    return case, cond, build_vertical_model(case, cond)


def test_deck_relative_sensor_weights_reproduce_a_linear_deck_field():
    _, _, m = _model()
    tr = m.track
    xc = 0.5 * tr.length
    S, _ = _define_sensors(tr, (xc - 5.0, xc + 5.0))
    # deck: w = a + b x, theta = b; rail and slab: w = c, theta = 0
    a, b, c = 1.3e-3, 2.0e-5, 4.1e-3
    u = np.zeros(tr.n_dofs)
    track_w = np.concatenate([tr.rail_w] + [d for _, d in tr.slab_nodes])
    u[track_w] = c
    for pts, dofs in tr.bridge_nodes:
        u[dofs] = a + b * pts
        u[dofs + 1] = b
    names = [n for n in S.names if n.startswith("deck_rel_")]
    assert sorted(names) == sorted("deck_rel_" + n for n in S.names
                                   if n.startswith(("rail_disp_", "slab_disp_")))
    for name in names:
        i = S.names.index(name)
        idx, cu, _, _ = S.rows[i]
        expected = c - (a + b * S.pos[i])
        assert float(cu @ u[idx]) == pytest.approx(expected, rel=1e-12), name


@pytest.mark.slow
def test_viaduct_displacement_indicator_is_relative_to_the_deck():
    from fstcheck.pipeline import run_case

    case, _, m = _model()
    h = simulate_model(m)
    rel = max(h[n].max() for n in h.channels if n.startswith("deck_rel_rail_disp_"))
    absolute = max(h[n].max() for n in h.channels if n.startswith("rail_disp_"))
    deck = h["bridge_disp_mid_span"].max()
    assert deck > 0.0 and rel < absolute  # the deck deflects under the train
    res = run_case(case)
    cond = next(cr for cr in res.conditions if cr.solver is not None)
    ind = {i.id: i for i in cond.indicators}["rail_vertical_displacement"]
    assert ind.value == pytest.approx(rel * 1e3, rel=1e-6)
    assert "relative to the viaduct deck" in (ind.note or "")
    assert f"{absolute * 1e3:.2f} mm" in ind.note
