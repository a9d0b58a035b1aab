"""The coupled spatial vehicle-track solver: the 35-DOF car (:mod:`.rigid_track`), the spatial
FE track (:mod:`fstcheck.track.spatial_system`) and the wheel-rail contact layer
(:mod:`fstcheck.contact.layer`) in the time domain (scheme, derivation and limits:
docs/spatial-coupled.md; compiled steps: :mod:`.coupled_kernel`).

Per step: Zhai's explicit predictor of the car (Zhai 1996, IJNME 39:4199, eq. (1)); Newmark's
average-acceleration predictor of the track (Newmark 1959) u* = K_eff^-1 r; the contact forces
of every wheel on its rail head (lateral, vertical) solved implicitly through the track's
flexibility, f = Phi(r* + A f), A = G^T K_eff^-1 G; the track corrector u = u* + K_eff^-1 G f
and the car's accelerations with the forces equal and opposite. ``integrator = "newmark"``: the car
by average-acceleration Newmark instead, its flexibility at the wheelsets joining the track's in
the contact solve (:mod:`.coupled_car_newmark`). The run starts from the static equilibrium of
the car on the statically deflected track (:func:`static_state`).
"""
from __future__ import annotations

import math
import time as clock
from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from fstcheck.errors import CaseError, ComputationError
from fstcheck.contact.layer import FORCE, WHEEL_COLUMN, check_status
from fstcheck.solve.spatial import coupled_car_newmark as cnk
from fstcheck.solve.spatial import coupled_kernel as ck
from fstcheck.solve.spatial.coupled_setup import (element_groups, load_matrix, rail_dof_table,
                                                  sensor_rows)
from fstcheck.solve.spatial.coupled_structs import (ContactArrays, Records, State, TrackArrays,
                                                    Work)
from fstcheck.solve.spatial.coupled_types import (WHEEL_RECORD, CoupledInputs, CoupledResult,
                                                  Progress)
from fstcheck.solve.spatial.rigid_track import curve_inputs, static_start, tangent_load
from fstcheck.solve.spatial.coupled_band import solve_split
from fstcheck.solve.time.banded import band_solve_generic, factor_rows, split_factor
from fstcheck.solve.time.excitation import spline_coefficients
from fstcheck.solve.time.timeline import FRONT_CLAMP_STIFFNESS, rear_boundary

#: placeholder of the mass matrix's partition on a full track (no window shifts)
_NO_SPLIT = (np.zeros((1, 1)), np.ones(1), np.zeros((1, 1)), np.ones(1), np.zeros((0, 0)),
             np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((1, 0)), 1, np.zeros((1, 0)), 0)
#: simulated time between progress callbacks (s)
CHUNK_TIME = 0.25
#: distance (m) around the train within which the element-force maxima are taken
MAXIMA_REACH = 20.0
#: relative change of the contact forces that ends the static iteration
STATIC_TOLERANCE = 1e-10
#: Newton tolerance of the contact forces relative to the largest static wheel load
NEWTON_TOLERANCE = 1e-9
#: largest residual (relative to the static wheel load) accepted where a wheel's contact sits at
#: the tread/flange friction switch (:func:`.coupled_contact.contact_solve`)
SWITCH_RESIDUAL = 0.25


def _check_inputs(inp: CoupledInputs) -> int:
    for name in ("speed", "time_step", "duration"):
        value = getattr(inp, name)
        if not (math.isfinite(value) and value > 0):
            raise CaseError(f"expected a positive {name}, got {value!r}", key=name)
    if inp.record_every < 1:
        raise CaseError(f"expected record_every >= 1, got {inp.record_every}", key="record_every")
    if inp.integrator not in ("zhai", "newmark"):
        raise CaseError(f"unknown integrator {inp.integrator!r} (zhai | newmark)",
                        key="run.integrator")
    n_steps = int(round(inp.duration / inp.time_step))
    xw = inp.vehicle.wheelset_x
    first, last = inp.x_start + xw.min(), inp.x_start + inp.speed * n_steps * inp.time_step + xw.max()
    rx = inp.track.rail_x
    if inp.moving_window:
        _check_window(inp)
    elif first < rx[0] or last > rx[-1]:
        raise CaseError(f"the wheels run over x = {first:g} ... {last:g} m, the track model covers "
                        f"{rx[0]:g} ... {rx[-1]:g} m: build a longer track", key="track length")
    ex = inp.excitation
    x_end = ex.x0 + ex.dx * (ex.z.shape[0] - 1)
    if first < ex.x0 or last > x_end or ex.z.shape != ex.y.shape or ex.z.shape[1] != 2:
        raise CaseError(f"the rail excitation covers x = {ex.x0:g} ... {x_end:g} m with z {ex.z.shape},"
                        f" y {ex.y.shape}; the wheels run over {first:g} ... {last:g} m",
                        key="excitation")
    return n_steps


def _check_window(inp: CoupledInputs) -> None:
    """A moving window needs whole cells, at least 3 of them, and the car inside at the start."""
    tr = inp.track
    if not (tr.n_cells >= 3 and tr.period > 0 and tr.cell_dofs > 0):
        raise CaseError(f"a moving window needs a track of at least 3 whole cells, got "
                        f"{tr.n_cells} (period {tr.period:g} m)", key="run.moving_window")
    xw = inp.x_start + inp.vehicle.wheelset_x
    if xw.min() < tr.rail_x[0] or xw.max() + tr.period > tr.rail_x[-1]:
        raise CaseError(f"the car (wheels at {xw.min():g} ... {xw.max():g} m) and one cell ahead "
                        f"of it do not fit in the window (0 ... {tr.rail_x[-1]:g} m)",
                        key="run.moving_window")


def _vehicle_arrays(inp: CoupledInputs, n_steps: int):
    """The rigid-track kernel's vehicle tuple (tangent or curve loads) and the curvature rows."""
    s = inp.vehicle
    n_w = s.wheelset_dofs.shape[0]
    if inp.curve is None:
        load = tangent_load(s)
        q_c = qd_c = np.zeros((1, s.n_dofs))
        curvature = np.zeros((1, n_w))
    else:
        t = np.arange(n_steps + 1) * inp.time_step
        load, q_c, qd_c, curvature = curve_inputs(s, inp.curve, inp.speed, inp.x_start, t)
    V = (1.0 / s.mass, s.K, s.C, s.maxwell_rows, s.stop_rows, s.stop_stiffness, s.stop_clearance,
         s.stop_reference, s.stop_compression_only, load, q_c, qd_c,
         s.wheelset_dofs.astype(np.int64), s.wheelset_dofs[:, 3].astype(np.int64))
    return V, np.ascontiguousarray(curvature)


def _sparse(M, C) -> dict[str, np.ndarray]:
    """M as CSR and C as COO arrays for :func:`.coupled_band.newmark_rhs` (duplicates summed,
    zeros dropped)."""
    M, C = sp.csr_matrix(M, copy=True), sp.csr_matrix(C, copy=True)
    for A in (M, C):
        A.sum_duplicates()
        A.eliminate_zeros()
    c = C.tocoo()
    return {"m_ptr": M.indptr.astype(np.int64), "m_idx": M.indices.astype(np.int64),
            "m_val": M.data.astype(float), "c_row": c.row.astype(np.int64),
            "c_col": c.col.astype(np.int64), "c_val": c.data.astype(float)}


def _track_arrays(inp: CoupledInputs) -> tuple[TrackArrays, int]:
    tr, h = inp.track, inp.time_step
    bw = tr.half_bandwidth()
    K, M, C = tr.K, tr.M, tr.C
    rail_idx = rail_dof_table(tr)
    window = _window_constants(inp) if inp.moving_window else None
    rear = {"rear_dofs": np.zeros(0, np.int64), "held_dofs": np.zeros(0, np.int64),
            "held_k": np.zeros((0, 0))}
    if window is not None:  # the front rail ends clamped: ahead of the car at rest
        d = np.zeros(tr.n_dofs)
        d[rail_idx[:, -1, :].ravel()] = FRONT_CLAMP_STIFFNESS
        added, *held = rear_boundary(K, M, C, tr.cell_dofs)
        rear = dict(zip(rear, held))
        K = (K + sp.diags(d) + added["K"]).tocsr()
        M, C = (M + added["M"]).tocsr(), (C + added["C"]).tocsr()
    K_eff = (K + (4.0 / h ** 2) * M + (2.0 / h) * C).tocsr()
    L, inv_d = factor_rows(K_eff, bw, pad=False)
    Kc = sp.csr_matrix(K, copy=True)
    Kc.sum_duplicates()
    T = TrackArrays(L=L, inv_d=inv_d, split=split_factor(K_eff, bw),
                    splitK=split_factor(K, bw), **_sparse(M, C),
                    rail_x=np.asarray(tr.rail_x, float), rail_idx=rail_idx,
                    head_height=float(tr.geometry.rail_head_height),
                    wheelset_x=np.asarray(inp.vehicle.wheelset_x, float),
                    **(window or {"cell_dofs": 0, "period": 0.0, "elements_per_cell": 0,
                                  "shift_at": 0.0}),
                    k_ptr=Kc.indptr.astype(np.int64), k_idx=Kc.indices.astype(np.int64),
                    k_val=Kc.data.astype(float),
                    splitM=split_factor(M, bw) if window is not None else _NO_SPLIT, **rear)
    return T, bw


def _window_constants(inp: CoupledInputs) -> dict[str, float | int]:
    """Cell DOFs, period, rail elements per cell and the shift position (the leading wheel's
    window x at the start plus one cell, as the vertical model's window)."""
    tr = inp.track
    return {"cell_dofs": int(tr.cell_dofs), "period": float(tr.period),
            "elements_per_cell": int((len(tr.rail_x) - 1) // tr.n_cells),
            "shift_at": float(inp.x_start + inp.vehicle.wheelset_x.max() + tr.period)}


def _contact_arrays(inp: CoupledInputs, curvature: np.ndarray, scale: float,
                    use_offset: bool) -> ContactArrays:
    lay, ex = inp.layer, inp.excitation
    heave0 = lay.step_python(0.0, 10.0, normal_input=FORCE)[1]["heave"]
    y0, dy, values, r0, G, mu_t, mu_f, onset = lay.scalars()

    def spline(v: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(np.column_stack([spline_coefficients(v[:, k]) for k in range(2)]))

    return ContactArrays(y0=y0, dy=dy, values=values, r0=r0, G=G, mu_t=mu_t, mu_f=mu_f,
                         onset=onset, speed=float(inp.speed), curvature=curvature,
                         heave0=float(heave0), exc_x0=float(ex.x0), exc_dx=float(ex.dx),
                         exc_z=spline(np.asarray(ex.z, float)), exc_y=spline(np.asarray(ex.y, float)),
                         tol=NEWTON_TOLERANCE * scale, fallback=SWITCH_RESIDUAL * scale,
                         use_offset=int(use_offset))


def _state(inp: CoupledInputs, bw: int, n_f: int) -> State:
    n, nv, n_w = inp.track.n_dofs, inp.vehicle.n_dofs, inp.vehicle.wheelset_dofs.shape[0]
    n_wh = 2 * n_w
    i64 = np.int64
    return State(q=np.zeros(nv), qd=np.zeros(nv), qdd=np.zeros(nv), qdd_old=np.zeros(nv),
                 F=np.zeros(inp.vehicle.maxwell_rows.shape[0]), u=np.zeros(n), v=np.zeros(n),
                 a=np.zeros(n), y1=np.zeros(n), f=np.zeros(n_f),
                 elem=np.zeros(n_wh, i64), flex_elem=np.full(n_wh, -2, i64),
                 flex=np.zeros((10 * n_wh, n)), flex_lo=np.zeros(10 * n_wh, i64),
                 flex_hi=np.zeros(10 * n_wh, i64), offset=np.zeros(n_wh),
                 loss=np.zeros((n_w, 2), i64), flange=np.zeros((n_w, 2), i64),
                 wheels=np.zeros((n_w, 2, len(WHEEL_COLUMN))), y_rel=np.zeros(n_w),
                 status=np.zeros(5, i64), window=np.zeros(1, i64), origin=np.zeros(1),
                 rear_load=np.zeros(10 if inp.moving_window else 0))


def _work(inp: CoupledInputs, n_f: int, bw: int) -> Work:
    n, nv, n_w = inp.track.n_dofs, inp.vehicle.n_dofs, inp.vehicle.wheelset_dofs.shape[0]
    n_wh = 2 * n_w
    z = np.zeros
    return Work(g=z((n_wh, 2, 10)), gd=z((n_wh, 10), np.int64), N=z(4),
                us=z(n), r=z(n), A=z((n_f, n_f)), r_star=z(n_f), r_n=z(n_f), rd_n=z(n_f),
                rr=z(n_f), rd=z(n_f), phi=z(n_f), phi_p=z(n_f), D=z((n_f, 4)), J=z((n_f, n_f)),
                Jw=z((n_f, n_f)), res=z(n_f), df=z(n_f), Q=z(nv), q_new=z(nv), qd_new=z(nv),
                exc=z((n_w, 3, 2)), rails=z((3, 2)), scratch=z(inp.layer.values.shape[0]),
                wheels_p=z((2, len(WHEEL_COLUMN))), wheelset=z(3), rec=z((n_w, 2, 4)),
                u_static=z(n), load=z(n), sep=z(bw), f_best=z(n_f))


def static_state(inp: CoupledInputs, T: TrackArrays, V, C: ContactArrays, st: State,
                 wk: Work) -> int:
    """The car in static equilibrium on the statically deflected track, into st (q, u, f,
    offsets); returns the iterations. Repeated until the contact forces change by less than
    STATIC_TOLERANCE relative: car statics with contact sinkage on the rails' present head
    displacement r (:func:`static_start`), contact forces f = Phi(q, r) of the layer, track
    statics K u = G f (G the head-load matrix at the wheels, with the contact offsets), r = G^T u.
    """
    n_w = inp.vehicle.wheelset_dofs.shape[0]
    x_w = inp.x_start + T.wheelset_x
    ck.excitation_under_wheels(T, C, wk, inp.x_start)
    r = np.zeros(4 * n_w)
    f_old = None
    zero_v = np.zeros(inp.vehicle.n_dofs)
    for it in range(1, 31):
        heads = r.reshape(n_w, 2, 2)
        q = static_start(inp.vehicle, inp.layer, inp.speed, wk.exc[:, 0, :] + heads[..., 1],
                         wk.exc[:, 1, :] + heads[..., 0])
        wk.rr[:] = r
        wk.rd[:] = 0.0
        for w in range(n_w):
            status = ck.wheelset_phi(w, q, zero_v, 0, V, C, wk.rr, wk.rd, wk, st.wheels[w], st.f)
            if status != 0:
                check_status(status, float(q[inp.vehicle.wheelset_dofs[w, 0]]))
        ck.update_wheels(V, C, st, wk, q)
        G = load_matrix(inp.track, T.rail_idx, x_w, st.offset)
        solve_split(T.splitK, np.asarray(G @ st.f).ravel(), st.u, wk.sep)
        r = np.asarray(G.T @ st.u).ravel()
        if f_old is not None and np.max(np.abs(st.f - f_old)) <= STATIC_TOLERANCE * np.max(np.abs(st.f)):
            break
        f_old = st.f.copy()
    st.q[:] = q
    st.loss[:] = 0
    st.flange[:] = 0
    return it


def _records(inp: CoupledInputs, n_out: int, f_static: np.ndarray, bw: int):
    window = bool(inp.moving_window)
    rows = sensor_rows(inp.track, rail_dof_table(inp.track), inp.sensors, window)
    names, gptr, ex, eptr, eidx, ek, ec, eabs = element_groups(inp.track, inp.evaluation_zone,
                                                               window)
    nv, n_w, n_s = inp.vehicle.n_dofs, inp.vehicle.wheelset_dofs.shape[0], len(inp.sensors)
    R = Records(every=int(inp.record_every), q=np.zeros((n_out, nv)), qdd=np.zeros((n_out, nv)),
                wheels=np.zeros((n_out, n_w, 2, len(WHEEL_RECORD))), s_ptr=rows[0],
                s_idx=rows[1], s_w=rows[2], sensor_u=np.zeros((n_out, n_s)),
                sensor_v=np.zeros((n_out, n_s)), sensor_a=np.zeros((n_out, n_s)), e_gptr=gptr,
                e_x=ex, e_ptr=eptr, e_idx=eidx, e_k=ek, e_c=ec, e_abs=eabs,
                e_max=np.zeros((n_out, len(names))), e_total=np.zeros((n_out, len(names))),
                f_static=f_static, reach=MAXIMA_REACH)
    return R, names


def _element_maxima(names: tuple[str, ...], R) -> dict[str, np.ndarray]:
    """The recorded maxima by name: ``<group>`` the dynamic, ``<group>_total`` the total force."""
    out = {name: R.e_max[:, g] for g, name in enumerate(names)}
    out.update({f"{name}_total": R.e_total[:, g] for g, name in enumerate(names)})
    return out


def _raise(status: np.ndarray, inp: CoupledInputs, st: State, wk: Work) -> None:
    code, step = int(status[0]), int(status[1])
    t = step * inp.time_step
    dofs = inp.vehicle.wheelset_dofs
    q = st.q if step == 0 else wk.q_new
    w = int(np.argmax(np.abs(q[dofs[:, 0]])))
    where = f"at t = {t:.4f} s (wheelset {w + 1})"
    if code in (1, 2):
        try:
            check_status(code, float(q[dofs[w, 0]]))
        except ComputationError as err:
            raise ComputationError(f"{where}: {err}") from None
    advice = "reduce the time step or check the irregularity amplitude"
    if code == ck.FAIL_NEWTON:
        raise ComputationError(f"{where}: the wheel-rail contact forces did not converge: {advice}")
    if code == ck.FAIL_NONFINITE:
        raise ComputationError(f"{where}: the coupled state became non-finite or a contact force "
                               f"exceeded 1e8 N: {advice}")
    if code == ck.FAIL_LEFT_TRACK:
        raise ComputationError(f"{where}: a wheel left the track model: build a longer track")
    raise ComputationError(f"{where}: the coupled solver stopped with status {code}")


def _initial_state(inp: CoupledInputs, T: TrackArrays, V, C: ContactArrays, st: State, wk: Work,
                   bw: int, start: str) -> int:
    """Static state at x_start (:func:`static_state`) at rest ("rest": v = a = 0, qd = 0), or
    with the convected velocities of the quasi-static state moving at the speed ("convected",
    as the vertical model starts: v = (u(x + V h) - u(x)) / h, qd likewise, M a = -C v);
    the predictor term y1 = 4/h^2 u + 4/h v + a. Returns the static iterations."""
    h = inp.time_step
    if start not in ("rest", "convected"):
        raise CaseError(f"unknown start {start!r} (rest | convected)", key="start")
    if start == "convected":
        ahead = _state(inp, bw, st.f.shape[0])
        static_state(replace(inp, x_start=inp.x_start + inp.speed * h), T, V, C, ahead, wk)
    iterations = static_state(inp, T, V, C, st, wk)
    if start == "convected":
        st.v[:] = (ahead.u - st.u) / h
        st.qd[:] = (ahead.q - st.q) / h
        n = inp.track.n_dofs  # M and C as the kernel's (a window's rear node included)
        mass = sp.csr_matrix((T.m_val, T.m_idx, T.m_ptr), shape=(n, n))
        damping = sp.csr_matrix((T.c_val, (T.c_row, T.c_col)), shape=(n, n))
        M_L, M_inv_d = factor_rows(mass, bw, pad=False)
        band_solve_generic(M_L, M_inv_d, -(damping @ st.v), st.a)
    st.y1[:] = 4.0 / h ** 2 * st.u + 4.0 / h * st.v + st.a
    return iterations


def _stepper(inp: CoupledInputs, V, st: State, maxwell_c: np.ndarray, decay: np.ndarray):
    """The step loop of ``inp.integrator`` as ``advance(step0, step1, h, x_start, T, V, C, st,
    wk, R)`` and a function of its counts for ``info``; the Newmark car's loop
    (:mod:`.coupled_car_newmark`, compiled on its first call) carries its arrays."""
    if inp.integrator != "newmark":
        return (lambda *args: ck.run_steps(*args, maxwell_c, decay)), dict
    cn = cnk.car_newmark_arrays(inp.vehicle, inp.time_step)
    cnk.start(V, cn, st)
    return ((lambda *args: cnk.run_steps(*args, cn)),
            lambda: {"stop_branch_steps": int(cn.count[0])})


def run_coupled(inputs: CoupledInputs, progress: Progress | None = None, *,
                contact_offset: bool = True, start: str = "rest") -> CoupledResult:
    """Run the coupled spatial vehicle-track model of ``inputs`` (module docstring; SI units).

    ``progress(done, total)`` steps, called between chunks of CHUNK_TIME simulated seconds;
    ``contact_offset``: the vertical contact force acts at the contact's lateral offset from the
    rail centre (torsion of the rail), else on the centre line; ``start`` "rest" or "convected"
    (:func:`_initial_state`). Raises CaseError for inputs that
    do not fit (track or excitation too short) and ComputationError (with advice, naming the time
    and wheelset) for a run that fails.
    """
    wall0 = clock.perf_counter()
    inp, h = inputs, inputs.time_step
    n_steps = _check_inputs(inp)
    n_w = inp.vehicle.wheelset_dofs.shape[0]
    n_f = 4 * n_w
    V, curvature = _vehicle_arrays(inp, n_steps)
    T, bw = _track_arrays(inp)
    scale = float(np.max(tangent_load(inp.vehicle)[0][inp.vehicle.wheelset_dofs[:, 1]]))
    scale = max(scale, float(np.sum(tangent_load(inp.vehicle)[0]) / (2 * n_w)))
    C = _contact_arrays(inp, curvature, scale, contact_offset)
    st, wk = _state(inp, bw, n_f), _work(inp, n_f, bw)
    iterations = _initial_state(inp, T, V, C, st, wk, bw, start)
    if inp.q0 is not None:  # the car placed as given on the static track
        st.q[:] = np.asarray(inp.q0, float)
    every = int(inp.record_every)
    n_out = n_steps // every + 1
    R, names = _records(inp, n_out, st.f.copy(), bw)
    s = inp.vehicle
    maxwell_c = np.asarray(s.maxwell_damping, float)
    decay = np.exp(-h * np.asarray(s.maxwell_series_stiffness, float) / maxwell_c)
    if not ck.start(T, V, C, st, wk, R, float(inp.x_start)) or st.status[0] != 0:
        _raise(st.status, inp, st, wk)
    advance, counts = _stepper(inp, V, st, maxwell_c, decay)
    chunk = max(1, int(round(CHUNK_TIME / h)))
    for step0 in range(0, n_steps, chunk):
        step1 = min(step0 + chunk, n_steps)
        advance(step0, step1, h, float(inp.x_start), T, V, C, st, wk, R)
        if st.status[0] != 0:
            _raise(st.status, inp, st, wk)
        if progress is not None:
            progress(step1, n_steps)
    time = np.arange(n_out) * every * h
    info = {"dofs": int(inp.track.n_dofs), "half_bandwidth": int(bw), "time_step": float(h),
            "steps": int(n_steps), "record_every": every, "static_iterations": int(iterations),
            "wall_time": float(clock.perf_counter() - wall0), "integrator": inp.integrator,
            "newton_iterations": int(st.status[3]), "contact_jacobians": int(st.status[2]),
            "contact_switch_steps": int(st.status[4]), **counts()}
    return CoupledResult(time=time, vehicle_q=R.q, vehicle_qdd=R.qdd,
                         car_x=inp.x_start + inp.speed * time, wheels=R.wheels,
                         sensor_u=R.sensor_u, sensor_v=R.sensor_v, sensor_a=R.sensor_a,
                         element_force_max=_element_maxima(names, R),
                         contact_loss_steps=st.loss.copy(), flange_contact_steps=st.flange.copy(),
                         info=info)


__all__ = ["run_coupled", "static_state", "CHUNK_TIME", "MAXIMA_REACH"]
