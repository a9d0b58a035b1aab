"""The coupled spatial vehicle-track solver (fstcheck.solve.spatial.coupled): static equilibrium
on the deflected seed 002 track, lateral statics, Klingel on a stiff flexible track, errors."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from fstcheck.case import load_case
from fstcheck.contact import geometry as G
from fstcheck.contact import layer as L
from fstcheck.contact import profiles as P
from fstcheck.errors import CaseError, ComputationError
from fstcheck.results import ChannelKey
from fstcheck.solve.spatial.coupled import run_coupled
from fstcheck.solve.spatial.coupled_setup import load_matrix, rail_dof_table
from fstcheck.solve.spatial.coupled_types import CoupledInputs, RailExcitation, TrackSensor
from fstcheck.solve.spatial.rigid_track import free_wheelset, static_start, system_from_vehicle
from fstcheck.track import track_spec_from_case
from fstcheck.track.spatial_assemble import build_spatial_track
from fstcheck.track.spatial_system import SpatialTrackGeometry
from fstcheck.vehicle.spatial import build_spatial_vehicle, static_displacement, wheelset_dofs
from fstcheck.vehicle.spatial_forces import static_equilibrium
from fstcheck.vehicle.spatial_params import SuspensionLayout, spatial_params_from_case

CASE_36 = "cases/seed002-crh6-fst-3.6m.toml"
CASE_48 = "cases/seed002-crh6-fst-4.8m.toml"
E, NU, MU_TREAD, MU_FLANGE = 2.1e11, 0.28, 0.4, 0.25
# CHN60 rail of seed 002 Table 2; torsion constant, heights and the pad roll rate are
# illustrative inputs (as tests/test_track_spatial.py)
GEOMETRY = SpatialTrackGeometry(rail_foot_depth=0.05, rail_head_height=0.126,
                                rail_polar_inertia=7830 * (3.217e-5 + 5.24e-6),
                                fastener_roll_stiffness=5.6e4,
                                rail_torsion_stiffness=205.9e9 / 2.6 * 2.15e-6,
                                isolator_lateral_positions=(-1.0, 1.0),
                                side_isolator_lateral_positions=(-1.0, 1.0))
#: the 35-DOF car with its vertical dynamics those of the 10-DOF vertical car: no longitudinal
#: springs (the bodies have no longitudinal DOF, so height offsets of longitudinal springs add
#: pitch stiffness) and no anti-yaw damping (1e-3 N s/m: longitudinal dampers below the car
#: body's centre of gravity would couple its pitch), plain primary dampers above the axles,
#: secondary dampers at the bogie centres
VERTICAL_LAYOUT = SuspensionLayout(axle_box_arm_longitudinal_stiffness=0.0,
                                   primary_damper_series_stiffness=None,
                                   primary_damper_offset=1.25, secondary_damper_offset=8.75,
                                   anti_yaw_damping=1e-3)


def seed002_track(length: float):
    case = load_case(CASE_48)
    spec = track_spec_from_case(case.track, case.foundation, case.run)
    return build_spatial_track(spec, length, GEOMETRY)


def crh6(layout: SuspensionLayout | None = None):
    params = spatial_params_from_case(load_case(CASE_36).vehicle, layout, file=CASE_36)
    if layout is VERTICAL_LAYOUT:
        params = replace(params, primary_longitudinal_stiffness=0.0,
                         secondary_longitudinal_stiffness=0.0)
    return build_spatial_vehicle(params)


def s1002_layer(radius: float) -> L.ContactLayer:
    setup = G.ContactSetup(P.s1002(), P.uic60(), wheel_radius=radius, flange_back_distance=1.360)
    return L.build_contact_layer(setup, E, NU, MU_TREAD, MU_FLANGE, y_max=0.012, step=1e-4)


def flat_excitation(x0: float, x1: float, dx: float = 0.01) -> RailExcitation:
    n = int(round((x1 - x0) / dx)) + 1
    return RailExcitation(x0=x0, dx=dx, z=np.zeros((n, 2)), y=np.zeros((n, 2)))


def head_sensors(x: np.ndarray) -> tuple[TrackSensor, ...]:
    """Vertical and lateral head displacement of both rails at each x."""
    return tuple(TrackSensor("rail", d, float(xi), side, ChannelKey("rail_disp", d, side=side))
                 for xi in x for side in ("left", "right") for d in ("vertical", "lateral"))


def centre_offsets(layer: L.ContactLayer, n_w: int) -> np.ndarray:
    """Contact offsets from the rail centres of a centred wheelset (m, right +): side x the
    table's rail contact coordinate (field side +) at y = 0."""
    i0 = int(np.argmin(np.abs(layer.table.y)))
    return np.tile([-layer.table.y_rail[0, i0], layer.table.y_rail[1, i0]], n_w)


@pytest.fixture(scope="module")
def static_run():
    """CRH6 standing-start run of 0.02 s at 50 m/s on a 40 m seed 002 4.8 m spatial track."""
    vehicle = crh6()
    system = system_from_vehicle(vehicle)
    layer = s1002_layer(vehicle.params.wheel_radius)
    track = seed002_track(40.0)
    x_start = 14.0
    inp = CoupledInputs(track=track, vehicle=system, layer=layer, speed=50.0, time_step=1e-4,
                        duration=0.02, x_start=x_start, excitation=flat_excitation(-5.0, 60.0),
                        sensors=head_sensors(x_start + system.wheelset_x), record_every=10)
    return vehicle, inp, run_coupled(inp)


def test_static_state_wheel_loads_are_the_car_statics_on_the_deflected_rails(static_run):
    """The coupled static state (seed 002 4.8 m track, CRH6 of seed 002 Table 1, S1002/UIC60):
    its wheel loads are the car's linear statics (reactions of K q = F with the wheelsets held)
    with the wheelsets held where the deflected rails put them (vertical: mean of the two head
    displacements; roll: their difference / 2 l0), within 1e-6 relative (measured 1e-9). Against
    rigid-track statics (``static_equilibrium``) they differ by 2.1e-5: the wheelsets stand on
    rails deflected by different amounts (slab position), and the car's longitudinal springs at
    height offsets (axle-box arms, primary dampers off the axle) make its pitch statics depend
    on that (tolerance 5e-5; with the longitudinal suspension removed see the next test)."""
    vehicle, inp, result = static_run
    loads = -result.wheel_field("force_z")[0]
    rigid = static_equilibrium(vehicle).wheel_loads
    ws = inp.vehicle.wheelset_dofs
    q_held = result.vehicle_q[0]
    fixed = wheelset_dofs()
    q = static_displacement(vehicle.K, vehicle.gravity - vehicle.K[:, fixed] @ q_held[fixed], fixed)
    q[fixed] = q_held[fixed]
    reaction = vehicle.K @ q - vehicle.gravity
    b0, r0 = vehicle.params.rolling_circle_span / 2, vehicle.params.wheel_radius
    held = np.array([[(-reaction[ws[w, 1]] + d) / 2, (-reaction[ws[w, 1]] - d) / 2] for w in range(4)
                     for d in [(reaction[ws[w, 2]] + r0 * reaction[ws[w, 0]]) / b0]])
    error_held = np.max(np.abs(loads - held) / held)
    error_rigid = np.max(np.abs(loads - rigid) / rigid)
    print(f"static wheel loads vs held statics {error_held:.1e}, vs rigid track {error_rigid:.1e}")
    assert error_held < 1e-6
    assert error_rigid < 5e-5
    assert result.info["static_iterations"] < 30


def test_static_deflection_under_the_wheels_is_the_track_statics(static_run):
    """Rail-head displacement under each wheel at t = 0 (sensors at the wheels) equals the
    track's own statics u = K^-1 G f (sparse direct solve) of the recorded contact forces at
    the contact offsets, within 1e-6 of the largest (measured 1e-10): the coupled run starts
    on the statically deflected track."""
    _, inp, result = static_run
    track = inp.track
    wheels = result.wheels[0]
    f = np.stack([-wheels[..., 2], -wheels[..., 3]], axis=-1).ravel()  # on the rails
    xs = inp.x_start + inp.vehicle.wheelset_x
    Gm = load_matrix(track, rail_dof_table(track), xs, centre_offsets(inp.layer, 4))
    u = sla.spsolve(track.K.tocsc(), Gm @ f)
    expected = np.array([track.rail_head_displacement(u, s.side, s.x)[0 if s.direction == "vertical" else 1]
                         for s in inp.sensors])
    error = np.max(np.abs(result.sensor_u[0] - expected)) / np.max(np.abs(expected))
    print(f"static rail deflection error {error:.1e} (largest {np.max(np.abs(expected)) * 1e3:.3f} mm)")
    assert error < 1e-6


def test_static_state_of_a_car_without_longitudinal_suspension_is_the_rigid_track_statics():
    """Car without longitudinal suspension (:data:`VERTICAL_LAYOUT`; statically determinate in
    heave and pitch): the coupled static state's wheel loads equal ``static_equilibrium`` (rigid
    track) within 1e-6 relative (measured 1e-12)."""
    vehicle = crh6(VERTICAL_LAYOUT)
    system = system_from_vehicle(vehicle)
    inp = CoupledInputs(track=seed002_track(40.0), vehicle=system,
                        layer=s1002_layer(vehicle.params.wheel_radius), speed=50.0, time_step=1e-4,
                        duration=1e-3, x_start=14.0, excitation=flat_excitation(-5.0, 60.0),
                        record_every=10)
    result = run_coupled(inp)
    loads = -result.wheel_field("force_z")[0]
    rigid = static_equilibrium(vehicle).wheel_loads
    error = np.max(np.abs(loads - rigid) / rigid)
    print(f"wheel loads vs rigid-track statics {error:.1e}")
    assert error < 1e-6


def test_inputs_that_do_not_fit_raise_case_errors(static_run):
    """A run longer than the track, an excitation shorter than the run, a zero time step, an
    integrator or start the solver does not have: CaseError naming it."""
    _, inp, _ = static_run
    with pytest.raises(CaseError, match="integrator"):
        run_coupled(replace(inp, integrator="rk4"))
    with pytest.raises(CaseError, match="start"):
        run_coupled(inp, start="moving")
    with pytest.raises(CaseError, match="build a longer track"):
        run_coupled(replace(inp, duration=1.0))
    with pytest.raises(CaseError, match="excitation"):
        run_coupled(replace(inp, excitation=flat_excitation(0.0, 20.0)))
    with pytest.raises(CaseError, match="time_step"):
        run_coupled(replace(inp, time_step=0.0))


def test_a_wheelset_beyond_the_table_raises_computation_error():
    """A free wheelset started 15 mm off centre (beyond the 12 mm table) on the flexible track:
    ComputationError naming the time and the wheelset, with advice (exit 3)."""
    layer = s1002_layer(0.43)
    system = free_wheelset(1500.0, 800.0, 800.0)
    q0 = static_start(system, layer, 20.0)
    q0[0] = 0.015
    inp = CoupledInputs(track=seed002_track(20.0), vehicle=system, layer=layer, speed=20.0,
                        time_step=1e-4, duration=0.01, x_start=5.0,
                        excitation=flat_excitation(-5.0, 30.0), q0=q0)
    message = r"t = 0\.0+ s \(wheelset 1\): wheelset lateral displacement 15\.00 mm is outside"
    with pytest.raises(ComputationError, match=message):
        run_coupled(inp)


def test_progress_is_reported_per_chunk_and_the_inputs_stay_unchanged(static_run):
    """``progress(done, total)`` after every chunk of 0.25 s simulated (a 0.6 s run at 1e-4 s, 20 m/s:
    2500, 5000, 6000 of 6000 steps); the run leaves the track's matrices as they were."""
    _, inp, _ = static_run
    before = [m.copy() for m in (inp.track.K, inp.track.M, inp.track.C)]
    calls = []
    run_coupled(replace(inp, duration=0.6, x_start=12.0, speed=20.0),
                progress=lambda d, n: calls.append((d, n)))
    assert calls == [(2500, 6000), (5000, 6000), (6000, 6000)]
    for old, new in zip(before, (inp.track.K, inp.track.M, inp.track.C)):
        assert (old != new).nnz == 0


def test_head_load_matrix_is_the_tracks_head_load_vector(static_run):
    """The solver's head-load columns (unit lateral and vertical force of each wheel at its
    contact offset) equal ``SpatialTrackSystem.rail_head_load_vector`` (Hermite and torsion
    weights, torque F_z e + F_y h) within 1e-12, at positions inside elements and on a node."""
    _, inp, _ = static_run
    track = inp.track
    xs = np.array([12.34, float(track.rail_x[41]), 20.0, 27.77])
    offsets = np.array([0.012, -0.004, 0.0, 0.02, -0.015, 0.003, 0.007, -0.009])
    Gm = load_matrix(track, rail_dof_table(track), xs, offsets).toarray()
    for j in range(8):
        side, x, e = ("left", "right")[j % 2], xs[j // 2], offsets[j]
        np.testing.assert_allclose(Gm[:, 2 * j], track.rail_head_load_vector(side, x, 0.0, 1.0, e),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(Gm[:, 2 * j + 1], track.rail_head_load_vector(side, x, 1.0, 0.0, e),
                                   rtol=0, atol=1e-12)
