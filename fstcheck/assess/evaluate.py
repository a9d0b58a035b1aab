"""Indicators of one condition: histories -> statistics -> limits -> pass/fail.

:func:`assess_condition` computes every indicator of :data:`~fstcheck.indicators.INDICATORS` from
the channels the model recorded, chosen by their typed :class:`~fstcheck.results.ChannelKey`
(:mod:`fstcheck.assess.channels`), with the statistics the profile's ``[methods]`` prescribe
(functions of :mod:`fstcheck.assess.metrics`), converts to the display unit (kN, g = 9.81 m/s²,
mm) and compares with the resolved limits.

Channels used (quantity, direction; ``side`` None on the one-rail vertical model):

* ``wheel_force`` vertical P and lateral Q per ``wheel`` (and ``side``), ``wheel_position``;
* ``car_body_acc`` vertical / lateral / longitudinal at ``point`` front, mid, rear of ``car`` 1;
* ``rail_disp``, ``rail_acc``, ``slab_disp``, ``slab_acc`` vertical / lateral per ``point``;
  ``deck_rel_rail_disp``, ``deck_rel_slab_disp`` (viaduct); ``fastener_force``,
  ``isolator_force``, ``foundation_force`` at point ``max``; ``receiver_acc`` per receiver.

Conventions (docs/limits.md):

* What is computable follows from the channels present. A model without any lateral channel
  (the vertical model) gives the lateral indicators ``value = None`` and the note
  ``"n/a (needs spatial model)"``; other missing channels give ``value = None`` and a note (a
  monolithic bed has no slab or isolators). Nothing gets a made-up value.
* Element forces (fastener, isolator, foundation) are *dynamic*: the solver's
  ``<group>_dynamic_force`` maximum (per element total minus quasi-static force, then the
  largest), or total minus ``histories.meta["static_<channel>"]`` (N); otherwise the total force
  is assessed and the note says so. The note names the largest total force. The channel value
  at t = 0 is not used as the static value (the solver need not start from equilibrium).
* Displacements: max of z (positive down) resp. of |y|. Accelerations RMS over the evaluation
  window; the governing point is the largest.
* ΔP/P̄ with an ``axle-pair`` profile on one-rail channels: the axle-pair form would be 0 by
  construction, so the static-load form (P0 − P)/P0 is evaluated and the note says so.
* Curve conditions (``histories.meta["track_segments"]``): only the samples with the car centre
  in the entry transition, circular curve or exit transition count; the indicators of
  :data:`PER_SEGMENT` are taken in each segment separately (the largest governs, ``where``
  names its segment), the others over the whole curve (:mod:`fstcheck.assess.curve_segments`).
* A NaN/inf in a channel used or in a result raises :class:`~fstcheck.errors.ComputationError`.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from fstcheck.assess import metrics
from fstcheck.assess import vehicle_indicators as vehicle
from fstcheck.assess.channels import (NA_SPATIAL, POINT_NAMES, AssessmentRun, Measured, governing,
                                      where_text)
from fstcheck.assess.curve_segments import (SegmentWindow, curve_windows, governing_segment,
                                            label_whole_curve, slice_histories, whole_curve)
from fstcheck.assess.limits import LimitContext, Profile, ResolvedLimit
from fstcheck.errors import ComputationError
from fstcheck.indicators import INDICATORS
from fstcheck.results import ChannelKey, Histories, Indicator
from fstcheck.vocab import G

__all__ = ["assess_condition", "Measured", "NA_SPATIAL", "PER_SEGMENT", "POINT_NAMES"]


# ------------------------------------------------------------------------- track
def _max_displacement(r: AssessmentRun, quantity: str, direction: str = "vertical") -> Measured:
    """Largest displacement (mm) over the points: downward z, or |y| laterally. On a viaduct the
    vertical value is relative to the deck (``deck_rel_<quantity>``): the FST limits bound the
    track's own deformation, the deck's deflection is a bridge check; the absolute value is given
    in the note."""
    pts = r.points(quantity, direction)
    if not pts:
        return r.absent(direction, f"{quantity}_<point>")

    def gov(d: dict[ChannelKey, np.ndarray]) -> tuple[ChannelKey, float, float]:
        lateral = direction != "vertical"
        return governing({k: ((metrics.abs_max(z) if lateral else float(np.max(z))) * 1000.0,) * 2
                           for k, z in d.items()})

    p, value, peak = gov(pts)
    rel = r.points("deck_rel_" + quantity, direction) if direction == "vertical" else {}
    if not rel:
        stat = "max of z (positive down)" if direction == "vertical" else "max of |y|"
        return Measured(value, peak, where_text(p), stat)
    pr, vr, kr = gov(rel)
    return Measured(vr, kr, where_text(pr), "max of z relative to the viaduct deck (positive down)",
                    note=f"relative to the viaduct deck; absolute {value:.2f} mm with the deck's deflection")


def _rms_acceleration(r: AssessmentRun, quantity: str, only: tuple[str, ...] | None = None,
                      direction: str = "vertical") -> Measured:
    pts = (r.points(quantity, direction, only) if only else {}) or r.points(quantity, direction)
    if not pts:
        return r.absent(direction, f"{quantity}_<point>")
    vals = {k: (float(metrics.rms(a)) / G, metrics.abs_max(a) / G) for k, a in pts.items()}
    p, value, peak = governing(vals)
    return Measured(value, peak, where_text(p), "RMS over the evaluation window")


def _element_force(r: AssessmentRun, quantity: str, what: str) -> Measured:
    """Max of the dynamic element force (kN) over the evaluation zone.

    ``quantity`` is the element group's total force (``fastener_force`` ...), recorded as its
    maximum over the elements near the train (``point = "max"``); the solver records beside it
    ``<group>_dynamic_force``, the largest per-element dynamic force (total minus the element's
    quasi-static force under the static wheel loads at the wheels' current positions, taken per
    element before the maximum). Histories without it (older saved runs) fall back to
    ``meta["static_<channel>"]`` (N) or, absent that, to the total force with a note. Without
    the total channel the note is the model's reason (``meta["element_forces_not_computed"]``,
    the spatial model) or names the missing channel.
    """
    chans = r.select(quantity=quantity, direction="vertical", point="max")
    if not chans:
        reason = r.h.meta.get("element_forces_not_computed", {}).get(quantity)
        return Measured(None, note=reason or f"not computed: no {quantity}_max channel "
                                             f"(track without {what})")
    channel = chans[0]
    f = r.data(channel)
    total_max = float(np.max(f)) / 1000.0
    dyn_chans = r.select(quantity=quantity.replace("_force", "_dynamic_force"), direction="vertical",
                         point="max")
    note: str | None = f"max total force (static + dynamic) {total_max:.2f} kN"
    if dyn_chans:
        dyn = r.data(dyn_chans[0])
    else:
        static = r.h.meta.get(f"static_{channel.name}")
        if static is None:
            dyn, note = f, f"static value not supplied (meta static_{channel.name}): total force assessed"
        else:
            dyn, note = f - float(static), None
    k = int(np.argmax(dyn))
    value = float(dyn[k]) / 1000.0
    dynamic = dyn is not f
    return Measured(value, value, f"t = {r.h.time[k]:.3f} s",
                    "max of the dynamic force (total − quasi-static) over the evaluation zone"
                    if dynamic else "max of the total force over the evaluation zone", note)


def _vlz_max(r: AssessmentRun) -> Measured:
    pts = r.points("receiver_acc")
    if not pts:
        return Measured(None, note="not computed: needs a receiver response ([environment]); "
                                   "no receiver_acc_<name> channel")
    vals = {k: (metrics.z_vibration_level_max(a, r.fs, r.m.vlz).value,) * 2 for k, a in pts.items()}
    p, value, peak = governing(vals)
    return Measured(value, peak, f"receiver {p.point}", f"VLz,max: largest 1 s VLz ({r.m.vlz})")


#: how each indicator of the registry is computed
_COMPUTE: dict[str, Callable[[AssessmentRun], Measured]] = {
    "derailment_coefficient": vehicle.measure_derailment_coefficient,
    "wheel_load_reduction_rate": vehicle.measure_wheel_load_reduction,
    "wheelset_lateral_force": vehicle.measure_wheelset_lateral_force,
    "wheel_rail_vertical_force": vehicle.measure_wheel_rail_vertical_force,
    "car_body_vertical_acceleration": lambda r: vehicle.measure_car_body_acceleration(r, "vertical"),
    "car_body_lateral_acceleration": lambda r: vehicle.measure_car_body_acceleration(r, "lateral"),
    "sperling_vertical": lambda r: vehicle.measure_sperling(r, "vertical"),
    "sperling_lateral": lambda r: vehicle.measure_sperling(r, "lateral"),
    "comfort_index": vehicle.measure_comfort_index,
    "average_max_acceleration_vertical": lambda r: vehicle.measure_average_max(r, "vertical"),
    "average_max_acceleration_lateral": lambda r: vehicle.measure_average_max(r, "lateral"),
    "rail_vertical_displacement": lambda r: _max_displacement(r, "rail_disp"),
    "rail_vertical_acceleration_rms": lambda r: _rms_acceleration(r, "rail_acc"),
    "rail_lateral_displacement": lambda r: _max_displacement(r, "rail_disp", "lateral"),
    "rail_lateral_acceleration_rms": lambda r: _rms_acceleration(r, "rail_acc", None, "lateral"),
    "fastener_force": lambda r: _element_force(r, "fastener_force", "fasteners"),
    "slab_vertical_displacement": lambda r: _max_displacement(r, "slab_disp"),
    "slab_vertical_acceleration_rms": lambda r: _rms_acceleration(r, "slab_acc", ("mid_slab",)),
    "slab_lateral_displacement": lambda r: _max_displacement(r, "slab_disp", "lateral"),
    "slab_lateral_acceleration_rms": lambda r: _rms_acceleration(r, "slab_acc", ("mid_slab",),
                                                                 "lateral"),
    "isolator_force": lambda r: _element_force(r, "isolator_force", "isolators"),
    "foundation_force": lambda r: _element_force(r, "foundation_force", "a foundation"),
    "vlz_max": _vlz_max,
}


def _measure(r: AssessmentRun, ind_id: str) -> Measured:
    try:
        return _COMPUTE[ind_id](r)
    except ValueError as exc:  # record too short, fs too low for a band, ...
        return Measured(None, note=f"not computed: {exc}")


def _check_finite(ind_id: str, m: Measured) -> None:
    for name, x in (("value", m.value), ("peak", m.peak)):
        if x is not None and not math.isfinite(x):
            raise ComputationError(f"non-finite {ind_id} ({name} at {m.where or 'unknown point'}); "
                                   "reduce run.time_step")


def _no_limit_note(profile: Profile, ind_id: str) -> str | None:
    entries = profile.entries(ind_id)
    if not entries:
        return None
    conds = "; ".join(e.conditions.describe() for e in entries)
    return f"no {profile.id} limit applies to this condition (limit holds for: {conds})"


def _indicator(ind_id: str, m: Measured, lim: ResolvedLimit | None, profile: Profile) -> Indicator:
    info = INDICATORS[ind_id]
    notes = [m.note, _no_limit_note(profile, ind_id) if lim is None else lim.note]
    passed = None if (lim is None or m.value is None) else lim.check(m.value)
    note = "; ".join(n for n in notes if n) or None
    return Indicator(
        id=ind_id, label=info.label, group=info.group, unit=info.unit, value=m.value, peak=m.peak,
        limit=lim.value if lim else None, comparison=lim.comparison if lim else None,
        passed=passed, source=lim.source if lim else None,
        confidence=lim.confidence if lim else None,
        statistic=m.statistic or (lim.statistic if lim else None), where=m.where, note=note,
        grade=m.grade)


#: Indicators of a curve condition taken in each track segment separately (entry transition,
#: circular curve, exit transition), the largest governing; the others are taken over the whole
#: curve (docs/limits.md, "Curve conditions").
PER_SEGMENT = frozenset({
    "derailment_coefficient", "wheel_load_reduction_rate", "wheelset_lateral_force",
    "wheel_rail_vertical_force", "car_body_vertical_acceleration", "car_body_lateral_acceleration"})


def _curve_measures(histories: Histories, windows: list[SegmentWindow], context: LimitContext,
                    profile: Profile) -> dict[str, Measured]:
    """Each indicator of a curve condition, per segment or over the whole curve."""
    runs = {w.label: AssessmentRun(slice_histories(histories, w), context, profile)
            for w in windows}
    span = whole_curve(windows)
    whole = AssessmentRun(slice_histories(histories, span), context, profile)
    out = {}
    for ind_id in INDICATORS:
        if ind_id in PER_SEGMENT:
            by_segment = {}
            for label, run in runs.items():
                run.indicator = ind_id
                by_segment[label] = _measure(run, ind_id)
            out[ind_id] = governing_segment(by_segment)
        else:
            whole.indicator = ind_id
            out[ind_id] = label_whole_curve(_measure(whole, ind_id), span)
    return out


def assess_condition(histories: Histories, context: LimitContext,
                     limits: dict[str, ResolvedLimit], profile: Profile) -> list[Indicator]:
    """Every indicator of :data:`INDICATORS` (in table order) for one condition.

    ``limits``: from :func:`~fstcheck.assess.limits.resolve_limits` (case overrides applied);
    ``profile``: gives the statistics (``profile.methods``) and the grade tables. What can be
    computed follows from the channels of ``histories``. A curve condition
    (``histories.meta["track_segments"]``) is assessed in its segments only, the indicators of
    :data:`PER_SEGMENT` in each segment separately. Raises ComputationError on any NaN/inf.
    """
    windows = curve_windows(histories)
    if windows == []:
        raise ComputationError("the car centre never enters the curve's track_segments: "
                               "lengthen run.distance")
    if windows is not None:
        measured = _curve_measures(histories, windows, context, profile)
    else:
        run = AssessmentRun(histories, context, profile)
        measured = {}
        for ind_id in INDICATORS:
            run.indicator = ind_id
            measured[ind_id] = _measure(run, ind_id)
    out = []
    for ind_id, m in measured.items():
        _check_finite(ind_id, m)
        out.append(_indicator(ind_id, m, limits.get(ind_id), profile))
    return out
