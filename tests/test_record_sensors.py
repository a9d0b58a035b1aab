"""Element groups of the evaluation zone as flat arrays (fstcheck.solve.time.sensors).

Reference: the direct construction of the recorded sums, one element at a time -- every element
of the track's element set translated by whole cells of a periodic track (or taken where it is
on a non-periodic one) into the zone, force = k (u_top - u_bottom) + c (v_top - v_bottom), and
for a slab its support rows (K-row, C-row); the one element of each group recorded in full is the
one nearest the zone centre. The flat arrays must give the same sums exactly (tolerance 0: the
same numbers are copied, nothing is computed). Memory: a 40 km zone of seed 002's 4.8 m slab
holds 116 126 elements; measured 92 B per element held by the kernel's arrays after the
set-up (1030 B with one Python object per element, 12.7 s of CPU under tracemalloc against
0.06 s); asserted 200 B.
"""
from __future__ import annotations

import gc
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from fstcheck.case import load_case
from fstcheck.model import build_vertical_model
from fstcheck.solve.time.driver import make_timeline
from fstcheck.solve.time.sensors import ELEMENT_NEAR_CENTRE, _VirtualTrack, define_sensors, pack_sensors

ROOT = Path(__file__).resolve().parents[1]


def _model(name: str, overrides: dict | None = None):
    case = load_case(ROOT / "cases" / name, overrides=overrides or {})
    cond = next(c for c in case.conditions if not c.needs_spatial_model)
    m = build_vertical_model(case, cond)
    tl = make_timeline(m.vehicle, m.lead_in, m.distance, m.margin, m.window, m.track.period)
    return m.track, tl.zone


def _reference_springs(track, es, zone):
    """(x, [(dof, cu, cv)]) of every element of ``es`` in ``zone``, one at a time."""
    V = _VirtualTrack(track)
    out = []
    if V.periodic:
        P = track.period
        ref = [i for i in range(len(es.x)) if V.c * P - 1e-9 <= es.x[i] < (V.c + 1) * P - 1e-9]
        for dk in range(int(np.floor(zone[0] / P)) - V.c, int(np.floor(zone[1] / P)) - V.c + 1):
            for i in ref:
                x = es.x[i] + dk * P
                if zone[0] - 1e-9 <= x <= zone[1] + 1e-9 or zone[0] == zone[1]:
                    out.append((i, dk, x))
    else:
        out = [(i, 0, float(es.x[i])) for i in range(len(es.x)) if zone[0] - 1e-9 <= es.x[i] <= zone[1] + 1e-9]
    if not out and len(es.x):
        dk, xr = V.split(0.5 * (zone[0] + zone[1]))
        i = int(np.argmin(np.abs(es.x - xr)))
        out = [(i, dk, float(es.x[i]) + dk * track.period * V.periodic)]
    rows = []
    for i, dk, x in out:
        terms = [(int(es.top[i]) + dk * V.nP, float(es.k[i]), float(es.c[i]))]
        if es.bottom[i] >= 0:
            terms.append((int(es.bottom[i]) + dk * V.nP, -float(es.k[i]), -float(es.c[i])))
        rows.append((float(x), terms))
    return rows


def _reference_foundation(track, zone):
    V = _VirtualTrack(track)
    P = track.period
    if V.periodic:
        cand = [(V.c, d) for d in range(int(np.floor(zone[0] / P)) - V.c, int(np.floor(zone[1] / P)) - V.c + 1)]
    else:
        cand = [(k, 0) for k in range(len(track.slabs)) if zone[0] <= track.slabs[k].mean() <= zone[1]]
    if not cand:  # the slab at the zone centre
        k, dk = V.slab_index(0.5 * (zone[0] + zone[1]))
        cand = [(min(k, len(track.slabs) - 2), dk if V.periodic else 0)]
    rows = []
    for k, d in cand:
        K, C = track.support_rows[k].getrow(0).toarray()[0], track.support_rows[k].getrow(1).toarray()[0]
        dofs = np.flatnonzero((K != 0) | (C != 0))
        rows.append((float(track.slabs[k].mean()) + d * P * V.periodic,
                     [(int(j) + d * V.nP, float(K[j]), float(C[j])) for j in dofs]))
    return rows


def _packed_terms(a, si):
    return [(int(a.idx[p]), float(a.cu[p]), float(a.cv[p])) for p in range(a.ptr[si], a.ptr[si + 1])]


CASES = [("seed002-crh6-fst-4.8m.toml", None), ("seed000-viaduct-light-fst.toml", None),
         ("seed004-line3-monolithic.toml", None), ("seed002-crh6-fst-4.8m.toml", "centre"),
         ("seed000-viaduct-light-fst.toml", "centre")]


@pytest.mark.parametrize("name,zone_kind", CASES)
def test_element_groups_equal_the_element_by_element_sums(name, zone_kind):
    """Periodic moving window (seed 002), non-periodic viaduct with bearings (seed 000), a bed
    without slabs (seed 004 monolithic); a zone of zero length (the element nearest the centre)."""
    track, zone = _model(name)
    if zone_kind == "centre":
        xc = 0.5 * (zone[0] + zone[1])
        zone = (xc, xc)
    S, groups = define_sensors(track, zone)
    arrays, kept = pack_sensors(S, groups, zone, 7.0, track)
    want = {"fastener": _reference_springs(track, track.fasteners, zone),
            "isolator": _reference_springs(track, track.isolators, zone),
            "foundation": _reference_foundation(track, zone) if len(track.slabs) else [],
            "bearing": _reference_springs(track, track.bearings, zone)}
    want = {k: v for k, v in want.items() if v}
    assert list(groups) == list(want)
    xc = 0.5 * (zone[0] + zone[1])
    n_points = len(S.names)
    for g, (kind, rows) in enumerate(want.items()):
        members = arrays.g_sens[arrays.g_ptr[g]:arrays.g_ptr[g + 1]]
        order = sorted(range(len(rows)), key=lambda e: rows[e][0])
        assert arrays.g_pos[arrays.g_ptr[g]:arrays.g_ptr[g + 1]].tolist() == [rows[e][0] for e in order]
        assert [_packed_terms(arrays, si) for si in members] == [rows[e][1] for e in order]
        near = int(np.argmin([abs(x - xc) for x, _ in rows]))
        k = kept[n_points + g]
        assert k.name == f"{kind}_force_{near + (kind == 'foundation')}"
        assert (k.position, k.unit, k.key.quantity, k.key.point) == (rows[near][0], "N", f"{kind}_force",
                                                                       ELEMENT_NEAR_CENTRE)
        assert arrays.row[members[order.index(near)]] == n_points + g
    assert (arrays.row >= 0).sum() == len(kept) == n_points + len(want)


def test_forty_km_zone_takes_arrays_not_objects():
    """40 km of seed 002 4.8 m (moving window): the elements of the zone held as arrays."""
    track, zone = _model("seed002-crh6-fst-4.8m.toml", {"run.distance": "40 km", "run.lead_in": "20 m"})
    gc.collect()
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    S, groups = define_sensors(track, zone)
    arrays, kept = pack_sensors(S, groups, zone, 7.0, track)
    del S, groups
    gc.collect()
    held = tracemalloc.get_traced_memory()[0] - base
    tracemalloc.stop()
    n = len(arrays.g_sens)
    P, c = track.period, _VirtualTrack(track).c
    per_cell = sum(int(np.sum((c * P - 1e-9 <= es.x) & (es.x < (c + 1) * P - 1e-9)))
                   for es in (track.fasteners, track.isolators)) + 1  # + the slab's support
    assert n == pytest.approx((zone[1] - zone[0]) / P * per_cell, rel=1e-3)
    assert n > 100_000
    assert held / n < 200.0, f"{held / n:.0f} B per element"

