"""Size of a spatial model run before computing it: track length, DOFs, moving window, wall time.

The spatial counterpart of :mod:`fstcheck.estimate`, which calls :func:`spatial_work` for the
conditions :func:`fstcheck.pipeline.resolve_model` gives to the spatial model. Everything is
counted from the case values, without building the track or importing the assembler, numba or
scipy (a refused run must be refused in well under a second):

* track: the rule of :func:`fstcheck.solve.spatial.from_case.track_extent`: the moving window of
  :func:`~fstcheck.solve.spatial.from_case.spatial_window_length` (rear margin of
  :data:`WINDOW_REAR_MARGINS` margins rounded up to whole cells, the car, the front margin
  max(:data:`WINDOW_FRONT_MARGIN`, :data:`WINDOW_FRONT_MARGINS` margins), one cell) where
  :func:`fstcheck.model.use_moving_window` takes it, else the full track
  (:func:`fstcheck.solve.time.required_length`); whole cells either way;
* DOFs: :func:`spatial_track_dofs`, the numbering of
  :func:`fstcheck.track.spatial_assemble.build_spatial_track` (:data:`DOFS_PER_NODE` per node of
  each rail and slab; the shear hinges at the joints and the side isolators add no node), plus
  the 35-DOF car (:data:`VEHICLE_DOFS`); on a viaduct (never a moving window) the slab and girder
  nodes counted over the spans by :func:`viaduct_slab_and_girder_nodes`, five DOFs each too.

The constants copied from the model builders are checked against them, and the track length and
DOFs against the built track, in tests/test_estimate_spatial.py (exact equality).

Wall time: steps x :data:`SECONDS_PER_DOF_STEP` x DOFs plus :data:`SET_UP_SECONDS`, calibrated
on the seed 002 4.8 m case (16 Dec 2026, the team's 2-core Xeon shared with other work, load
about 4-5; ``solver.wall_time_s`` of the runs in docs/spatial-coupled.md, "Speed"); not
calibrated on a viaduct, whose wider band makes a step dearer (the vertical model's: 6 x).
"""
from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Sequence
from dataclasses import dataclass

from fstcheck.model import use_moving_window

__all__ = ["SpatialWork", "spatial_work", "spatial_track_extent", "spatial_track_dofs",
           "viaduct_slab_and_girder_nodes", "VIADUCT_EXACT_CELLS", "GIRDER_ELEMENT_MAX",
           "SECONDS_PER_DOF_STEP", "SET_UP_SECONDS", "VEHICLE_DOFS", "DOFS_PER_NODE",
           "WINDOW_FRONT_MARGIN", "WINDOW_REAR_MARGINS", "WINDOW_FRONT_MARGINS"]

#: wall time per DOF and time step of the coupled spatial solver (s): banded predictor and
#: corrector solves, flexibility columns, contact, recording (docs/spatial-coupled.md, "Speed")
SECONDS_PER_DOF_STEP = 2.0e-7
#: model build, factorisations, static state and kernel load from the cache (s)
SET_UP_SECONDS = 10.0
#: the 35-DOF car of the spatial model (fstcheck.vehicle.spatial)
VEHICLE_DOFS = 35
#: DOFs of a rail or slab node of the spatial track: w, theta, v, psi, phi
#: (fstcheck.track.spatial_assemble.SPATIAL_DOFS)
DOFS_PER_NODE = 5
#: the moving window's front margin (m) at least (fstcheck.solve.spatial.from_case)
WINDOW_FRONT_MARGIN = 60.0
#: rear and front margins of a moving window, in end margins (fstcheck.solve.time.timeline)
WINDOW_REAR_MARGINS = 3.0
WINDOW_FRONT_MARGINS = 2.0
#: longest girder element (m) of a viaduct span (fstcheck.track.assemble.BRIDGE_ELEMENT_MAX)
GIRDER_ELEMENT_MAX = 1.0
#: a viaduct's slab and girder nodes are counted one by one over at most this many cells (spans
#: and slabs do not repeat together); a longer track is scaled from them
VIADUCT_EXACT_CELLS = 500
_TOL = 1e-6  # m, nodes closer than this are one (fstcheck.track.assemble)


@dataclass(frozen=True)
class SpatialWork:
    """Track length (m), DOFs (track + car), moving window used, and the wall time (s) of
    ``steps`` time steps."""

    track_length_m: float
    dofs: int
    moving_window: bool
    wall_time_s: float


def _whole_cells(length: float, cell: float) -> float:
    """``length`` (m) rounded up to whole cells of ``cell`` m (fstcheck.track.model_length)."""
    return int(math.ceil(length / cell)) * cell


def spatial_track_extent(margin: float, car_length: float, lead_in: float, distance: float,
                         cell: float, requested: bool | None, viaduct: bool) -> tuple[float, bool]:
    """(length in m of the spatial track as built, moving window used): end ``margin``,
    ``car_length`` (leading to trailing wheel), ``lead_in``, ``distance`` (m), ``cell`` (m, slab +
    gap or fastener spacing), ``requested`` = ``run.moving_window``; the rule of
    fstcheck.solve.spatial.from_case.track_extent (module docstring), in the same floating-point
    operations. The builder rounds the length it is given up to whole cells once more (the window
    already is), which adds a cell where the division lands just above a whole number."""
    full = margin + margin + car_length + lead_in + distance
    rear = margin + math.ceil((WINDOW_REAR_MARGINS - 1.0) * margin / cell - 1e-9) * cell
    front = max(WINDOW_FRONT_MARGIN, WINDOW_FRONT_MARGINS * margin)
    window = _whole_cells(rear + car_length + front + cell, cell)
    if use_moving_window(requested, viaduct, cell, window, _whole_cells(full, cell)):
        return _whole_cells(window, cell), True
    return _whole_cells(full, cell), False


def spatial_track_dofs(cells: int, rail_nodes_per_cell: int, slab_nodes_per_cell: int) -> int:
    """DOFs of the spatial track of ``cells`` cells: each of the two rails has
    cells x ``rail_nodes_per_cell`` + 1 nodes (the cell boundaries shared), the slabs
    cells x ``slab_nodes_per_cell`` (each slab its own nodes, none on a monolithic bed), every
    node :data:`DOFS_PER_NODE` DOFs (fstcheck.track.spatial_assemble.build_spatial_track)."""
    rail = 2 * (cells * rail_nodes_per_cell + 1)
    return DOFS_PER_NODE * (rail + cells * slab_nodes_per_cell)


def _unique(xs: Sequence[float]) -> list[float]:
    """Sorted ``xs`` without points within 1e-6 m of the previous kept one."""
    out: list[float] = []
    for x in sorted(xs):
        if not out or x - out[-1] > _TOL:
            out.append(x)
    return out


def _subdivided(points: list[float], h_max: float) -> list[float]:
    """``points`` with equally spaced nodes inserted so that no interval exceeds ``h_max`` (m)
    (fstcheck.track.assemble._subdivide)."""
    out = points[:1]
    for a, b in zip(points[:-1], points[1:]):
        n = max(math.ceil((b - a) / h_max - 1e-9), 1)
        out.extend(a + (b - a) * k / n for k in range(1, n + 1))
    return out


def viaduct_slab_and_girder_nodes(cells: int, cell: float, gap: float, slab_points: Sequence[float],
                                  spacing: float, span: float) -> tuple[int, int]:
    """(slab nodes, girder nodes) of a track of ``cells`` cells (``cell`` m, slabs of ``gap`` m
    joints) on viaduct spans of ``span`` m: each slab meshed at ``slab_points`` (m from its start:
    ends, middle, fasteners, isolators) and the span ends inside it, intervals up to ``spacing``
    m; each span at its ends and the slab nodes above, intervals up to
    :data:`GIRDER_ELEMENT_MAX` (fstcheck.track.assemble._add_slabs and _add_viaduct). Counted
    node by node over at most :data:`VIADUCT_EXACT_CELLS` cells, scaled beyond."""
    counted = min(cells, VIADUCT_EXACT_CELLS)
    length = counted * cell
    bounds = [span * j for j in range(int(math.ceil(length / span - 1e-9)) + 1)]
    slab_x: list[float] = []
    for k in range(counted):
        x0 = cell * k + gap / 2
        ends = (bisect_right(bounds, x0 + _TOL), bisect_left(bounds, x0 + slab_points[-1] - _TOL))
        pts = [x0 + p for p in slab_points] + bounds[ends[0]:ends[1]]
        slab_x.extend(_subdivided(_unique(pts), spacing))
    girder = 0
    for a, c in zip(bounds[:-1], bounds[1:]):
        inner = slab_x[bisect_right(slab_x, a + _TOL):bisect_left(slab_x, c - _TOL)]
        girder += len(_subdivided(_unique([a, c, *inner]), GIRDER_ELEMENT_MAX))
    scale = cells / counted if counted else 0.0
    return round(len(slab_x) * scale), round(girder * scale)


def spatial_work(length_m: float, window: bool, cell: float, rail_nodes_per_cell: int,
                 slab_nodes: int, steps: int) -> SpatialWork:
    """The estimated size of one spatial run over ``steps`` time steps on a track of
    ``length_m`` m (:func:`spatial_track_extent`) of cells of ``cell`` m with
    ``rail_nodes_per_cell`` rail nodes per cell and ``slab_nodes`` nodes of slabs and girders in
    all (module docstring)."""
    cells = int(round(length_m / cell))
    dofs = spatial_track_dofs(cells, rail_nodes_per_cell, 0) + DOFS_PER_NODE * slab_nodes + VEHICLE_DOFS
    wall = SET_UP_SECONDS + steps * SECONDS_PER_DOF_STEP * dofs
    return SpatialWork(track_length_m=length_m, dofs=dofs, moving_window=window, wall_time_s=wall)
