"""The vertical model's moving window keeps its rear cell joined to the cell it dropped
(fstcheck.solve.time.timeline.anchor_rear): the first cell carries the dropped elements' share
of K, M and C, their far nodes held where they were when the cell was dropped. Before, the rear
rail end was free and rang at every shift; the slab-joint rail point lies on a cell boundary, so
it was the free end for a whole cell of travel."""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from fstcheck.case import load_case
from fstcheck.model import build_vertical_model
from fstcheck.pipeline import run_case
from fstcheck.solve.time import make_timeline
from fstcheck.solve.time.timeline import anchor_rear
from fstcheck.track import build_track
from solver_fixtures import CHN60, steel_spring_fst

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "seed002-crh6-fst-3.6m.toml"
JOINT_K, JOINT_C = 2.0e9, 1.0e4  # a shear hinge between slabs (N/m, N s/m), to test the slab layer


def _window():
    spec = dataclasses.replace(steel_spring_fst(length=3.6), joint_stiffness=JOINT_K,
                               joint_damping=JOINT_C)
    return build_track(spec, 30.0)


def test_first_cell_rows_equal_the_interior_cell_rows():
    """Every K, M, C row of the anchored first cell equals the row of the same DOF one cell
    ahead (the numbering repeats every cell), and the held coupling is the interior cell's
    coupling to the cell behind it; exact up to the rounding of one addition (1e-12 of the
    largest entry)."""
    track = _window()
    anchored, rows, cols, held_k = anchor_rear(track)
    nP, n = track.cell_dofs, track.n_dofs
    for name in ("K", "M", "C"):
        X, A = getattr(track, name).toarray(), getattr(anchored, name).toarray()
        tol = 1e-12 * np.abs(X).max()
        np.testing.assert_allclose(A[:nP, :n - nP], X[nP:2 * nP, nP:], rtol=0, atol=tol)
        np.testing.assert_array_equal(A[nP:, :], X[nP:, :])  # the rest of the window unchanged
    coupling = track.K.toarray()[nP:2 * nP, :nP]
    full = np.zeros_like(coupling)
    full[np.ix_(rows, cols)] = held_k
    np.testing.assert_array_equal(full, coupling)


def test_rear_rail_node_against_the_euler_bernoulli_element():
    """The rail's first node gains the end block of the dropped Euler-Bernoulli element of
    length l (Przemieniecki 1968 §5.6: EI/l^3 [[12, -6l], [-6l, 4l^2]] in K, m l/420 [[156,
    -22l], [-22l, 4l^2]] in M), the held node's coupling is EI/l^3 [[-12, -6l], [6l, 2l^2]]; the
    first slab node gains the shear hinge k_j and is pulled by -k_j u of the dropped slab's last
    node. Tolerance 1e-12 relative (closed forms against the assembled sums)."""
    track = _window()
    anchored, rows, cols, held_k = anchor_rear(track)
    epc = (len(track.rail_x) - 1) // track.n_cells
    l = track.rail_x[epc] - track.rail_x[epc - 1]
    EI, m = CHN60.EI, CHN60.mass_per_length
    rail = [int(track.rail_w[0]), int(track.rail_w[0]) + 1]
    dK = (anchored.K - track.K).toarray()[np.ix_(rail, rail)]
    dM = (anchored.M - track.M).toarray()[np.ix_(rail, rail)]
    c = EI / l ** 3
    np.testing.assert_allclose(dK, c * np.array([[12, -6 * l], [-6 * l, 4 * l * l]]), rtol=1e-12)
    np.testing.assert_allclose(dM, m * l / 420 * np.array([[156, -22 * l], [-22 * l, 4 * l * l]]),
                               rtol=1e-12)
    held = [int(track.rail_w[epc - 1]), int(track.rail_w[epc - 1]) + 1]
    k_ab = held_k[np.ix_([list(rows).index(d) for d in rail], [list(cols).index(d) for d in held])]
    np.testing.assert_allclose(k_ab, c * np.array([[-12, -6 * l], [6 * l, 2 * l * l]]), rtol=1e-12)
    first_slab, last_slab = int(track.slab_nodes[0][1][0]), int(track.slab_nodes[0][1][-1])
    assert (anchored.K - track.K)[first_slab, first_slab] == pytest.approx(JOINT_K, rel=1e-12)
    assert (anchored.C - track.C)[first_slab, first_slab] == pytest.approx(JOINT_C, rel=1e-12)
    i, j = list(rows).index(first_slab), list(cols).index(last_slab)
    assert held_k[i, j] == pytest.approx(-JOINT_K, rel=1e-12)
    # nothing else couples the cells: the rail node's two DOFs and the hinge
    assert sorted(cols) == sorted(held + [last_slab])


@pytest.mark.parametrize("integrator", ["zhai", "newmark"])
def test_window_rear_past_the_slab_joint_gives_the_full_track_indicators(integrator):
    """Seed 002 3.6 m FST, straight-200 (200 km/h), vertical model, 170 m evaluated, both
    vehicle integrators: the window's rear passes the slab-joint rail sensor (asserted) and every
    indicator equals the full track's: rail acceleration RMS within 1 % (measured -0.083 % with
    either; +101 % before the rear was held, the free end ringing at the joint sensor), the
    others within 5e-6 (measured 5.3e-7 at most, the fastener force; the window's documented
    accuracy is 1e-4)."""
    values = {}
    for window in (True, False):
        case = load_case(CASE, overrides={"run.moving_window": window, "run.model": "vertical",
                                          "run.distance": "170 m", "run.integrator": integrator})
        conds = [c for c in case.conditions if c.name == "straight-200"]
        if window:
            m = build_vertical_model(case, conds[0])
            P = m.track.period
            tl = make_timeline(m.vehicle, m.lead_in, m.distance, m.margin, True, P)
            # the window shifts each time the leading wheel has advanced one cell
            origin_end = P * math.floor((m.lead_in + m.distance) / P + 1e-9)
            joint = P * math.ceil(0.5 * (tl.zone[0] + tl.zone[1]) / P)  # slab joint at the centre
            assert m.window and origin_end >= joint + P  # the joint node was the first node, then dropped
        res = run_case(case, conditions=conds)
        assert res.conditions[0].solver.extra["moving_window"] is window
        values[window] = {i.id: i.value for c in res.conditions for i in c.indicators
                          if i.value is not None}
    assert values[True].keys() == values[False].keys() and len(values[True]) >= 10
    for key, full in values[False].items():
        rel = 1e-2 if key == "rail_vertical_acceleration_rms" else 5e-6
        assert values[True][key] == pytest.approx(full, rel=rel), key
