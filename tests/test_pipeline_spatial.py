"""The spatial model in the pipeline: run.model resolution and the spatial solver block.

References: the resolution rule of fstcheck.pipeline.resolve_model (run.model "auto": spatial for
a curve and wherever the limits bound an indicator only the spatial model computes; explicit
names as given), checked on the seed 002 case and its profile with and without its lateral
limits.
"""
from __future__ import annotations

import math

import pytest

import fstcheck.solve.spatial.coupled as coupled
from fstcheck.assess.limits import load_profile
from fstcheck.case import load_case
from fstcheck.pipeline import (SPATIAL_INDICATORS, condition_limits, plan_case, resolve_model, run_case,
                               run_condition)

from spatial_case_fixtures import (CASE_48, assert_window_tolerance, short_spatial_case,
                                   window_against_full_track)
from test_spatial_histories import synthetic_record


@pytest.fixture(scope="module")
def case():
    return load_case(CASE_48)


def _vertical_only(profile):
    """The profile without any limit on an indicator only the spatial model computes."""
    return profile.model_copy(update={"limit": [e for e in profile.limit
                                                if e.indicator not in SPATIAL_INDICATORS]})


def test_auto_resolution(case):
    """auto: spatial for a tangent condition whose profile bounds Q/P, H, lateral ride (seed 002,
    urban-express-fst); vertical when the profile bounds none of them; spatial for every curve."""
    profile = load_profile(case.code)
    straight, curve = case.conditions[0], case.conditions[3]
    assert case.run.model == "auto"
    assert {"derailment_coefficient", "wheelset_lateral_force"} <= set(
        condition_limits(case, straight, profile))
    assert resolve_model(case, straight, profile).name == "spatial"
    vertical_only = _vertical_only(profile)
    assert not set(condition_limits(case, straight, vertical_only)) & set(SPATIAL_INDICATORS)
    assert resolve_model(case, straight, vertical_only).name == "vertical"
    assert resolve_model(case, curve, vertical_only).name == "spatial"


def test_explicit_models_are_kept(case):
    """"vertical" and "spatial" are taken as given; the vertical model leaves a curve n/a."""
    profile = load_profile(case.code)
    vertical = load_case(CASE_48, overrides={"run.model": "vertical"})
    spatial = load_case(CASE_48, overrides={"run.model": "spatial"})
    for cond in case.conditions:
        assert resolve_model(vertical, cond, profile).name == "vertical"
        assert resolve_model(spatial, cond, _vertical_only(profile)).name == "spatial"
    curve = vertical.conditions[3]
    res = run_condition(vertical, curve, profile, condition_limits(vertical, curve, profile))
    assert res.solver is None and res.note.startswith("curve condition")
    assert all(i.value is None and i.note.endswith("curve R = 1100 m") for i in res.indicators)
    assert len(plan_case(spatial).units) == len(case.conditions)


@pytest.mark.slow
def test_short_spatial_run_gives_every_lateral_indicator(tmp_path):
    """A 15 m tangent run of the cut-down seed 002 case through run_case (run.model auto ->
    spatial): every indicator only the spatial model computes has a finite value, the solver
    block names the spatial model, the largest wheel load lies between the static wheel load
    of the case's car and 1.5 times it, Q/P is positive and well below 0.3 on tangent track, no
    contact loss on US grade 6 at 140 km/h."""
    case = short_spatial_case(tmp_path, run='distance = "15 m"\nlead_in = "10 m"')
    res = run_case(case, conditions=[case.conditions[0]])
    (cond,) = res.conditions
    inds = {i.id: i for i in cond.indicators}
    for ind in SPATIAL_INDICATORS:
        assert inds[ind].value is not None and math.isfinite(inds[ind].value), (ind, inds[ind].note)
    s = cond.solver
    assert s.model == "spatial" and s.dofs == s.extra["track_dofs"] + 35
    assert s.extra["contact_loss_steps"] == 0 and s.extra["friction_tread"] == 0.3
    p0 = case.vehicle.static_wheel_load / 1000.0
    assert p0 < inds["wheel_rail_vertical_force"].value < 1.5 * p0
    assert 0.0 < inds["derailment_coefficient"].value < 0.3


@pytest.mark.slow
def test_spatial_track_response_reduces_to_the_vertical_model(tmp_path):
    """Vertical irregularity only (alignment, cross level, gauge "none"), tangent, 140 km/h, a
    40 m run of the cut-down seed 002 case, full track: the spatial model's track response equals
    the vertical model's (same profile sample, timeline and evaluation points) - rail and slab
    vertical displacement (measured -0.2 %), slab vertical acceleration RMS (-0.5 %), largest
    wheel load (-1.1 %) and rail vertical acceleration RMS (+2.4 %). What differs: the contact
    (the layer's S1002/UIC60 Hertz contact against the vertical model's Hertz constant) and the
    car (35-DOF seed 002 layout with series-stiffness dampers against the 10-DOF car: car-body
    vertical acceleration -15 %, not compared)."""
    extra = '[irregularity]\nalignment = "none"\ncross_level = "none"\ngauge = "none"\n'
    base = short_spatial_case(tmp_path, run='distance = "40 m"\nlead_in = "20 m"\nmoving_window = false',
                              extra=extra)
    values = {}
    for model in ("vertical", "spatial"):
        case = load_case(base.source_file, overrides={"run.model": model})
        (cond,) = run_case(case, conditions=[case.conditions[0]]).conditions
        assert cond.solver.model == model
        values[model] = {i.id: i.value for i in cond.indicators}
    v, s = values["vertical"], values["spatial"]
    for ind, tol in (("rail_vertical_displacement", 0.01), ("slab_vertical_displacement", 0.01),
                     ("slab_vertical_acceleration_rms", 0.02), ("wheel_rail_vertical_force", 0.03),
                     ("rail_vertical_acceleration_rms", 0.06)):
        assert s[ind] == pytest.approx(v[ind], rel=tol), ind


def test_solver_block_of_a_curve_condition(tmp_path, monkeypatch):
    """The pipeline's glue on a curve condition (10 m transitions; the coupled solver replaced by
    the synthetic record of tests/test_spatial_histories.py): the solver block names the spatial
    model and carries the unbalanced lateral acceleration of the circular curve (the hand value
    0.5857 m/s^2 of R 1100 m, 120 mm, 140 km/h), the contact-loss count, the friction; the
    histories carry the evaluated segments; the solver starts from the convected state."""
    starts = []

    def fake_run(inputs, progress=None, start="rest"):
        starts.append(start)
        return synthetic_record(inputs, n_lead, n_eval)

    case = short_spatial_case(tmp_path)
    cond = case.conditions[3].model_copy(update={"transition_length": 10.0})
    n_lead, n_eval = round(20.0 / (140 / 3.6 * 1e-4)), round(30.0 / (140 / 3.6 * 1e-4))
    monkeypatch.setattr(coupled, "run_coupled", fake_run)
    profile = load_profile(case.code)
    res = run_condition(case, cond, profile, condition_limits(case, cond, profile), keep_histories=True)
    s = res.solver
    assert starts == ["convected"] and s.model == "spatial"
    assert s.extra["unbalanced_lateral_acceleration_m_s2"] == pytest.approx(0.5857, abs=1e-4)
    assert s.extra["contact_loss_steps"] == 4 and s.extra["flange_contact_steps"] == 0
    assert s.extra["friction_tread"] == s.extra["friction_flange"] == 0.3
    assert res.histories.meta["track_segments"] == pytest.approx({"transition_in": (50.0, 60.0),
                                                                  "circular": (60.0, 80.0)})


def test_validate_shows_the_resolved_model():
    """`fstcheck validate`'s conditions table names the model resolve_model picks: every seed 002
    condition spatial under run.model = "auto" (its profile bounds Q/P and H), vertical when the
    case asks for it (curves then n/a in the run, still vertical here)."""
    from fstcheck.case.display import _conditions_table

    for model, expected in (("auto", "spatial"), ("vertical", "vertical")):
        table = _conditions_table(load_case(CASE_48, overrides={"run.model": model}))
        column = next(c for c in table.columns if c.header == "model")
        assert list(column.cells) == [expected] * 5, model


@pytest.mark.slow
def test_moving_window_matches_the_full_track_through_run_case(tmp_path):
    """The cut-down seed 002 case at 200 km/h (10 m end margins, 20 m lead-in, 70 m run: about
    the shortest run on which the window, 34 m behind the car and 60 m ahead, is shorter than
    the full track; time step 2e-4 s to halve the test's cost, the same in both runs) through
    run_case with run.moving_window true and false: the window is used (fewer DOFs, the solver
    block says so) and every indicator agrees with the full-track run: the rail accelerations'
    RMS within 1 % (the coupled solver's window test: rail vertical acceleration RMS within 1 %,
    measured 0.15 %; here -0.25 % vertical, +0.15 % lateral), the fastener, isolator and
    foundation force within 1e-4 (as tests/test_spatial_window.py; here 9.2e-6, 3.9e-7,
    -1.7e-6), every other indicator within 1e-5 (measured: 3.6e-6 slab vertical acceleration
    RMS, below 1e-6 for the wheel-rail forces, car accelerations, ride indices and
    displacements). A curve condition of the same case (80 m
    run, 140 km/h, R 1100 m, 10 m transitions, 1e-4 s; not a test, its cost) agreed within
    1.8e-4 for the rail accelerations' RMS and 6e-6 for every other indicator.
    """
    base = short_spatial_case(tmp_path, run='distance = "70 m"\nlead_in = "20 m"\n'
                              'track_margin = "10 m"\ntime_step = "2e-4 s"')
    values, dofs = window_against_full_track(base.source_file, {}, lambda c: c.conditions[2])
    assert dofs[True] < dofs[False]
    assert set(SPATIAL_INDICATORS) <= set(values[False]) and values[True].keys() == values[False].keys()
    assert_window_tolerance(values)


def test_spatial_run_assesses_the_element_forces(tmp_path):
    """A 30 m tangent run of the cut-down seed 002 case through run_case (spatial model, limits
    of fastener, isolator and foundation force given in the case's [limits], kN): the three
    indicators have finite values, the case's limits and a pass/fail; the value is the largest
    dynamic force and the note names the largest total force, which lies between the static
    share of one fastener (0.363 P0 under a standing wheel, tests/test_spatial_element_forces.py)
    and P0 for a fastener, above the dynamic value for each."""
    limits = {"fastener_force": 50.0, "isolator_force": 60.0, "foundation_force": 250.0}
    extra = "[limits]\n" + "".join(f"{k} = {v}\n" for k, v in limits.items())
    case = short_spatial_case(tmp_path, extra=extra)
    (cond,) = run_case(case, conditions=[case.conditions[0]]).conditions
    assert cond.solver.model == "spatial"
    inds = {i.id: i for i in cond.indicators}
    totals = {}
    for ind, limit in limits.items():
        i = inds[ind]
        assert i.value is not None and math.isfinite(i.value) and i.value > 0, (ind, i.note)
        assert i.limit == limit and i.source == "case [limits]" and i.passed is True, ind
        totals[ind] = float(i.note.split("max total force (static + dynamic) ")[1].split()[0])
        assert totals[ind] > i.value, ind
    p0 = case.vehicle.static_wheel_load / 1000.0
    assert 0.363 * p0 < totals["fastener_force"] < p0
    print({k: (inds[k].value, totals[k]) for k in limits}, p0)
