"""Set-up of the coupled spatial solver: the rail DOF table, the contact load matrix G of the
static state, sensor rows and the element-force groups of the evaluation zone (SI units)."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from fstcheck.errors import CaseError
from fstcheck.solve.spatial.coupled_kernel import head_weights
from fstcheck.solve.spatial.coupled_types import TrackSensor
from fstcheck.track.elements import hermite_shape
from fstcheck.track.spatial_system import SIDES, SpatialTrackSystem

#: node DOFs of a rail in the kernel's order
RAIL_NODE_DOFS = ("w", "theta", "v", "psi", "phi")
#: element-force groups: (name, element kind, what one element of the group is (see
#: :func:`group_elements`), direction index in its ElementForces, |max|)
GROUPS = (("fastener_vertical", "fasteners", "element", 0, False),
          ("fastener_lateral", "fasteners", "element", 1, True),
          ("isolator_vertical", "isolators", "half_row", 0, False),
          ("isolator_lateral", "isolators", "half_row", 1, True),
          ("foundation_vertical", "isolators", "half_slab", 0, False))


def rail_dof_table(track: SpatialTrackSystem) -> np.ndarray:
    """(2, rail nodes, 5) int64 global DOFs of (w, theta, v, psi, phi) of the [left, right] rail."""
    return np.stack([np.stack([track.rail_dofs(side)[d] for d in RAIL_NODE_DOFS], axis=1)
                     for side in SIDES]).astype(np.int64)


def rail_element(track: SpatialTrackSystem, x: float) -> int:
    """Rail element holding x (m); ValueError outside the rails."""
    rx = track.rail_x
    if not rx[0] <= x <= rx[-1]:
        raise ValueError(f"x = {x:g} m is off the track model ({rx[0]:g} ... {rx[-1]:g} m)")
    return int(np.clip(np.searchsorted(rx, x, side="right") - 1, 0, len(rx) - 2))


def head_rows(track: SpatialTrackSystem, rail_idx: np.ndarray, side: int, x: float,
              offset: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(DOFs (10,), weights (2, 10)) of the lateral and vertical head displacement (and unit
    head forces) of rail ``side`` (0 left, 1 right) at x (m), ``offset`` (m) beside its centre."""
    e = rail_element(track, x)
    g = np.zeros((2, 10))
    head_weights(track.rail_x, e, x, track.geometry.rail_head_height, offset, np.zeros(4), g)
    dofs = np.array([rail_idx[side, e + m // 5, m % 5] for m in range(10)])
    return dofs, g


def load_matrix(track: SpatialTrackSystem, rail_idx: np.ndarray, xs: np.ndarray,
                offsets: np.ndarray) -> sp.csc_matrix:
    """G (n_dofs, 4 n_w): column 2 j + d the load vector of a unit lateral (d 0) / vertical (1)
    head force of wheel j = 2 w + k at xs[w] (m), offsets[j] (m); G^T u the head displacements."""
    rows, cols, vals = [], [], []
    for j in range(2 * len(xs)):
        dofs, g = head_rows(track, rail_idx, j % 2, float(xs[j // 2]), float(offsets[j]))
        for d in range(2):
            rows.extend(dofs)
            cols.extend([2 * j + d] * 10)
            vals.extend(g[d])
    return sp.csc_matrix((vals, (rows, cols)), shape=(track.n_dofs, 4 * len(xs)))


#: a slab sensor this close (m) to a slab end is at that end (round-off of positions)
_ON_SLAB = 1e-6


def _slab_row(track: SpatialTrackSystem, x: float, direction: str, key: str
              ) -> tuple[np.ndarray, np.ndarray]:
    for xs, dofs in zip(track.slab_x, track.slab_dofs):
        if xs[0] - _ON_SLAB <= x <= xs[-1] + _ON_SLAB:
            e = int(np.clip(np.searchsorted(xs, x, side="right") - 1, 0, len(xs) - 2))
            le = float(xs[e + 1] - xs[e])
            xi = min(max((x - float(xs[e])) / le, 0.0), 1.0)
            if direction == "roll":
                return np.array([dofs["phi"][e], dofs["phi"][e + 1]]), np.array([1 - xi, xi])
            t, r = ("w", "theta") if direction == "vertical" else ("v", "psi")
            return (np.array([dofs[t][e], dofs[r][e], dofs[t][e + 1], dofs[r][e + 1]]),
                    hermite_shape(xi, le))
    raise CaseError(f"slab sensor at x = {x:g} m lies on no slab (a joint gap or off the slabs)",
                    key=key)


def _girder_row(track: SpatialTrackSystem, x: float, direction: str, y: float, key: str
                ) -> tuple[np.ndarray, np.ndarray]:
    try:
        return track.girder_point_row(x, direction, y)
    except ValueError as err:
        raise CaseError(str(err), key=key) from None


def _virtual(track: SpatialTrackSystem, x: float, window: bool) -> tuple[float, int]:
    """(window x, DOF offset) of model x on a moving window: a point beyond the window's second
    cell is represented by its image in the second cell, m cells back, its DOFs m x cell_dofs
    up (the numbering repeats every cell); the kernel subtracts the shifts x cell_dofs."""
    if not window:
        return x, 0
    m = max(0, int(np.floor((x - track.period) / track.period + 1e-9)))
    return x - m * track.period, m * track.cell_dofs


def sensor_rows(track: SpatialTrackSystem, rail_idx: np.ndarray, sensors: tuple[TrackSensor, ...],
                window: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR (ptr, DOFs, weights) of the sensors' displacement (velocity, acceleration) rows: rail
    running surface (head displacement, offset 0; roll: the rail's torsion) or slab centroid;
    on a moving window (``window``) with virtual DOFs (:func:`_virtual`)."""
    ptr, idx, wts = [0], [], []
    for s0 in sensors:
        x, shift = _virtual(track, s0.x, window)
        s = replace(s0, x=x)
        key = str(s.key)
        if s.direction not in ("vertical", "lateral", "roll"):
            raise CaseError(f"unknown sensor direction {s.direction!r}", key=key)
        if s.layer == "rail":
            if s.side not in SIDES:
                raise CaseError(f"a rail sensor needs side left or right, got {s.side!r}", key=key)
            try:
                dofs, g = head_rows(track, rail_idx, SIDES.index(s.side), s.x)
            except ValueError as err:
                raise CaseError(str(err), key=key) from None
            if s.direction == "roll":
                keep = [4, 9]
                dofs, w = dofs[keep], np.array([g[0, 4], g[0, 9]]) / track.geometry.rail_head_height
            else:
                w = g[0] if s.direction == "lateral" else g[1]
        elif s.layer == "slab":
            dofs, w = _slab_row(track, s.x, s.direction, key)
        elif s.layer == "girder":
            dofs, w = _girder_row(track, s.x, s.direction, 0.0, key)
        else:
            raise CaseError(f"unknown sensor layer {s.layer!r}", key=key)
        if s.relative_to_girder:
            y = track.rail_y[s.side] if s.layer == "rail" else 0.0
            below, g = _girder_row(track, s.x, s.direction, y, key)
            dofs, w = np.concatenate([dofs, below]), np.concatenate([w, -g])
        idx.extend(np.asarray(dofs) + shift)
        wts.extend(w)
        ptr.append(len(idx))
    return (np.array(ptr, np.int64), np.array(idx, np.int64), np.array(wts, float))


def _element_images(x: np.ndarray, zone: tuple[float, float], track: SpatialTrackSystem,
                    window: bool) -> list[tuple[float, int, int]]:
    """(model x, element, DOF offset) of the elements in ``zone``: the track's own, or on a
    moving window those of its first cell and the images of its second cell's m cells ahead
    (offset m x cell_dofs), sorted by x."""
    out = []
    P, eps = track.period, 1e-9
    for i, xe in enumerate(x):
        if not window:
            images = [(float(xe), 0)]
        elif xe < P - eps:
            images = [(float(xe), 0)]
        elif xe < 2 * P - eps:
            count = int(np.floor((zone[1] - xe) / P + eps)) + 1
            images = [(float(xe + m * P), m * track.cell_dofs) for m in range(max(count, 0))]
        else:
            images = []
        out.extend((xv, i, shift) for xv, shift in images if zone[0] <= xv <= zone[1])
    return sorted(out)


def _rail_side_weights(y: np.ndarray) -> np.ndarray:
    """(n, 2) share of each element at lateral position ``y`` (m, + right) on the [left, right]
    rail's side of the track centre line: 1 on its side, 1/2 to each for an element on it."""
    left = np.where(y < 0, 1.0, np.where(y > 0, 0.0, 0.5))
    return np.stack([left, 1.0 - left], axis=1)


def _slab_of(track: SpatialTrackSystem, x: np.ndarray) -> np.ndarray:
    """Index of the slab (its node extent, 1e-9 m tolerance) holding each position ``x`` (m)."""
    out = np.full(len(x), -1, np.int64)
    for k, pts in enumerate(track.slab_x):
        out[(pts[0] - 1e-9 <= x) & (x <= pts[-1] + 1e-9)] = k
    if np.any(out < 0):
        raise ValueError("an isolator lies outside every slab")
    return out


def group_elements(track: SpatialTrackSystem, kind: str, unit: str) -> tuple[np.ndarray, sp.csr_matrix]:
    """The elements of a force group as sums of the track's elements of ``kind`` ("fasteners",
    "isolators"): (x of each (m), weights W (n_group, n_elements)), so that the group's forces
    are W times the element forces. ``unit``:

    * "element": each element alone (a fastener of one rail);
    * "half_row": the isolators of one support row (or of one slab end) on one rail's side of the
      track centre line, an isolator on the centre line shared half to each side: the vertical
      model's isolator element (one rail's share of a row, per_row/2 isolators);
    * "half_slab": all isolators of one slab on one rail's side, at the slab centre: the vertical
      model's foundation force (the support force of one rail's share of a slab).

    With the seed 002 layout (two isolators per row at y = -+1.1 m) a half row is one isolator."""
    forces = getattr(track, kind)
    x, n = np.asarray(forces.x, float), len(forces.x)
    if unit == "element":
        return x, sp.identity(n, format="csr")
    share = _rail_side_weights(np.asarray(forces.y, float))
    if unit == "half_row":
        where, xs = np.unique(np.round(x, 9), return_inverse=True)
        group_x = where
    elif unit == "half_slab":
        xs = _slab_of(track, x)
        group_x = np.array([0.5 * (pts[0] + pts[-1]) for pts in track.slab_x])
    else:
        raise ValueError(f"unknown element group unit {unit!r}")
    rows = np.concatenate([2 * xs, 2 * xs + 1])
    cols = np.concatenate([np.arange(n), np.arange(n)])
    W = sp.csr_matrix((share.T.ravel(), (rows, cols)), shape=(2 * len(group_x), n))
    used = np.flatnonzero(np.asarray(abs(W).sum(axis=1)).ravel() > 0)
    return np.repeat(group_x, 2)[used], W[used]


def element_groups(track: SpatialTrackSystem, zone: tuple[float, float], window: bool = False):
    """Element rows of :data:`GROUPS` inside ``zone`` (m, model x), sorted by x: (names, gptr,
    x, ptr, idx, k, c, abs flags) for the kernel's maxima (stiffness and damping rows merged,
    the group's elements by :func:`group_elements`; on a moving window with virtual DOFs,
    :func:`_element_images`)."""
    names, gptr, xs, ptr, idx, kv, cv, flags = [], [0], [], [0], [], [], [], []
    for name, kind, unit, direction, absolute in GROUPS:
        forces = getattr(track, kind)
        if not len(forces.x):
            continue
        group_x, W = group_elements(track, kind, unit)
        images = _element_images(group_x, zone, track, window)
        if not images:
            continue
        nd = len(forces.directions)
        stiffness = sp.csr_matrix(forces.stiffness)[direction::nd]
        damping = sp.csr_matrix(forces.damping)[direction::nd]
        both = sp.csr_matrix(W @ (stiffness.astype(complex) + 1j * damping))
        both.sum_duplicates()
        both.sort_indices()
        for xv, element, shift in images:
            lo, hi = both.indptr[element], both.indptr[element + 1]
            idx.extend(both.indices[lo:hi] + shift)
            kv.extend(both.data[lo:hi].real)
            cv.extend(both.data[lo:hi].imag)
            ptr.append(len(idx))
            xs.append(xv)
        gptr.append(len(xs))
        names.append(name)
        flags.append(1 if absolute else 0)
    return (tuple(names), np.array(gptr, np.int64), np.array(xs, float), np.array(ptr, np.int64),
            np.array(idx, np.int64), np.array(kv, float), np.array(cv, float),
            np.array(flags, np.int64))
