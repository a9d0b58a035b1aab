"""Evaluation points of a time-domain run: which linear combinations of the track state are
recorded (rail, slab, deck-relative and viaduct points, element forces), at absolute positions
that a moving window maps to its own DOFs, and their packing for the kernel (SensorArrays)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from fstcheck.results import ChannelKey
from fstcheck.solve.time.structs import SensorArrays
from fstcheck.track.assemble import TrackSystem
from fstcheck.track.elements import hermite_shape

class _Sensors:
    """Linear combinations of track u, v, a recorded at every step (CSR-like arrays)."""

    def __init__(self, n: int):
        self.n = n
        self.names: list[str] = []
        self.units: list[str] = []
        self.pos: list[float | None] = []
        self.rows: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        self.keys: list[ChannelKey] = []

    def add(self, name, unit, pos, idx, cu=None, cv=None, ca=None, key: ChannelKey | None = None):
        """Sensor ``name`` (unit, position m or None) = sum cu u + cv v + ca a over DOFs idx."""
        idx = np.atleast_1d(np.asarray(idx, np.int64))
        z = np.zeros(len(idx))
        self.names.append(name)
        self.units.append(unit)
        self.pos.append(pos)
        self.keys.append(key)
        self.rows.append((idx, z + (0 if cu is None else np.asarray(cu, float)),
                          z + (0 if cv is None else np.asarray(cv, float)),
                          z + (0 if ca is None else np.asarray(ca, float))))

    def arrays(self):
        """(ptr, idx, cu, cv, ca) CSR-like arrays of all sensors."""
        ptr = np.zeros(len(self.rows) + 1, np.int64)
        for i, r in enumerate(self.rows):
            ptr[i + 1] = ptr[i] + len(r[0])
        def cat(k: int) -> np.ndarray:
            return np.concatenate([r[k] for r in self.rows]) if self.rows else np.zeros(0)

        return ptr, cat(0).astype(np.int64), cat(1), cat(2), cat(3)


class _VirtualTrack:
    """Maps absolute positions to DOFs of the (possibly moving-window) track model.

    On a periodic track (identical cells, ``TrackSystem.periodic``) a point in cell k is the
    translate of the same point in a reference cell c of the model, with DOF index + (k - c) *
    cell_dofs ("virtual" DOF numbering, valid for any k). The kernel subtracts the window shift.
    On a non-periodic track (viaduct) points must lie in the model and DOFs are the model's.
    """

    def __init__(self, track: TrackSystem):
        self.t = track
        self.periodic = track.periodic
        self.c = max(min(track.n_cells // 2, track.n_cells - 2), 0) if self.periodic else 0
        self.nP = track.cell_dofs if self.periodic else 0

    def split(self, x: float) -> tuple[int, float]:
        """(cell shift dk, position in the model) of absolute x."""
        if not self.periodic:
            return 0, x
        dk = int(np.floor(x / self.t.period + 1e-9)) - self.c
        return dk, x - dk * self.t.period

    def rail_dof(self, x: float) -> tuple[int, float]:
        dk, xr = self.split(x)
        node = self.t.rail_node_near(xr)
        return int(self.t.rail_w[node]) + dk * self.nP, float(self.t.rail_x[node]) + dk * self.t.period

    def slab_index(self, x: float) -> tuple[int, int]:
        """(model slab index, dk) of the slab whose cell holds x."""
        dk, xr = self.split(x)
        centres = self.t.slabs.mean(axis=1)
        return int(np.argmin(np.abs(centres - xr))), dk

    def elements(self, es, zone: tuple[float, float], xc: float) -> "_Springs":
        """The elements of set ``es`` in ``zone`` (virtual DOFs), in the order: cell shift, then
        element of the reference cell; a zone shorter than an element pitch gives the element
        nearest the centre xc."""
        if not len(es.x):
            return _Springs.empty()
        ex = np.asarray(es.x, float)
        top, bottom = np.asarray(es.top, np.int64), np.asarray(es.bottom, np.int64)
        k, c = np.asarray(es.k, float), np.asarray(es.c, float)
        if self.periodic:
            P = self.t.period
            ref = np.flatnonzero((self.c * P - 1e-9 <= ex) & (ex < (self.c + 1) * P - 1e-9))
            k0 = int(np.floor(zone[0] / P)) - self.c
            k1 = int(np.floor(zone[1] / P)) - self.c
            dk = np.repeat(np.arange(k0, k1 + 1, dtype=np.int64), len(ref))
            i = np.tile(ref, max(k1 - k0 + 1, 0))
            x = ex[i] + dk * P
            if zone[0] != zone[1]:
                inside = (zone[0] - 1e-9 <= x) & (x <= zone[1] + 1e-9)
                dk, i, x = dk[inside], i[inside], x[inside]
        else:
            i = np.flatnonzero((zone[0] - 1e-9 <= ex) & (ex <= zone[1] + 1e-9))
            dk = np.zeros(len(i), np.int64)
            x = ex[i]
        if not len(i):  # zone shorter than an element pitch: take the one nearest the centre
            d0, xr = self.split(xc)
            i = np.array([int(np.argmin(np.abs(ex - xr)))])
            dk = np.array([d0], np.int64)
            x = ex[i] + d0 * self.t.period * self.periodic
        b = bottom[i]
        return _Springs(x, top[i] + dk * self.nP, np.where(b >= 0, b + dk * self.nP, -1), k[i], c[i])


@dataclass(frozen=True)
class _Springs:
    """Spring-dampers between DOFs ``top`` and ``bottom`` (-1: ground), flat arrays: positions
    x (m), stiffness k (N/m), damping c (N s/m)."""

    x: np.ndarray
    top: np.ndarray
    bottom: np.ndarray
    k: np.ndarray
    c: np.ndarray

    @staticmethod
    def empty() -> "_Springs":
        z = np.zeros(0)
        return _Springs(z, z.astype(np.int64), z.astype(np.int64), z, z)

    def group(self, kind: str) -> "ElementGroup":
        """Their forces (N) k (u_top - u_bottom) + c (v_top - v_bottom) as an element group."""
        grounded = self.bottom < 0
        n = np.where(grounded, 1, 2)
        ptr = np.r_[0, np.cumsum(n)].astype(np.int64)
        second = ptr[:-1][~grounded] + 1
        idx = np.empty(ptr[-1], np.int64)
        cu = np.empty(ptr[-1])
        cv = np.empty(ptr[-1])
        idx[ptr[:-1]], cu[ptr[:-1]], cv[ptr[:-1]] = self.top, self.k, self.c
        idx[second] = self.bottom[~grounded]
        cu[second] = -self.k[~grounded]
        cv[second] = -self.c[~grounded]
        return ElementGroup(kind, self.x, ptr, idx, cu, cv)


@dataclass(frozen=True)
class ElementGroup:
    """The elements of one group (fastener, isolator, bearing, foundation) in the evaluation
    zone as flat arrays, one entry per element (no object per element: a 40 km zone holds
    over 100 000 of them). Element e's force (N) is the sum of cu u + cv v over the virtual
    DOFs idx[ptr[e]:ptr[e + 1]] (see :class:`_VirtualTrack`); x[e] its absolute position (m).
    Its channel name is ``<kind>_force_<e + name_base>``."""

    kind: str
    x: np.ndarray
    ptr: np.ndarray
    idx: np.ndarray
    cu: np.ndarray
    cv: np.ndarray
    name_base: int = 0

    def __len__(self) -> int:
        return len(self.x)

    def name(self, e: int) -> str:
        return f"{self.kind}_force_{e + self.name_base}"


def _deck_below(track: TrackSystem, x: float) -> tuple[list[int], list[float]]:
    """DOFs and Hermite weights of the viaduct deck's displacement at x (m, model position)."""
    for pts, dofs in track.bridge_nodes:
        if pts[0] - 1e-9 <= x <= pts[-1] + 1e-9:
            e = int(np.clip(np.searchsorted(pts, x) - 1, 0, len(pts) - 2))
            h = float(pts[e + 1] - pts[e])
            N = hermite_shape((x - pts[e]) / h, h)
            return [int(dofs[e]), int(dofs[e]) + 1, int(dofs[e + 1]), int(dofs[e + 1]) + 1], N.tolist()
    raise ValueError(f"no viaduct span under x = {x:.3f} m")


#: ``ChannelKey.point`` of the one element of each group recorded in full: the element nearest
#: the centre of the evaluation zone (its group's other elements enter only the group maximum).
ELEMENT_NEAR_CENTRE = "near_zone_centre"


def _point_positions(track: TrackSystem, V: "_VirtualTrack", xc: float):
    """Absolute positions of the rail points (support, mid-span, mid-slab, slab joint) nearest
    the zone centre xc, and (model slab index, cell shift) of the slab there (None: no slabs)."""
    dk, xr = V.split(xc)
    fx = track.fasteners.x
    i_f = min(int(np.argmin(np.abs(fx - xr))), len(fx) - 2)
    off = dk * track.period if V.periodic else 0.0
    points = {"support": fx[i_f] + off, "mid_span": 0.5 * (fx[i_f] + fx[i_f + 1]) + off}
    if not len(track.slabs):
        return points, None
    slab, dks = V.slab_index(xc)
    slab = min(slab, len(track.slabs) - 2)
    offs = dks * track.period if V.periodic else 0.0
    points["mid_slab"] = track.slabs[slab].mean() + offs
    points["slab_joint"] = 0.5 * (track.slabs[slab, 1] + track.slabs[slab + 1, 0]) + offs
    return points, (slab, dks)


def _displacement_sensors(S: "_Sensors", V: "_VirtualTrack", track: TrackSystem, points: dict,
                          slab) -> dict[str, tuple[int, float, ChannelKey]]:
    """Rail and slab displacement/acceleration sensors; returns the displacement points
    (name -> DOF, x in the model, key of its deck-relative channel)."""
    rel_points: dict[str, tuple[int, float, ChannelKey]] = {}
    for name, x in points.items():
        d, xn = V.rail_dof(x)
        S.add(f"rail_disp_{name}", "m", xn, [d], cu=[1.0], key=ChannelKey("rail_disp", point=name))
        S.add(f"rail_acc_{name}", "m/s^2", xn, [d], ca=[1.0], key=ChannelKey("rail_acc", point=name))
        rel_points[f"rail_disp_{name}"] = (d, xn, ChannelKey("deck_rel_rail_disp", point=name))
    if slab is None:
        return rel_points
    k, dks = slab
    offs = dks * track.period if V.periodic else 0.0
    for name, x in (("mid_slab", track.slabs[k].mean()), ("slab_end", track.slabs[k, 1])):
        xs, ds = track.slab_nodes[k]
        i = int(np.argmin(np.abs(xs - x)))  # the slab node nearest x
        d = int(ds[i]) + dks * V.nP
        S.add(f"slab_disp_{name}", "m", float(x + offs), [d], cu=[1.0],
              key=ChannelKey("slab_disp", point=name))
        rel_points[f"slab_disp_{name}"] = (d, float(xs[i]), ChannelKey("deck_rel_slab_disp", point=name))
        S.add(f"slab_acc_{name}", "m/s^2", float(x + offs), [d], ca=[1.0],
              key=ChannelKey("slab_acc", point=name))
    return rel_points


def _viaduct_sensors(S: "_Sensors", track: TrackSystem, rel_points: dict, xc: float) -> None:
    """FST deformation on a viaduct: rail and slab relative to the deck below (the absolute
    displacement includes the deck's own deflection, a bridge check, not a track check), and the
    deck at mid-span of the span nearest xc."""
    for name, (d, xn, key) in rel_points.items():
        bd, bc = _deck_below(track, xn)
        S.add(f"deck_rel_{name}", "m", xn, [d] + bd, cu=[1.0] + [-c for c in bc], key=key)
    spans = [(pts[0], pts[-1]) for pts, _ in track.bridge_nodes]
    ib = int(np.argmin([abs(0.5 * (a + b) - xc) for a, b in spans]))
    pts, dofs = track.bridge_nodes[ib]
    j = int(np.argmin(np.abs(pts - 0.5 * (pts[0] + pts[-1]))))
    S.add("bridge_disp_mid_span", "m", float(pts[j]), [dofs[j]], cu=[1.0],
          key=ChannelKey("bridge_disp", point="mid_span"))
    S.add("bridge_acc_mid_span", "m/s^2", float(pts[j]), [dofs[j]], ca=[1.0],
          key=ChannelKey("bridge_acc", point="mid_span"))


def _support_row(track: TrackSystem, k_s: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(DOFs, cu, cv) of the total support force (N) of model slab k_s (its K-row and C-row)."""
    row = track.support_rows[k_s]
    rk = row.getrow(0).tocoo()
    rc = row.getrow(1).tocoo()
    idx = np.union1d(rk.col, rc.col)
    cu = np.zeros(len(idx))
    cv = np.zeros(len(idx))
    cu[np.searchsorted(idx, rk.col)] = rk.data
    cv[np.searchsorted(idx, rc.col)] = rc.data
    return idx.astype(np.int64), cu, cv


def _foundation_group(V: "_VirtualTrack", track: TrackSystem, zone: tuple[float, float],
                      slab: tuple[int, int]) -> ElementGroup:
    """Total support force (N) of each slab in the zone (``slab``: the slab at the zone centre,
    (model index, cell shift), taken when none lies in the zone)."""
    P = track.period
    k_s0, dks = slab
    if V.periodic:
        k0 = int(np.floor(zone[0] / P)) - V.c
        k1 = int(np.floor(zone[1] / P)) - V.c
        cand = [(V.c, d) for d in range(k0, k1 + 1)] or [(k_s0, dks)]
    else:
        cand = [(k, 0) for k in range(len(track.slabs))
                if zone[0] <= track.slabs[k].mean() <= zone[1]] or [(k_s0, 0)]
    rows = {k_s: _support_row(track, k_s) for k_s in {k for k, _ in cand}}
    centre = {k_s: float(track.slabs[k_s].mean()) for k_s in rows}
    x = np.array([centre[k_s] + (d * P if V.periodic else 0.0) for k_s, d in cand])
    ptr = np.r_[0, np.cumsum([len(rows[k_s][0]) for k_s, _ in cand])].astype(np.int64)
    idx = np.concatenate([rows[k_s][0] + d * V.nP for k_s, d in cand])
    cu = np.concatenate([rows[k_s][1] for k_s, _ in cand])
    cv = np.concatenate([rows[k_s][2] for k_s, _ in cand])
    return ElementGroup("foundation", x, ptr, idx, cu, cv, name_base=1)


def define_sensors(track: TrackSystem, zone: tuple[float, float]
                   ) -> tuple["_Sensors", dict[str, ElementGroup]]:
    """Evaluation points (:class:`_Sensors`) and the non-empty element groups (fastener,
    isolator, foundation, bearing) at absolute positions (see :class:`_VirtualTrack`); zone =
    evaluation zone (m)."""
    S = _Sensors(track.n_dofs)
    V = _VirtualTrack(track)
    xc = 0.5 * (zone[0] + zone[1])
    points, slab = _point_positions(track, V, xc)
    rel_points = _displacement_sensors(S, V, track, points, slab)
    if track.bridge_nodes:
        _viaduct_sensors(S, track, rel_points, xc)
    groups = {kind: V.elements(es, zone, xc).group(kind)
              for kind, es in (("fastener", track.fasteners), ("isolator", track.isolators))}
    if slab is not None:
        groups["foundation"] = _foundation_group(V, track, zone, slab)
    groups["bearing"] = V.elements(track.bearings, zone, xc).group("bearing")
    return S, {kind: g for kind, g in groups.items() if len(g)}


_define_sensors = define_sensors


class KeptSensor(NamedTuple):
    """A sensor recorded in full: channel name, unit, position (m or None), key."""

    name: str
    unit: str
    position: float | None
    key: ChannelKey | None


def pack_sensors(S: "_Sensors", groups: dict[str, ElementGroup], zone: tuple[float, float],
                 reach: float, track: TrackSystem) -> tuple[SensorArrays, list[KeptSensor]]:
    """Kernel arrays of the sensors: the points of ``S`` (numbered first) and the element groups
    (numbered after them, in the order of ``groups``). Element groups record only their largest
    force per step (plus one full history each, the element nearest the zone centre); the points
    record full histories. Returns (arrays, the fully recorded sensors in record order)."""
    xc = 0.5 * (zone[0] + zone[1])
    ptr, idx, cu, cv, ca = S.arrays()
    parts = [(ptr[1:], idx, cu, cv, ca)]
    kept = [KeptSensor(*item) for item in zip(S.names, S.units, S.pos, S.keys)]
    kept_ids = list(range(len(kept)))
    g_sens, g_pos = [], []  # the elements of each group, sorted by position (the kernel scans a window)
    first, n_entries = len(kept), int(ptr[-1])
    for kind, g in groups.items():
        e = int(np.argmin(np.abs(g.x - xc)))
        kept.append(KeptSensor(g.name(e), "N", float(g.x[e]),
                               ChannelKey(f"{kind}_force", point=ELEMENT_NEAR_CENTRE)))
        kept_ids.append(first + e)
        order = np.argsort(g.x, kind="stable")
        g_sens.append(first + order)
        g_pos.append(g.x[order])
        parts.append((g.ptr[1:] + n_entries, g.idx, g.cu, g.cv, np.zeros(len(g.idx))))
        first += len(g)
        n_entries += int(g.ptr[-1])
    row = -np.ones(first, np.int64)
    row[kept_ids] = np.arange(len(kept_ids))
    cat = [np.concatenate([p[j] for p in parts]) for j in range(5)]
    g_ptr = np.cumsum([0] + [len(g) for g in groups.values()]).astype(np.int64)
    if track.slab_nodes:
        sn_x = np.concatenate([x for x, _ in track.slab_nodes]).astype(float)
        sn_w = np.concatenate([d for _, d in track.slab_nodes]).astype(np.int64)
        sn_same = np.concatenate([np.r_[np.ones(len(x) - 1, np.int64), 0] for x, _ in track.slab_nodes])
    else:
        sn_x, sn_w, sn_same = np.zeros(0), np.zeros(0, np.int64), np.zeros(0, np.int64)
    arrays = SensorArrays(np.r_[0, cat[0]].astype(np.int64), cat[1].astype(np.int64), cat[2], cat[3],
                          cat[4], row, g_ptr, np.concatenate([np.zeros(0, np.int64)] + g_sens),
                          np.concatenate([np.zeros(0)] + g_pos), float(reach),
                          sn_x, sn_w, sn_same.astype(np.int64))
    return arrays, kept
