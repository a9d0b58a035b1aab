"""The coupled spatial solver reduces to the vertical model: tangent track, the same vertical
irregularity on both rails, a symmetric car whose vertical dynamics are the 10-DOF car's."""
from __future__ import annotations

import numpy as np
import pytest

from test_spatial_coupled import (CASE_48, GEOMETRY, VERTICAL_LAYOUT, crh6, s1002_layer)

from fstcheck.case import load_case
from fstcheck.contact.normal import ContactLaw
from fstcheck.results import ChannelKey
from fstcheck.solve.spatial.coupled import run_coupled
from fstcheck.solve.spatial.coupled_types import CoupledInputs, RailExcitation, TrackSensor
from fstcheck.solve.spatial.rigid_track import system_from_vehicle, wheelset_sinkage
from fstcheck.solve.time import required_length, simulate
from fstcheck.solve.time.timeline import make_timeline
from fstcheck.track import build_track, one_rail_share, track_spec_from_case
from fstcheck.track.spatial_assemble import build_spatial_track
from fstcheck.vehicle import build_vertical_vehicle

SPEED, STEP, MARGIN, LEAD_IN, DISTANCE = 50.0, 1e-4, 10.0, 6.0, 10.0


def _profile(x: np.ndarray, x_ramp: float) -> np.ndarray:
    """0.5 mm at 5 m (10 Hz at 50 m/s) + 0.1 mm at 1 m (50 Hz), cosine ramp-in over half the
    lead-in from the trailing wheel's start (as the vertical model's ramp)."""
    ramp = np.clip((x - x_ramp) / (0.5 * LEAD_IN), 0.0, 1.0)
    return (0.5 - 0.5 * np.cos(np.pi * ramp)) * (5e-4 * np.sin(2 * np.pi * x / 5.0)
                                                  + 1e-4 * np.sin(2 * np.pi * x))


@pytest.fixture(scope="module")
def pair():
    case = load_case(CASE_48)
    spec = track_spec_from_case(case.track, case.foundation, case.run)
    vertical_car = build_vertical_vehicle(case.vehicle)
    length = required_length(vertical_car, LEAD_IN, DISTANCE, MARGIN)
    vehicle = crh6(VERTICAL_LAYOUT)
    layer = s1002_layer(vehicle.params.wheel_radius)
    load = float(vertical_car.static_wheel_loads[0])
    # the vertical model's Hertz constant from the layer's own static sinkage: P = (dz / G)^1.5
    contact = ContactLaw(kind="hertz", G=wheelset_sinkage(layer, load, SPEED) / load ** (2 / 3),
                         static_load=load, stiffness=None)
    timeline = make_timeline(vertical_car, LEAD_IN, DISTANCE, MARGIN)
    dx = 0.005
    x = np.arange(0.0, length + dx, dx)
    z = _profile(x, timeline.x_lead0 - vertical_car.length)
    hist = simulate(vertical_car, build_track(one_rail_share(spec), length), contact, SPEED, LEAD_IN,
                    DISTANCE, MARGIN, STEP, irregularity=(0.0, dx, z), integrator="zhai")
    names = [k for k in hist.channels if k.startswith(("rail_disp", "slab_disp"))]
    sensors = tuple(TrackSensor(k.split("_")[0], "vertical", float(hist.channels[k].position_m),
                                "left" if k.startswith("rail") else None, ChannelKey("rail_disp"))
                    for k in names)
    system = system_from_vehicle(vehicle)
    track = build_spatial_track(spec, length, GEOMETRY)
    # the vertical model's zone is one point here (distance < car length): it takes the elements
    # of the track cell (slab + joint) holding it
    cell = np.floor(timeline.zone[0] / track.period) * track.period
    n_lead, n_eval = int(round(LEAD_IN / (SPEED * STEP))), int(round(DISTANCE / (SPEED * STEP)))
    inp = CoupledInputs(track=track, vehicle=system,
                        layer=layer, speed=SPEED, time_step=STEP, duration=(n_lead + n_eval) * STEP,
                        x_start=timeline.x_lead0 - float(system.wheelset_x[0]),
                        excitation=RailExcitation(0.0, dx, np.stack([z, z], 1), np.zeros((len(x), 2))),
                        sensors=sensors, record_every=1,
                        evaluation_zone=(cell - 1e-9, cell + track.period - 1e-6))
    result = run_coupled(inp, contact_offset=False, start="convected")
    return hist, names, result, slice(n_lead + 1, n_lead + 1 + n_eval)


def test_wheel_loads_equal_the_vertical_model(pair):
    """Seed 002 4.8 m FST, CRH6 (:data:`VERTICAL_LAYOUT`), 50 m/s, 0.5 mm / 5 m + 0.1 mm / 1 m
    on both rails: every wheel load history (10 m after a 6 m lead-in) equals the vertical
    model's (``fstcheck.solve.time.simulate``, one rail's share of the same track) within 1e-3 of
    its range (max - min ~ 35 kN; measured 1.1e-4), both wheels of a wheelset alike (symmetry).

    What differs and how it is matched: the vertical model's Hertz constant is set from the
    layer's static sinkage (P = N cos(gamma) ~ (dz/G)^1.5, checked to 7e-7 at 1.2 P0); the
    contact acts on the rail centre (``contact_offset=False``: the offset would add rail torsion
    the vertical model has not); both start from the convected quasi-static state (the vertical
    model's start); both evaluate the profile by the cubic B-spline through its samples; the
    car: no longitudinal springs, anti-yaw dampers or offset dampers, which couple pitch in the
    35-DOF car (with the anti-yaw dampers left in, the loads differ by 1.7e-3 of the range and
    the car-body RMS by 0.2 %; starting at rest instead, the car body's start transient differs
    and its RMS is 10x smaller)."""
    hist, _, result, window = pair
    loads = -result.wheel_field("force_z")[window]
    worst = 0.0
    for j in range(4):
        vertical = hist.channels[f"wheel_force_{j + 1}"].data
        worst = max(worst, np.max(np.abs(loads[:, j, 0] - vertical)) / np.ptp(vertical))
        np.testing.assert_allclose(loads[:, j, 1], loads[:, j, 0], rtol=1e-9)
    print(f"wheel-load difference {worst:.1e} of the range")
    assert worst < 1e-3


def test_rail_and_slab_displacements_and_car_body_acceleration_equal_the_vertical_model(pair):
    """Same run: rail (support, mid-span, mid-slab, joint) and slab (mid, end) vertical
    displacement histories within 2e-4 of their largest (measured 1.7e-5), the car-body centre's
    vertical acceleration RMS within 0.5 % (measured 0.05 %)."""
    hist, names, result, window = pair
    worst = max(np.max(np.abs(result.sensor_u[window, i] - hist.channels[k].data))
                / np.max(np.abs(hist.channels[k].data)) for i, k in enumerate(names))
    vertical = hist.channels["car_body_acc_mid"].data
    spatial = result.vehicle_qdd[window, 1]
    rms = np.sqrt(np.mean(spatial ** 2)) / np.sqrt(np.mean(vertical ** 2)) - 1
    print(f"displacement difference {worst:.1e}; car-body RMS {rms:+.2e}")
    assert worst < 2e-4
    assert abs(rms) < 5e-3


def test_element_force_maxima_equal_the_vertical_model(pair):
    """Same run: the largest dynamic fastener and isolator vertical force in the evaluation zone
    (per element its force minus its quasi-static force under the static contact forces at the
    wheels' present positions, then the largest element) equal the vertical model's
    ``fastener_dynamic_force_max`` / ``isolator_dynamic_force_max`` (one rail's share: one
    fastener, half an isolator row - the spatial track's isolators split each row in two)
    within 1e-3 of their range (measured 5.1e-5 and 1.1e-4 of 7.9 kN and 4.9 kN)."""
    hist, _, result, window = pair
    for name, key in (("fastener_vertical", "fastener"), ("isolator_vertical", "isolator")):
        vertical = hist.channels[f"{key}_dynamic_force_max"].data
        spatial = result.element_force_max[name][window]
        error = np.max(np.abs(spatial - vertical)) / np.ptp(vertical)
        print(f"{name}: dynamic maximum difference {error:.1e} of the range {np.ptp(vertical):.0f} N")
        assert error < 1e-3


def test_total_element_forces_equal_the_vertical_model(pair):
    """Same run: the largest TOTAL fastener, isolator and foundation vertical force in the
    evaluation zone (static part included, compression positive) equal the vertical model's
    ``fastener_force_max``, ``isolator_force_max`` and ``foundation_force_max`` in its units: one
    fastener of one rail; one rail's share of an isolator row (here one isolator); the support
    force of one rail's share of a slab (the isolators of its half). Every sample within 2e-4 of
    the vertical model's largest value (measured 1.4e-5, 2.0e-5, 1.7e-5 of 29.5, 26.3 and
    111.8 kN), the largest values within 5e-5 (measured -2.5e-7, -1.6e-6, -3.9e-6)."""
    hist, _, result, window = pair
    for name, key in (("fastener_vertical", "fastener"), ("isolator_vertical", "isolator"),
                      ("foundation_vertical", "foundation")):
        vertical = hist.channels[f"{key}_force_max"].data
        spatial = result.element_force_max[f"{name}_total"][window]
        error = np.max(np.abs(spatial - vertical)) / np.max(vertical)
        peak = np.max(spatial) / np.max(vertical) - 1
        print(f"{name}: total maximum difference {error:.1e} of {np.max(vertical):.0f} N, "
              f"peak {peak:+.1e}")
        assert error < 2e-4
        assert abs(peak) < 5e-5
