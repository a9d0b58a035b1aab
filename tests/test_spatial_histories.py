"""Coupled results -> channels (fstcheck.solve.spatial.histories) on a synthetic CoupledResult.

References: hand values of small-angle rigid-body kinematics a = a_cg + alpha x r of the car
body (Zhai (2020) ch. 2 body coordinates; x forward, y right, z down; exact to 1e-12), P = -F_z
and Q = F_y of the rail on the wheel, and the assessment's own indicators on constant forces
(GB/T 5599-2019: |Q/P|, H = Q_L + Q_R) computed by hand.
"""
from __future__ import annotations

import numpy as np
import pytest

from fstcheck.assess.evaluate import assess_condition
from fstcheck.assess.limits import limit_context, load_profile
from fstcheck.pipeline import SPATIAL_INDICATORS, condition_limits
from fstcheck.results import ChannelKey
from fstcheck.solve.spatial.coupled_types import WHEEL_RECORD, CoupledResult
from fstcheck.solve.spatial.from_case import build_spatial_model
from fstcheck.solve.spatial.histories import floor_accelerations, spatial_histories

from spatial_case_fixtures import GEOMETRY, short_spatial_case

#: car-body accelerations [lateral, vertical, roll, pitch, yaw] (m/s^2, rad/s^2)
BODY_QDD = np.array([0.3, 0.2, 0.05, 0.02, 0.01])
P0 = 70.0e3  # wheel load, N
Q_LEFT, Q_RIGHT = 5.0e3, -2.0e3  # lateral force of the rail on the wheels, N


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    return short_spatial_case(tmp_path_factory.mktemp("hist"))


def synthetic_result(model) -> CoupledResult:
    """:func:`synthetic_record` of a :class:`SpatialModel`."""
    return synthetic_record(model.inputs, model.lead_in_steps, model.evaluation_steps)


def synthetic_record(i, lead_in_steps: int, evaluation_steps: int) -> CoupledResult:
    """A record of every step of a run of inputs ``i``: constant body accelerations, wheel loads
    P0 (plus 1 kN sinusoid after the lead-in on wheelset 2 right), constant lateral forces, track
    sensors u = i + 1 mm, a = i + 1 m/s^2 in column i, element maxima 10 / 4 kN."""
    n = lead_in_steps + evaluation_steps + 1
    time = i.time_step * np.arange(n)
    qdd = np.zeros((n, 35))
    qdd[:, :5] = BODY_QDD
    wheels = np.zeros((n, 4, 2, len(WHEEL_RECORD)))
    wheels[..., WHEEL_RECORD.index("force_z")] = -P0
    wheels[:, 1, 1, WHEEL_RECORD.index("force_z")] -= 1e3 * np.sin(40.0 * time) * (time > lead_in_steps * i.time_step)
    wheels[:, :, 0, WHEEL_RECORD.index("force_y")] = Q_LEFT
    wheels[:, :, 1, WHEEL_RECORD.index("force_y")] = Q_RIGHT
    ns = len(i.sensors)
    su = np.tile(1e-3 * (np.arange(ns) + 1.0), (n, 1))
    sa = np.tile(np.arange(ns) + 1.0, (n, 1))
    forces = {"fastener_vertical_total": np.full(n, 30e3), "fastener_vertical": np.full(n, 10e3),
              "isolator_vertical_total": np.full(n, 20e3), "isolator_vertical": np.full(n, 4e3),
              "fastener_lateral": np.full(n, 5e3)}
    return CoupledResult(time=time, vehicle_q=np.zeros((n, 35)), vehicle_qdd=qdd,
                         car_x=i.x_start + i.speed * time, wheels=wheels, sensor_u=su,
                         sensor_v=np.zeros_like(su), sensor_a=sa, element_force_max=forces,
                         contact_loss_steps=np.array([[0, 3], [0, 0], [0, 0], [1, 0]]),
                         flange_contact_steps=np.zeros((4, 2), int), info={"wall_time_s": 1.5})


@pytest.fixture(scope="module")
def model(case):
    return build_spatial_model(case, case.conditions[0], GEOMETRY)


@pytest.fixture(scope="module")
def hist(model):
    return spatial_histories(synthetic_result(model), model)


def test_floor_kinematics_hand_values():
    """Front floor point 8.75 m ahead of and 0.462 m below the centre of gravity:
    a_x = beta'' r_z, a_y = y'' + psi'' r_x - phi'' r_z, a_z = z'' - beta'' r_x."""
    a = floor_accelerations(BODY_QDD[None, :], np.array([8.75, 0.0, 0.462]))[:, 0]
    assert a == pytest.approx([0.02 * 0.462, 0.3 + 0.01 * 8.75 - 0.05 * 0.462, 0.2 - 0.02 * 8.75],
                              abs=1e-12)
    rear = floor_accelerations(BODY_QDD[None, :], np.array([-8.75, 0.0, 0.462]))[:, 0]
    assert rear == pytest.approx([0.00924, 0.3 - 0.0875 - 0.0231, 0.2 + 0.175], abs=1e-12)


def test_car_body_channels(hist):
    """front / mid / rear floor of car 1 in the three directions, hand values above."""
    expected = {"front": (0.00924, 0.3644, 0.025), "mid": (0.00924, 0.2769, 0.2),
                "rear": (0.00924, 0.1894, 0.375)}
    for point, values in expected.items():
        for direction, value in zip(("longitudinal", "lateral", "vertical"), values):
            (c,) = hist.select(quantity="car_body_acc", direction=direction, point=point, car=1)
            np.testing.assert_allclose(c.data, value, rtol=0, atol=1e-12)


def test_wheel_forces_signs_and_positions(hist, model):
    """P = -F_z (positive wheel load), Q = F_y of the rail on the wheel (+ right), per
    wheelset 1..4 and side; wheelset positions = car centre + offsets (+ forward)."""
    for j in range(1, 5):
        for side, q in (("left", Q_LEFT), ("right", Q_RIGHT)):
            (p,) = hist.select(quantity="wheel_force", direction="vertical", wheel=j, side=side)
            (lat,) = hist.select(quantity="wheel_force", direction="lateral", wheel=j, side=side)
            if (j, side) != (2, "right"):
                np.testing.assert_array_equal(p.data, P0)
            np.testing.assert_array_equal(lat.data, q)
        (x,) = hist.select(quantity="wheel_position", wheel=j)
        car_x = model.inputs.x_start + model.inputs.speed * (hist.time + model.lead_in_time)
        np.testing.assert_allclose(x.data, car_x + model.inputs.vehicle.wheelset_x[j - 1], atol=1e-9)
    np.testing.assert_array_equal(hist.static_wheel_loads_n, P0)
    (front,) = hist.select(quantity="wheel_position", wheel=1)
    assert front.data[0] == pytest.approx(model.x_lead0 + model.lead_in, abs=0.01)


def test_evaluation_window_and_meta(hist, model):
    """Samples after the lead-in only, time from its end (first sample one step in), and the
    solver facts."""
    assert len(hist.time) == model.evaluation_steps
    assert hist.time[0] == pytest.approx(model.time_step, rel=1e-9)
    assert hist.fs == pytest.approx(1.0 / model.time_step, rel=1e-9)
    m = hist.meta
    assert m["dofs"] == model.dofs and m["evaluation_zone_m"] == list(model.zone)
    assert m["contact_loss_steps"] == [3, 0, 0, 1] and m["flange_contact_steps"] == [0] * 4
    assert "track_segments" not in m


def test_track_and_element_channels(hist, model):
    """Sensor column i -> the channel of its key; accelerations as rail_acc / slab_acc; element
    maxima <group>_<direction> (dynamic, the contract's) as <group>_dynamic_force and
    <group>_<direction>_total as <group>_force, at point max."""
    for i, s in enumerate(model.inputs.sensors):
        (u,) = hist.select(**{k: getattr(s.key, k) for k in ("quantity", "direction", "side", "point")})
        np.testing.assert_array_equal(u.data, 1e-3 * (i + 1))
        assert u.position_m == s.x
        acc = hist.select(quantity=s.key.quantity.replace("_disp", "_acc"), direction=s.direction,
                          side=s.side, point=s.key.point)
        np.testing.assert_array_equal(acc[0].data, i + 1.0)
    for quantity, direction, value in (("fastener_force", "vertical", 30e3),
                                       ("fastener_dynamic_force", "vertical", 10e3),
                                       ("isolator_dynamic_force", "vertical", 4e3),
                                       ("fastener_dynamic_force", "lateral", 5e3)):
        (c,) = hist.select(quantity=quantity, direction=direction, point="max")
        np.testing.assert_array_equal(c.data, value)


def test_assessment_gets_every_lateral_indicator(hist, case):
    """The urban-express-fst profile's assessment of the synthetic channels: every indicator
    only the spatial model computes has a value, Q/P = 5/70 and |H| = |5 - 2| kN by hand
    (constant forces: filters and percentiles return the constant), the element forces are the
    dynamic maxima."""
    cond = case.conditions[0]
    profile = load_profile(case.code)
    inds = {i.id: i for i in assess_condition(hist, limit_context(case, cond),
                                              condition_limits(case, cond, profile), profile)}
    for ind in SPATIAL_INDICATORS:
        assert inds[ind].value is not None and np.isfinite(inds[ind].value), (ind, inds[ind].note)
    assert inds["derailment_coefficient"].value == pytest.approx(5.0 / 70.0, rel=1e-6)
    assert inds["wheelset_lateral_force"].value == pytest.approx(3.0, rel=1e-6)
    assert inds["fastener_force"].value == pytest.approx(10.0)
    assert inds["isolator_force"].value == pytest.approx(4.0)
    assert inds["rail_lateral_displacement"].value > 0
    # the synthetic record has no foundation maximum: the reason is the model's, not "track
    # without a foundation"
    foundation = inds["foundation_force"]
    assert foundation.value is None
    assert foundation.note.startswith("not computed: no slab centre in the evaluation zone (")
    assert hist.meta["element_forces_not_computed"] == {"foundation_force": foundation.note}


def test_curve_meta(case):
    """A curve condition: the segments inside the evaluated run (model x of the car centre: the
    run starts at 50 m and is 30 m long) and the unbalanced lateral acceleration go into the
    meta; without a transition (and without cant) the whole run is circular curve."""
    steady = case.conditions[3].model_copy(update={"cant": None, "transition_length": None})
    m = build_spatial_model(case, steady, GEOMETRY)
    h = spatial_histories(synthetic_result(m), m)
    assert h.meta["track_segments"] == pytest.approx({"circular": (50.0, 80.0)})
    cond = case.conditions[3].model_copy(update={"transition_length": 10.0})
    m = build_spatial_model(case, cond, GEOMETRY)
    h = spatial_histories(synthetic_result(m), m)
    assert h.meta["track_segments"] == pytest.approx({"transition_in": (50.0, 60.0),
                                                      "circular": (60.0, 80.0)})
    assert h.meta["unbalanced_lateral_acceleration"] == pytest.approx(m.unbalanced_lateral_acceleration())


def test_non_finite_record_raises(model):
    from fstcheck.errors import ComputationError

    r = synthetic_result(model)
    r.sensor_a[5, 0] = np.nan
    with pytest.raises(ComputationError, match="time_step"):
        spatial_histories(r, model)


def test_channel_keys_are_unique(hist):
    keys = [c.key for c in hist.channels.values()]
    assert all(isinstance(k, ChannelKey) for k in keys) and len(set(keys)) == len(keys)
