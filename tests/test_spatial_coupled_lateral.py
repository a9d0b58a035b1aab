"""The coupled spatial solver in lateral motion: a guided wheelset in a steady curve on the seed
002 track, Klingel's wavelength on a stiff flexible track, time-step convergence."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from test_spatial_coupled import (GEOMETRY, crh6, flat_excitation, head_sensors, s1002_layer,
                                  seed002_track)

from fstcheck.contact import geometry as G
from fstcheck.contact import layer as L
from fstcheck.contact import profiles as P
from fstcheck.contact.conicity import conicity_by_harmonic_linearisation
from fstcheck.results import ChannelKey
from fstcheck.solve.spatial.coupled import run_coupled
from fstcheck.solve.spatial.coupled_setup import load_matrix, rail_dof_table
from fstcheck.solve.spatial.coupled_types import CoupledInputs, RailExcitation, TrackSensor
from fstcheck.solve.spatial.rigid_track import (RigidTrackSystem, curve_inputs, free_wheelset,
                                                run_rigid_track, static_start,
                                                system_from_vehicle)
from fstcheck.track.curve import CurveLayout
from fstcheck.track.spatial_assemble import build_spatial_track
from fstcheck.track.spec import RailSpec, TrackSpec
from fstcheck.vocab import G as G_ACCEL


def guided_wheelset(mass: float, k_lateral: float, c_lateral: float, k_yaw: float,
                    c_yaw: float) -> RigidTrackSystem:
    """A wheelset of ``mass`` kg (roll and yaw inertia 0.5 m kg m^2) held by a lateral spring and
    damper (N/m, N s/m) and a yaw spring and damper (N m/rad, N m s/rad) to a frame that follows
    the track: a quarter car whose lateral statics settle within ~0.3 s."""
    n = 5
    empty = np.zeros((0, n))
    return RigidTrackSystem(
        mass=np.array([mass, mass, 0.5 * mass, 150.0, 0.5 * mass]),
        K=np.diag([k_lateral, 0.0, 0.0, 0.0, k_yaw]), C=np.diag([c_lateral, 0.0, 0.0, 0.0, c_yaw]),
        maxwell_rows=empty, maxwell_series_stiffness=np.zeros(0), maxwell_damping=np.zeros(0),
        stop_rows=empty, stop_stiffness=np.zeros(0), stop_clearance=np.zeros(0),
        stop_compression_only=np.zeros(0, bool), stop_reference=np.zeros(0), body_x=np.zeros(1),
        wheelset_dofs=np.arange(5)[None, :])


@pytest.fixture(scope="module")
def curving():
    """7 t guided wheelset, S1002/UIC60, R = 1000 m with 100 mm cant from the start, at the speed
    of 0.5 m/s^2 unbalanced lateral acceleration (34 m/s), 0.6 s on the seed 002 4.8 m track;
    head sensors at x = 22 m, which the wheelset passes at t = 0.5 s."""
    radius, cant = 1000.0, 0.1
    layout = CurveLayout(tangent_in=0.0, transition_in=0.0, circular=500.0, transition_out=0.0,
                         radius=radius, cant=cant)
    phi = float(layout.cant_angle(10.0))
    speed = math.sqrt(radius * (0.5 + G_ACCEL * math.sin(phi)) / math.cos(phi))
    system = guided_wheelset(7000.0, 1e6, 3e4, 5e6, 3e4)
    inp = CoupledInputs(track=seed002_track(30.0), vehicle=system, layer=s1002_layer(0.43),
                        speed=speed, time_step=1e-4, duration=0.6, x_start=5.0,
                        excitation=flat_excitation(-5.0, 60.0), curve=layout, record_every=10,
                        sensors=head_sensors(np.array([22.0])))
    return inp, run_coupled(inp)


@pytest.mark.slow
def test_steady_curving_lateral_forces_balance_the_unbalanced_load(curving):
    """Newton in the steady curve: the wheels' lateral contact forces (through the flexible
    track) plus the guiding spring balance the track-frame lateral load m (V^2/R cos phi -
    g sin phi) = m a_nc (Iwnicki 2006, steady curving; ``curve_inputs``): mean over the settled
    0.35 ... 0.6 s within 2 % of m a_nc (measured +0.26 %; the fastener passing at 57 Hz and the
    slab passing at 7 Hz modulate the forces by ~5 %)."""
    inp, result = curving
    system = inp.vehicle
    steady = result.time >= 0.35
    load = float(curve_inputs(system, inp.curve, inp.speed, inp.x_start, np.array([0.5]))[0][0, 0])
    balance = (result.wheel_field("force_y").sum(axis=(1, 2))
               - system.K[0, 0] * result.vehicle_q[:, 0])[steady].mean()
    print(f"lateral balance {balance:.0f} N against m a_nc {-load:.0f} N ({balance / -load - 1:+.2%})")
    assert balance == pytest.approx(-load, rel=0.02)


@pytest.mark.slow
def test_rail_head_displacement_under_the_wheel_follows_the_track_statics(curving):
    """When the wheelset passes the head sensors (x = 22 m, t = 0.5 s) their displacements equal
    the track's statics K^-1 G f of the recorded contact forces (at the contact offsets from the
    table at the recorded lateral position): vertical within 1 % (measured 0.3 %, 0.6 %), lateral
    within 5 % (measured 1.6 %, 2.9 %: the moving lateral load excites the slab's lateral mode on
    its isolators, ~12 Hz, the statics leave out the track's inertia and damping forces)."""
    inp, result = curving
    track, layer = inp.track, inp.layer
    k = int(np.argmin(np.abs(result.car_x - 22.0)))
    wheels = result.wheels[k, 0]
    y_rel, tab = wheels[0, 5], layer.table
    offsets = np.array([-np.interp(-y_rel, tab.y, tab.y_rail[0]), np.interp(-y_rel, tab.y, tab.y_rail[1])])
    f = np.stack([-wheels[:, 2], -wheels[:, 3]], axis=-1).ravel()
    Gm = load_matrix(track, rail_dof_table(track), np.array([result.car_x[k]]), offsets)
    u = sla.spsolve(track.K.tocsc(), Gm @ f)
    static = np.array([track.rail_head_displacement(u, s.side, s.x)[0 if s.direction == "vertical" else 1]
                       for s in inp.sensors])
    error = result.sensor_u[k] / static - 1
    print(f"head displacement / statics - 1 (left v, left y, right v, right y): {error}")
    vertical = np.array([s.direction == "vertical" for s in inp.sensors])
    assert np.all(np.abs(error[vertical]) < 0.01)
    assert np.all(np.abs(error[~vertical]) < 0.05)


def _stiff_track(length: float):
    """Rails on fasteners on a rigid base, 0.6 m spacing, fastener rates 100x seed 002 Table 2
    (vertical 3e9 N/m, lateral 2e9 N/m, roll 5.6e6 N m/rad): the rails barely move or roll
    under the wheelset. (With the roll rate left at 5.6e4 N m/rad, the rails' roll under the
    load transfer of the hunting wheelset moves the heads' mean by 2.5 % of the wheelset's
    amplitude and the wavelength grows by 5 %: a real effect of a torsionally soft track.)"""
    e, g = 205.9e9, 205.9e9 / 2.6
    spec = TrackSpec(bed="monolithic", rail=RailSpec(EI=e * 3.217e-5, mass_per_length=60.64,
                                                     EI_lateral=e * 5.24e-6, GJ=g * 2.15e-6),
                     fastener_spacing=0.6, fastener_stiffness=3e9, fastener_damping=0.0,
                     fastener_lateral_stiffness=2e9, rails=2)
    return build_spatial_track(spec, length, replace(GEOMETRY, fastener_roll_stiffness=5.6e6))


def _coned_layer(r0: float) -> L.ContactLayer:
    setup = G.ContactSetup(P.conical_wheel(0.05), P.circular_rail(0.3), wheel_radius=r0,
                           rolling_circle_span=None, rail_inclination=0.0)
    return L.build_contact_layer(setup, 2.1e11, 0.28, 0.4, 0.25, y_max=0.012, step=1e-4)


def _wavelength(t: np.ndarray, y: np.ndarray, speed: float) -> float:
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    crossings = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    assert len(crossings) >= 2
    return speed * float(np.mean(np.diff(crossings)))


@pytest.mark.slow
def test_klingel_wavelength_on_a_stiff_flexible_track():
    """A free coned wheelset (1500 kg, 1:20 cones on a 300 mm crowned rail, 2 mm initial offset,
    10 m/s) on a stiff flexible track runs Klingel's kinematic wavelength: equal to the rigid-track
    run's (``run_rigid_track``, same wheelset and layer) within 2 % (measured +0.5 %), and that
    one 2 pi sqrt(r0 l0 / lambda_e) (Klingel 1883) within 2 % as the rigid-track test states."""
    r0, speed, duration = 0.46, 10.0, 4.0
    layer = _coned_layer(r0)
    system = free_wheelset(1500.0, 800.0, 800.0)
    q0 = static_start(system, layer, speed)
    q0[0] = 2.0e-3
    rigid = run_rigid_track(system, layer, speed, duration, step=2e-4, q0=q0, record_every=5)
    track = _stiff_track(48.0)
    inp = CoupledInputs(track=track, vehicle=system, layer=layer, speed=speed, time_step=2e-4,
                        duration=duration, x_start=3.0, excitation=flat_excitation(-5.0, 60.0),
                        record_every=5, q0=q0)
    coupled = run_coupled(inp)
    lam_rigid = _wavelength(rigid.time, rigid.q[:, 0], speed)
    lam_flex = _wavelength(coupled.time, coupled.vehicle_q[:, 0], speed)
    table = layer.table
    lam_e = float(conicity_by_harmonic_linearisation(table.y, table.delta_r,
                                                     np.array([np.abs(rigid.q[:, 0]).max()]))[0])
    l0 = float(layer.step_python(0.0, speed)[0]["half_spacing"][0])
    klingel = 2 * math.pi * math.sqrt(r0 * l0 / lam_e)
    print(f"wavelength rigid {lam_rigid:.3f} m, flexible {lam_flex:.3f} m "
          f"({lam_flex / lam_rigid - 1:+.2%}), Klingel {klingel:.3f} m")
    assert lam_flex == pytest.approx(lam_rigid, rel=0.02)
    assert lam_rigid == pytest.approx(klingel, rel=0.02)


@pytest.mark.slow
def test_time_step_convergence_of_the_wheel_loads_on_a_harmonic():
    """A free 1500 kg wheelset at 20 m/s over a 0.02 mm / 0.5 m harmonic on both rails (40 Hz, the
    load varies by ~30 %, no loss of contact) on the seed 002 track, 0.2 s: wheel loads at
    h = 2e-4 and 1e-4 s against h = 5e-5 s differ by 8.4e-4 and 2.3e-4 of the load range
    (tolerances 5e-3, 2e-3). The ratio is 3.7 (5 for second order, 3 for first): Zhai's car and
    Newmark's track are second order, but the rail under a moving wheel is not smooth in time -
    the rail's curvature jumps at the discrete fasteners and the FE nodes (cubic Hermite), so
    the contact acceleration jumps each time the wheel passes one (every 15 ms); the rigid-track
    run of the same wheelset converges at second order (ratio 5). (With the rail inputs
    interpolated linearly instead of by the B-spline the ratio was 2.6.)"""
    loads = {}
    track = seed002_track(20.0)
    x = np.arange(-5.0, 30.0, 0.002)
    ramp = np.clip((x - 5.0) / 1.0, 0.0, 1.0)
    z = 2e-5 * np.sin(2 * np.pi * x / 0.5) * (0.5 - 0.5 * np.cos(np.pi * ramp))
    exc = RailExcitation(-5.0, 0.002, np.stack([z, z], 1), np.zeros((len(x), 2)))
    system = free_wheelset(1500.0, 800.0, 800.0)
    for h in (2e-4, 1e-4, 5e-5):
        inp = CoupledInputs(track=track, vehicle=system, layer=s1002_layer(0.43), speed=20.0,
                            time_step=h, duration=0.2, x_start=5.0, excitation=exc,
                            record_every=int(round(1e-3 / h)))
        loads[h] = -run_coupled(inp).wheel_field("force_z")[:, 0, 0]
    span = np.ptp(loads[5e-5])
    coarse, fine = (np.max(np.abs(loads[h] - loads[5e-5])) / span for h in (2e-4, 1e-4))
    print(f"time-step errors {coarse:.2e} (2e-4 s), {fine:.2e} (1e-4 s), ratio {coarse / fine:.1f}")
    assert coarse < 5e-3
    assert fine < 2e-3
    assert coarse / fine > 2.5


@pytest.mark.slow
def test_moving_window_matches_the_full_track():
    """CRH6 at 50 m/s over vertical (0.5 mm / 5 m + 0.1 mm / 1 m, 80 % on the right rail) and
    lateral (0.3 mm / 8 m) harmonics, 1.2 s, on the seed 002 track: a 95 m moving window (30 m
    behind the car, 45 m ahead) against the 140 m full track. Wheel loads within 3e-3 of their
    range (measured 1.8e-3), rail and slab vertical displacement within 1e-4 of the largest
    (measured 2.0e-5), rail lateral displacement 3e-3 (measured 1.05e-3), element maxima
    (dynamic and total, fastener, isolator and foundation) within 5e-3 of their range (measured
    2.9e-3), rail vertical acceleration RMS within 1 %
    (measured 0.35 %). The rail's lateral acceleration RMS: +1.75 % (not asserted; +12.5 % with
    the window's former free rear end, first read as the clamped front's effect)."""
    vehicle = crh6()
    system = system_from_vehicle(vehicle)
    dx = 0.005
    x = np.arange(-5.0, 160.0, dx)
    ramp = np.clip((x - 5.0) / 5.0, 0.0, 1.0)
    z = ramp * (5e-4 * np.sin(2 * np.pi * x / 5.0) + 1e-4 * np.sin(2 * np.pi * x))
    y = ramp * 3e-4 * np.sin(2 * np.pi * x / 8.0)
    sensors = (tuple(TrackSensor("rail", "vertical", 91.3, s, ChannelKey("rail_disp", side=s))
                     for s in ("left", "right"))
               + (TrackSensor("slab", "vertical", 92.0, None, ChannelKey("slab_disp")),
                  TrackSensor("rail", "lateral", 91.3, "left",
                              ChannelKey("rail_disp", "lateral", side="left"))))
    full_inputs = CoupledInputs(track=seed002_track(140.0), vehicle=system,
                                layer=s1002_layer(vehicle.params.wheel_radius), speed=50.0,
                                time_step=1e-4, duration=1.2, x_start=40.0,
                                excitation=RailExcitation(-5.0, dx, np.stack([z, 0.8 * z], 1),
                                                          np.stack([y, y], 1)),
                                sensors=sensors, evaluation_zone=(70.0, 100.0), record_every=10)
    full = run_coupled(full_inputs)
    window = run_coupled(replace(full_inputs, track=seed002_track(95.0), moving_window=True))
    loads_f, loads_w = (-r.wheel_field("force_z") for r in (full, window))
    load_error = np.max(np.abs(loads_f - loads_w)) / np.ptp(loads_f)
    disp = [np.max(np.abs(full.sensor_u[:, i] - window.sensor_u[:, i]))
            / np.max(np.abs(full.sensor_u[:, i])) for i in range(4)]
    maxima = max(np.max(np.abs(full.element_force_max[k] - window.element_force_max[k]))
                 / np.ptp(full.element_force_max[k]) for k in full.element_force_max)
    rms = [np.sqrt(np.mean(window.sensor_a[:, i] ** 2) / np.mean(full.sensor_a[:, i] ** 2)) - 1
           for i in range(4)]
    print(f"window vs full: loads {load_error:.1e}, displacements {np.round(disp, 6)}, maxima "
          f"{maxima:.1e}, acceleration RMS {np.round(rms, 4)}; DOFs {window.info['dofs']} vs "
          f"{full.info['dofs']}")
    assert load_error < 3e-3
    assert max(disp[:3]) < 1e-4
    assert disp[3] < 3e-3
    assert maxima < 5e-3
    assert max(abs(r) for r in rms[:3]) < 0.01
