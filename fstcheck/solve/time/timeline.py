"""Where the train runs in a time-domain passage: start position, lead-in, evaluation zone, track
length and the moving-window geometry (all lengths m along the track).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fstcheck.track.assemble import TrackSystem
from fstcheck.vehicle.vertical import VerticalVehicle

#: Behind and ahead of the train the moving window keeps this many margins. Appending a cell
#: releases the clamp in front; dropping one released, until the rear was held
#: (:func:`anchor_rear`), the rail behind the train (a transient that ran forward along the rail).
#: Largest rail acceleration RMS error, window vs full track, 160 km/h, margin 20 m
#: (tests/test_solver_dynamic.py::test_moving_window_matches_full_track), free rear end: rear
#: 2 x margin -> +0.7 % on the seed 002 FST (4.9 m cells) but +19 % on the seed 001 FST (12 m
#: cells), rear 3 x -> +0.6 % and +3.2 %; held rear end: 2 x -> +0.5 % and +3.4 %, 3 x -> +0.5 %
#: and +3.1 %; front 3 x instead of 2 x changes < 1 %.
WINDOW_REAR_MARGINS = 3.0
WINDOW_FRONT_MARGINS = 2.0
#: Stiffness (N/m, N m/rad) of the springs that clamp a moving window's front rail end.
FRONT_CLAMP_STIFFNESS = 1e12


@dataclass(frozen=True)
class Timeline:
    """Where the train starts and which part of the run is evaluated (all in m along the track)."""

    x_lead0: float  # leading wheel at t = 0
    lead_in: float
    distance: float
    zone: tuple[float, float]  # fixed evaluation points lie in here (passed by the whole train)


def rear_margin(margin: float, window: bool = False, period: float = 0.0) -> float:
    """Track (m) behind the train at the start: ``margin``; for a moving window at least
    WINDOW_REAR_MARGINS x margin, rounded up so that the window's coordinates differ from the
    full track's by whole cells of ``period`` m (the same slabs under the same stretch of rail)."""
    if not window:
        return margin
    extra = (WINDOW_REAR_MARGINS - 1.0) * margin
    if period > 0.0:
        extra = math.ceil(extra / period - 1e-9) * period
    return margin + extra


def required_length(vehicle: VerticalVehicle, lead_in: float, distance: float, margin: float,
                    window: bool = False, period: float = 0.0) -> float:
    """Track length (m) so that the train starts ``margin`` from the start and ends ``margin`` before the end.

    With ``window`` the rear margin is :func:`rear_margin` (the virtual track length).
    """
    return rear_margin(margin, window, period) + margin + vehicle.length + lead_in + distance


def window_length(vehicle: VerticalVehicle, margin: float, period: float) -> float:
    """Length (m) of the moving window: rear margins + train + front margins + one cell of travel."""
    return rear_margin(margin, True, period) + WINDOW_FRONT_MARGINS * margin + vehicle.length + period


def clamp_front(track: TrackSystem, stiffness: float = FRONT_CLAMP_STIFFNESS) -> TrackSystem:
    """A copy of ``track`` with the rail's front end clamped (w and theta; N/m, N m/rad).

    For a moving window: ahead of the train the track is at rest; a clamped front makes the
    appended cell (at rest) join without a kink, where a free end would start a transient at
    every shift. The input is not changed.
    """
    n = track.n_dofs
    d = np.zeros(n)
    d[n - 2:] = stiffness
    return dataclasses.replace(track, K=(track.K + sp.diags(d)).tocsr())


def rear_boundary(K, M, C, cell_dofs: int) -> tuple[dict[str, sp.csr_matrix], np.ndarray,
                                                     np.ndarray, np.ndarray]:
    """The moving window's held rear boundary of a periodic window (vertical and spatial model):
    the first cell keeps the share of K, M and C (sparse (n, n), SI) of the elements that join it
    to the cell behind, with that cell's nodes held at the displacement they had when the cell
    was dropped.

    A free rear end releases, at every shift, the shear force, bending moment (and torque) the
    dropped rail element carried (and the force of a shear hinge between the dropped and the
    next slab); on a rail still vibrating behind the train this starts a free-end transient that
    runs into the window's rear cells, where it passes the fixed rail sensors (seed 002 3.6 m FST
    at 200 km/h: rail vertical acceleration RMS +173 % against the full track in the vertical
    model, +14 % in the spatial one; the slab-joint rail node lies on a cell boundary, so it is
    the free end for a whole cell of travel). The numbering repeats every ``cell_dofs`` DOFs, so
    the missing share is the interior cell's diagonal block minus the first cell's,
    X[P + i, P + j] - X[i, j] (i, j < P = cell_dofs, on the DOFs i, j an element joins to the
    cell behind), and the coupling to the held DOFs j of the
    dropped cell is K_ab = K[P + i, j]; the kernel adds their load b = -K_ab u_held (N, N m) to
    the first cell, set at each shift (the held DOFs at rest: no damping or inertia load). Before
    the first shift u_held = 0.

    Returns (the additions to "K", "M", "C" (n, n), the loaded DOFs i (k,), the held DOFs j
    before a shift (m,), K_ab (k, m) in N/m, N/rad).
    """
    nP = cell_dofs
    n = K.shape[0]
    mats = {name: sp.csr_matrix(X) for name, X in (("K", K), ("M", M), ("C", C))}
    # the first cell's DOFs that an element joins to the cell behind (in K, M or C): the share
    # is taken on them only, so the other rows keep their entries exactly (not the round-off of
    # two assemblies of the same cell)
    crossing = np.flatnonzero(np.any(np.stack([
        np.abs(X[nP:2 * nP, :nP]).sum(axis=1).A1 for X in mats.values()]) != 0.0, axis=0))
    ii, jj = np.meshgrid(crossing, crossing, indexing="ij")
    added = {}
    for name, X in mats.items():
        share = (X[nP + crossing][:, nP + crossing] - X[crossing][:, crossing]).toarray()
        added[name] = sp.csr_matrix((share.ravel(), (ii.ravel(), jj.ravel())), shape=(n, n))
    coupling = mats["K"][nP:2 * nP, :nP].toarray()
    rows = np.flatnonzero(np.any(coupling != 0.0, axis=1))
    cols = np.flatnonzero(np.any(coupling != 0.0, axis=0))
    held_k = np.ascontiguousarray(coupling[np.ix_(rows, cols)])
    return added, rows.astype(np.int64), cols.astype(np.int64), held_k


def anchor_rear(track: TrackSystem) -> tuple[TrackSystem, np.ndarray, np.ndarray, np.ndarray]:
    """A copy of ``track`` (a window of whole cells, SI) with the held rear boundary of
    :func:`rear_boundary`; returns (the anchored track, the loaded DOFs, the held DOFs, K_ab)."""
    if track.n_cells < 3 or not track.periodic:
        raise ValueError("a moving window needs a periodic track of at least 3 cells")
    added, rows, cols, held_k = rear_boundary(track.K, track.M, track.C, track.cell_dofs)
    anchored = {name: (sp.csr_matrix(getattr(track, name)) + added[name]).tocsr()
                for name in ("K", "M", "C")}
    return dataclasses.replace(track, **anchored), rows, cols, held_k


def make_timeline(vehicle: VerticalVehicle, lead_in: float, distance: float, margin: float,
                  window: bool = False, period: float = 0.0) -> Timeline:
    """Start position and evaluation zone: the train starts :func:`rear_margin` from the track
    start; the zone holds the points the whole train passes after the lead-in."""
    x0 = rear_margin(margin, window, period) + vehicle.length
    z0 = x0 + lead_in
    z1 = x0 + lead_in + distance - vehicle.length
    if z1 <= z0:
        mid = x0 + lead_in + distance / 2
        z0 = z1 = mid
    return Timeline(x_lead0=x0, lead_in=lead_in, distance=distance, zone=(z0, z1))


def check_length(track: TrackSystem, tl: Timeline, margin: float, window: bool) -> None:
    """ValueError when the track (or window) cannot hold the run of timeline ``tl``."""
    if window:
        if not track.periodic:
            raise ValueError("moving window needs a periodic track")
        if track.length < tl.x_lead0 + track.period + WINDOW_FRONT_MARGINS * margin - 1e-6:
            raise ValueError("window too short for the train and margins")
    elif track.length < tl.x_lead0 + tl.lead_in + tl.distance + margin - 1e-6:
        raise ValueError("track too short for the timeline")
