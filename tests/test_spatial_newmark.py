"""The coupled spatial solver with the car by average-acceleration Newmark (run.integrator =
"newmark", fstcheck.solve.spatial.coupled_car_newmark) against Zhai's explicit car on the same
runs, time-step convergence of both schemes."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla

from fstcheck.solve.spatial.coupled import run_coupled
from fstcheck.solve.spatial.coupled_types import CoupledInputs, RailExcitation
from fstcheck.solve.spatial.rigid_track import system_from_vehicle
from fstcheck.track.curve import CurveLayout
from fstcheck.vehicle.spatial import dof, wheelset_dofs
from fstcheck.vocab import G as G_ACCEL
from tests.test_spatial_coupled import crh6, flat_excitation, s1002_layer, seed002_track

H = 1e-4
#: irregular rails: vertical 0.5 mm / 5 m + 0.1 mm / 1 m (80 % on the right rail), lateral
#: 0.3 mm / 8 m, ramped in over 5 m ahead of the leading wheel
DX = 0.005


def harmonic_excitation(x_ramp: float) -> RailExcitation:
    x = np.arange(-5.0, 80.0, DX)
    ramp = np.clip((x - x_ramp) / 5.0, 0.0, 1.0)
    z = ramp * (5e-4 * np.sin(2 * np.pi * x / 5.0) + 1e-4 * np.sin(2 * np.pi * x))
    y = ramp * 3e-4 * np.sin(2 * np.pi * x / 8.0)
    return RailExcitation(-5.0, DX, np.stack([z, 0.8 * z], 1), np.stack([y, y], 1))


def indicators(result) -> dict[str, np.ndarray]:
    """Wheel loads P, Q/P, wheelset lateral force H (N, sum over its wheels of the rail's lateral
    force on the wheel) and the car body's lateral and vertical acceleration (m/s^2)."""
    P = -result.wheel_field("force_z")
    Q = result.wheel_field("force_y")
    return {"P": P, "Q/P": Q / P, "H": Q.sum(axis=2), "body_y_acc": result.vehicle_qdd[:, 0],
            "body_z_acc": result.vehicle_qdd[:, 1]}


def error(a: np.ndarray, b: np.ndarray) -> float:
    """Largest difference relative to the range of b."""
    return float(np.max(np.abs(a - b)) / np.ptp(b))


@pytest.fixture(scope="module")
def runs():
    """CRH6 at 50 m/s, 0.3 s on 60 m of the seed 002 4.8 m track over the harmonics: Zhai and
    Newmark at h = 1e-4 s and h/4, recorded every 1 ms."""
    vehicle = crh6()
    system = system_from_vehicle(vehicle)
    x_start = 16.0
    base = CoupledInputs(track=seed002_track(60.0), vehicle=system,
                         layer=s1002_layer(vehicle.params.wheel_radius), speed=50.0, time_step=H,
                         duration=0.3, x_start=x_start,
                         excitation=harmonic_excitation(x_start + system.wheelset_x.max() + 1.0),
                         record_every=10)
    out = {}
    for integrator in ("zhai", "newmark"):
        for h in (H, H / 4):
            inp = replace(base, integrator=integrator, time_step=h, record_every=int(round(1e-3 / h)))
            out[integrator, h] = run_coupled(inp)
    return out


#: largest Newmark - Zhai difference at h = 1e-4 s relative to the indicator's range (measured
#: 1.8e-4, 2.5e-4, 3.4e-4, 7.1e-6, 6.8e-5)
AGREEMENT = {"P": 5e-4, "Q/P": 1e-3, "H": 1e-3, "body_y_acc": 3e-5, "body_z_acc": 3e-4}


@pytest.mark.slow
def test_newmark_car_agrees_with_zhai_within_their_time_step_errors(runs):
    """Reference: the Zhai run at h/4 (h = 1e-4 s). Newmark's error at h is of the order of
    Zhai's (below 1.5 times it; measured 0.57 - 1.04 times: both between first and second order,
    the rail's curvature jumps at the fasteners and FE nodes, docs/spatial-coupled.md); the
    Newmark - Zhai difference falls by more than 8 from h to h/4 (second order gives 16;
    measured 11.5 - 17), so both converge to one solution, and at h it is below AGREEMENT
    (0.03 - 1.4 of the schemes' own errors at h: 1.8e-4 - 6.5e-3 of the range)."""
    ref = indicators(runs["zhai", H / 4])
    zhai, newmark, newmark_fine = (indicators(runs[k]) for k in
                                   (("zhai", H), ("newmark", H), ("newmark", H / 4)))
    for name in ref:
        e_z, e_n = error(zhai[name], ref[name]), error(newmark[name], ref[name])
        between, fine = error(newmark[name], zhai[name]), error(newmark_fine[name], ref[name])
        print(f"{name}: Zhai {e_z:.2e}, Newmark {e_n:.2e} (at h against Zhai h/4); "
              f"Newmark-Zhai at h {between:.2e}, at h/4 {fine:.2e}")
        assert e_n < 1.5 * e_z
        assert between / fine > 8
        assert between < AGREEMENT[name]


@pytest.mark.slow
def test_newmark_run_reports_its_integrator_and_the_contact_solve(runs):
    """The solver facts name the integrator; the contact solve (forces and the car's contact
    forces together) takes about as many iterations and Jacobians as Zhai's (measured 3.0
    iterations and 1 Jacobian per step for both)."""
    zhai, newmark = runs["zhai", H], runs["newmark", H]
    assert (zhai.info["integrator"], newmark.info["integrator"]) == ("zhai", "newmark")
    steps = newmark.info["steps"]
    print({k: newmark.info[k] / steps for k in ("newton_iterations", "contact_jacobians")})
    assert newmark.info["newton_iterations"] <= 1.1 * zhai.info["newton_iterations"]
    assert newmark.info["contact_jacobians"] <= 1.1 * zhai.info["contact_jacobians"]
    assert newmark.info["stop_branch_steps"] == 0


def undamped(system):
    """The car without its dampers (viscous and Maxwell)."""
    n = system.n_dofs
    return replace(system, C=np.zeros((n, n)), maxwell_rows=np.zeros((0, n)),
                   maxwell_series_stiffness=np.zeros(0), maxwell_damping=np.zeros(0))


def bounce_mode(system) -> tuple[float, np.ndarray]:
    """Frequency (Hz) and shape (car body vertical 1) of the car body's bounce on the suspension
    with the wheelsets held: the undamped mode of K, M over the other DOFs with the largest
    car-body vertical share."""
    n, free = system.n_dofs, np.setdiff1d(np.arange(system.n_dofs), wheelset_dofs())
    w2, phi = sla.eigh(system.K[np.ix_(free, free)], np.diag(system.mass[free]))
    iz = list(free).index(dof("car_body", 1, "vertical"))
    k = int(np.argmax(np.abs(phi[iz]) / np.linalg.norm(phi, axis=0)))
    mode = np.zeros(n)
    mode[free] = phi[:, k] / phi[iz, k]
    return float(np.sqrt(w2[k]) / (2 * np.pi)), mode


def free_vibration(system, h: float, duration: float, amplitude: float,
                   integrator: str = "newmark"):
    """The car at 20 m/s on flat rails of the seed 002 track, started from its static state
    with the car body ``amplitude`` m into its bounce mode; (static q, result)."""
    speed = 20.0
    inp = CoupledInputs(track=seed002_track(40.0 + speed * duration), vehicle=system,
                        layer=s1002_layer(0.43), speed=speed, time_step=h, duration=duration,
                        x_start=15.0, excitation=flat_excitation(-5.0, 60.0 + speed * duration),
                        record_every=1, integrator=integrator)
    q_static = run_coupled(replace(inp, duration=h)).vehicle_q[0]
    _, mode = bounce_mode(system)
    return q_static, run_coupled(replace(inp, q0=q_static + amplitude * mode))


def zero_crossings(t: np.ndarray, z: np.ndarray) -> np.ndarray:
    s = np.flatnonzero(np.diff(np.sign(z)) != 0)
    return t[s] - z[s] * (t[s + 1] - t[s]) / (z[s + 1] - z[s])


def test_free_bounce_of_the_undamped_car_is_at_its_analytic_frequency_and_does_not_grow():
    """The undamped CRH6 (dampers removed) started 5 mm into its car-body bounce mode, 2.5 s at
    h = 1e-3 s (Newmark is unconditionally stable; 1350 steps per period): the period from the
    zero crossings of the car body's vertical displacement is that of the eigenvalue problem
    K phi = w^2 M phi with the wheelsets held (0.743 Hz) within 5e-4 (measured 8.6e-5: the
    wheelsets stand on the flexible track and the Hertz springs, not held); average-acceleration
    Newmark adds no damping and no energy (period error (w h)^2 / 12 = 2e-6): the half-cycle
    amplitudes stay within 2 % below the start (the track's damping takes a little; measured
    1.9 %) and never exceed it."""
    system = undamped(system_from_vehicle(crh6()))
    f_held, _ = bounce_mode(system)
    q_static, result = free_vibration(system, 1e-3, 2.5, 5e-3)
    z = result.vehicle_q[:, dof("car_body", 1, "vertical")] - q_static[dof("car_body", 1, "vertical")]
    crossings = zero_crossings(result.time, z)
    f = 1.0 / (2.0 * np.mean(np.diff(crossings)))
    halves = [np.max(np.abs(z[(result.time > a) & (result.time < b)]))
              for a, b in zip(crossings[:-1], crossings[1:])]
    print(f"bounce {f:.5f} Hz against {f_held:.5f} Hz ({f / f_held - 1:+.1e}); half-cycle "
          f"amplitudes {np.round(np.array(halves) * 1e3, 4)} mm")
    assert len(crossings) >= 3
    assert f == pytest.approx(f_held, rel=5e-4)
    assert max(halves) <= 5e-3
    assert min(halves) >= 0.98 * 5e-3


@pytest.mark.slow
def test_emergency_springs_engaged_in_the_bounce_keep_newmarks_relation_and_zhais_path():
    """The undamped bounce of the last test (5 mm, 1.5 s) with the emergency springs' free play
    cut from 36 mm to 2 mm, so that they engage (13.7 MN/m) in every downward half-cycle: the
    bump stops are exact on their branch (the step repeated on a change), so the recorded
    states satisfy the average-acceleration relation q_n+1 - 2 q_n + q_n-1 = h^2/4 (qdd_n+1 +
    2 qdd_n + qdd_n-1), qdd from the equations of motion with the stop's force at q_n+1, to
    2e-10 of h^2 max|qdd| over all DOFs (measured 2.2e-11 at h = 1e-3 s; Zhai's path does not:
    2.5e-2), and the
    car body's path agrees with Zhai's at h = 2.5e-4 s within 3 % of the amplitude at
    h = 1e-3 s (measured 1.5 %) and 0.3 % at h = 2.5e-4 s (measured 0.14 %)."""
    system = undamped(system_from_vehicle(crh6()))
    gap = np.where(system.stop_compression_only, 2e-3, system.stop_clearance)
    stopped = replace(system, stop_clearance=gap)
    iz = dof("car_body", 1, "vertical")
    runs = {(k, h): free_vibration(stopped, h, 1.5, 5e-3, k)[1]
            for k, h in (("newmark", 1e-3), ("newmark", 2.5e-4), ("zhai", 2.5e-4))}
    coarse = runs["newmark", 1e-3]
    q, a, h = coarse.vehicle_q, coarse.vehicle_qdd, 1e-3
    engaged = (q @ stopped.stop_rows.T - stopped.stop_reference > gap).sum(axis=0)
    relation = (q[2:] - 2 * q[1:-1] + q[:-2]) - h * h / 4 * (a[2:] + 2 * a[1:-1] + a[:-2])
    relation = np.max(np.abs(relation)) / (h * h * np.max(np.abs(a)))
    ref = runs["zhai", 2.5e-4]
    paths = {k: np.max(np.abs(np.interp(ref.time, r.time, r.vehicle_q[:, iz]) - ref.vehicle_q[:, iz]))
             / 5e-3 for k, r in runs.items()}
    print(f"engaged steps per stop {engaged}, Newmark relation {relation:.1e}, paths {paths}, "
          f"stop branch steps {coarse.info['stop_branch_steps']}")
    assert engaged[stopped.stop_compression_only].min() > 100
    assert relation < 2e-10
    assert paths["newmark", 1e-3] < 0.03
    assert paths["newmark", 2.5e-4] < 3e-3


@pytest.mark.slow
def test_newmark_car_in_a_curve_with_flange_contact():
    """CRH6 entering R 1000 m with 100 mm cant (20 m transition) at the speed of 0.5 m/s^2
    unbalanced lateral acceleration (34 m/s), flat rails, 0.3 s: flange contact and steps at
    the tread/flange friction switch (set-valued there, so the largest differences sit at those
    steps), the curve's per-step loads and suspension offsets in both schemes. Against Zhai at
    h/4 Newmark's errors in P, Q/P, H and the car-body accelerations at h = 1e-4 s are below
    1.5 times Zhai's (measured 0.98 - 1.05 times; 6.0e-2, 7.0e-2, 4.7e-2 of the range for the
    wheel forces, at the switch steps), and the car-body accelerations of the two agree within
    2e-4 of their range (measured 2.0e-5, 2.3e-5)."""
    radius, cant = 1000.0, 0.1
    layout = CurveLayout(tangent_in=0.0, transition_in=20.0, circular=500.0, transition_out=0.0,
                         radius=radius, cant=cant)
    phi = float(layout.cant_angle(100.0))
    speed = math.sqrt(radius * (0.5 + G_ACCEL * math.sin(phi)) / math.cos(phi))
    vehicle = crh6()
    duration = 0.3
    base = CoupledInputs(track=seed002_track(50.0 + speed * duration),
                         vehicle=system_from_vehicle(vehicle),
                         layer=s1002_layer(vehicle.params.wheel_radius), speed=speed,
                         time_step=H, duration=duration, x_start=15.0,
                         excitation=flat_excitation(-5.0, 60.0 + speed * duration), curve=layout)
    runs = {(k, h): indicators(run_coupled(replace(base, integrator=k, time_step=h,
                                                   record_every=int(round(1e-3 / h)))))
            for k, h in (("zhai", H), ("newmark", H), ("zhai", H / 4))}
    ref = runs["zhai", H / 4]
    for name in ref:
        e_z, e_n = error(runs["zhai", H][name], ref[name]), error(runs["newmark", H][name], ref[name])
        between = error(runs["newmark", H][name], runs["zhai", H][name])
        print(f"{name}: Zhai {e_z:.2e}, Newmark {e_n:.2e}, Newmark-Zhai {between:.2e}")
        assert e_n < 1.5 * e_z
        if name.startswith("body"):
            assert between < 2e-4


@pytest.mark.slow
def test_newmark_car_on_the_moving_window():
    """CRH6 at 50 m/s, 0.6 s (30 m: several window shifts) over the 0.5 mm / 5 m vertical (80 %
    right) and 0.3 mm / 8 m lateral harmonics: a 95 m moving window against the 120 m full
    track, with each car integrator. The window's wheel-load error is the same with the Newmark
    car as with Zhai's (within 5 %; measured 3.376e-3 against 3.385e-3 of the range) and below
    5e-3 of the range."""
    vehicle = crh6()
    x = np.arange(-5.0, 160.0, DX)
    ramp = np.clip((x - 55.0) / 5.0, 0.0, 1.0)
    z, y = ramp * 5e-4 * np.sin(2 * np.pi * x / 5.0), ramp * 3e-4 * np.sin(2 * np.pi * x / 8.0)
    full = CoupledInputs(track=seed002_track(120.0), vehicle=system_from_vehicle(vehicle),
                         layer=s1002_layer(vehicle.params.wheel_radius), speed=50.0,
                         time_step=H, duration=0.6, x_start=40.0,
                         excitation=RailExcitation(-5.0, DX, np.stack([z, 0.8 * z], 1),
                                                   np.stack([y, y], 1)),
                         record_every=10)
    errors = {}
    for integrator in ("zhai", "newmark"):
        inp = replace(full, integrator=integrator)
        loads = [-run_coupled(i).wheel_field("force_z")
                 for i in (inp, replace(inp, track=seed002_track(95.0), moving_window=True))]
        errors[integrator] = error(loads[1], loads[0])
    print(f"window vs full track, wheel loads: {errors} of the range")
    assert errors["newmark"] == pytest.approx(errors["zhai"], rel=0.05)
    assert errors["newmark"] < 5e-3
