"""The coupled spatial model's moving window against the full track: the window's rear boundary.

References: the full-track run of the same case (every indicator); the Euler-Bernoulli (Hermite
cubic) beam element's end-node stiffness 12 EI/l^3, 4 EI/l, 6 EI/l^2 (Przemieniecki (1968),
Theory of Matrix Structural Analysis, ch. 5) for the rail element the window's rear node keeps.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fstcheck.case import load_case
from fstcheck.solve.spatial.coupled_setup import rail_dof_table
from fstcheck.solve.spatial.from_case import build_spatial_model
from fstcheck.solve.time.timeline import rear_boundary
from fstcheck.track import cell_length, track_spec_from_case
from fstcheck.track.spatial_assemble import build_spatial_track
from fstcheck.track.spatial_case import spatial_track_geometry
from spatial_case_fixtures import assert_window_tolerance, window_against_full_track

CASE_36 = Path(__file__).resolve().parents[1] / "cases" / "seed002-crh6-fst-3.6m.toml"
#: the cut-down 200 km/h run: 10 m end margins (window 31.7 m behind the car, 60 m ahead), 20 m
#: lead-in, 100 m evaluated, 2e-4 s (the same in both runs)
CUT_DOWN = {"run.distance": "100 m", "run.lead_in": "20 m", "run.track_margin": "10 m",
            "run.time_step": "2e-4 s"}


def _straight_200(case):
    return next(c for c in case.conditions if c.name == "straight-200")


@pytest.fixture(scope="module")
def window_model():
    case = load_case(CASE_36, overrides={**CUT_DOWN, "run.moving_window": True})
    return case, build_spatial_model(case, _straight_200(case))


def test_rear_node_keeps_the_dropped_rail_element_and_loads_the_held_node():
    """The rails' first node of the window with the additions of ``rear_boundary`` has the K, M
    and C rows of the interior node one cell ahead (the numbering repeats every cell; 1e-14 of
    the largest entry, measured 1.9e-15), except the coupling to the held node, which is
    returned as K_ab; the added stiffness is the Euler-Bernoulli end block of the rail element
    behind the first node, 12 EI/l^3, 4 EI/l and |6 EI/l^2| in w, theta (rel 1e-14; measured
    3.8e-15, 8.9e-16, 2.4e-15)."""
    case = load_case(CASE_36)
    spec = track_spec_from_case(case.track, case.foundation, case.run)
    track = build_spatial_track(spec, 4 * cell_length(spec), spatial_track_geometry(case))
    rail_idx = rail_dof_table(track)
    per_cell = (len(track.rail_x) - 1) // track.n_cells
    added, first, held, coupling = rear_boundary(track.K, track.M, track.C, track.cell_dofs)
    nP = track.cell_dofs
    # only the rail elements cross a cell boundary on this track: the loaded DOFs are the rails'
    # first node, the held ones the last rail node of the cell behind
    assert np.array_equal(first, np.sort(rail_idx[:, 0, :].ravel()))
    assert np.array_equal(held, np.sort(rail_idx[:, per_cell - 1, :].ravel()))
    inner = first + nP
    for name in ("K", "M", "C"):
        X = getattr(track, name).tocsr()
        rows = (X + added[name]).tocsr()[first][:, :2 * nP].toarray()
        ahead = X[inner][:, nP:3 * nP].toarray()
        scale = max(np.abs(ahead).max(), 1.0)
        assert np.abs(rows - ahead[:, :2 * nP]).max() <= 1e-14 * scale, name
        rest = added[name].tocsr()[np.setdiff1d(np.arange(nP), first)]  # no other element
        assert (abs(rest).max() if rest.nnz else 0.0) <= 1e-14 * scale, name  # crosses: round-off
        behind = X[inner][:, :nP].toarray()  # the interior node's coupling behind it:
        others = np.setdiff1d(np.arange(nP), held)  # the held node's only
        assert not np.any(behind[:, others]), name
    assert np.array_equal(coupling, track.K.tocsr()[inner][:, held].toarray())
    EI = spec.rail.EI
    length = track.rail_x[per_cell] - track.rail_x[per_cell - 1]
    left = rail_idx[0, 0, :2]  # left rail (w, theta)
    block = added["K"].tocsr()[left][:, left].toarray()
    assert block[0, 0] == pytest.approx(12 * EI / length ** 3, rel=1e-14)
    assert block[1, 1] == pytest.approx(4 * EI / length, rel=1e-14)
    assert abs(block[0, 1]) == pytest.approx(6 * EI / length ** 2, rel=1e-14)


@pytest.mark.slow
def test_cut_down_seed002_case_on_the_window_matches_the_full_track(window_model):
    """The seed 002 3.6 m case at 200 km/h cut down (:data:`CUT_DOWN`) through run_case with
    run.moving_window true and false. The slab-joint rail sensor sits on a cell boundary and
    spends a whole cell of travel at the window's rear end (asserted from the geometry), where
    a free rear end, released at every shift, made the rail vertical acceleration RMS +191 %
    (1.100 g against 0.378 g; 4.7 g RMS at the free end while the full track has 0.08 g).
    Every indicator agrees: the rails' acceleration RMS within 1 % (measured -0.29 % vertical,
    +0.42 % lateral; the window documents 5 %), the fastener, isolator and foundation force
    (largest dynamic force: its static part is solved on the window's own stiffness) within 1e-4
    (measured -5.7e-5 fastener, 2.9e-8 isolator, -1.5e-7 foundation), every other indicator
    within 1e-5 (measured <= 3.4e-6, the wheel-load reduction rate)."""
    case, model = window_model
    period = model.track.period
    joint = max(s.x for s in model.inputs.sensors if s.key.point == "slab_joint")
    assert joint / period == pytest.approx(round(joint / period), abs=1e-9)
    assert model.inputs.speed * model.inputs.duration > joint + 2 * period
    values, dofs = window_against_full_track(CASE_36, CUT_DOWN, _straight_200)
    assert dofs[True] < dofs[False]
    assert values[True].keys() == values[False].keys()
    assert {"rail_vertical_acceleration_rms", "rail_lateral_acceleration_rms"} <= set(values[True])
    assert_window_tolerance(values)
